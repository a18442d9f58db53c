#!/usr/bin/env bash
# The mapper's budgets per robot (docs/mapper.md, "Limits per robot"), secured (docs/security.md):
# robot r2's own credentials flood the mapper with inquiries of EPCs never seen before, while
# agent r1 replays its drive.
#  - Before (--max-new-tags-per-s 0, no limit): every one of r2's EPCs is stored.
#  - After (the default rate, a burst that r1's drive fits in): r2's inquiries beyond its burst
#    are refused (limited_new_tags, rejected_over_limit) and none of their EPCs is stored, while
#    r1 has every message acknowledged and stored exactly once.
set -euo pipefail
FLEET_NAME=fleet_limits
command -v openssl >/dev/null || { echo "no openssl: skipped"; exit 77; }
export FLEET_SECURE=1
source "$(dirname "$0")/fleet_lib.sh"
fleet_require_bins tagfleet tagfleet-mapper tagfleet-agent tagfleet-status-probe \
  tagfleet-bad-publisher
fleet_claim_domain
fleet_calibration

ds=$FLEET_WORK/drive
fleet_dataset "$ds" 5 "${FLEET_LENGTH_M:-40}"
read -r r1_inquiries r1_odometry < <(fleet_robot_messages "$ds" r1)
r1_total=$((r1_inquiries + r1_odometry))
site_tags=$(($(wc -l <"$ds/tags.csv") - 1))
flood=${FLEET_FLOOD_INQUIRIES:-100}
fresh=100
burst=$((site_tags + 500))  # r1 meets at most the site's tags; r2's flood is far beyond
fleet_log "robot r1: $r1_total messages, $r1_inquiries inquiries; site $site_tags tags; r2 floods $flood inquiries of $fresh new EPCs; burst $burst"

# run NAME MAPPER_ARGS... : the mapper, agent r1 and r2's flood; the mapper's counters at the end
# in $FLEET_WORK/NAME-status.txt.
run() {
  local name=$1 rc=0
  shift
  fleet_mapper "mapper-$name" "$FLEET_WORK/data-$name" --status-period-s 0.25 "$@"
  local mapper=$FLEET_MAPPER_PID
  fleet_agent r1 "replay:$ds" 0 90 --status-period-s 0.25
  local agent=$FLEET_LAST_PID
  env "TAGFLEET_DDS_IDENTITY=$FLEET_IDENTITIES/r2" "$FLEET_BIN/tagfleet-bad-publisher" \
    --robot r2 --kinds fresh_epcs --count "$flood" --fresh-epcs "$fresh" \
    --domain "$FLEET_DOMAIN" --wait-readers-s 20 >"$FLEET_WORK/flood-$name.log" 2>&1 ||
    fleet_fail "$name: the flood was not written: $(tail -n 3 "$FLEET_WORK/flood-$name.log")"
  fleet_wait "$agent" 120 || rc=$?
  [ "$rc" -eq 0 ] || fleet_fail "$name: agent r1 exited $rc: $(tail -n 3 "$FLEET_WORK/agent-r1.log")"
  grep -q "all $r1_total message(s) acknowledged" "$FLEET_WORK/agent-r1.log" ||
    fleet_fail "$name: agent r1 did not have all $r1_total messages acknowledged"
  fleet_probe mapper 30 "store_inquiries>=$r1_inquiries" >"$FLEET_WORK/$name-status.txt" ||
    fleet_fail "$name: no mapper status"
  fleet_stop_mapper "$mapper" 120
}

counter() { fleet_counter "$FLEET_WORK/$1-status.txt" "$2"; }

run before --max-new-tags-per-s 0
before_tags=$(counter before store_tags)
fleet_log "before (no limit): the mapper stored $before_tags EPCs, limited_new_tags $(counter before limited_new_tags)"
[ "$before_tags" -ge $((flood * fresh)) ] ||
  fleet_fail "without a limit the flood's $((flood * fresh)) EPCs should all be stored, got $before_tags"

run after --new-tags-burst "$burst"
after_tags=$(counter after store_tags)
limited=$(counter after limited_new_tags)
over=$(counter after rejected_over_limit)
fleet_log "after (burst $burst): the mapper stored $after_tags EPCs, limited_new_tags $limited, rejected_over_limit $over"
admitted=$((burst / fresh))
[ "$limited" -ge $((flood - admitted)) ] ||
  fleet_fail "expected at least $((flood - admitted)) refused flood inquiries, got $limited"
[ "$over" -eq "$limited" ] || fleet_fail "rejected_over_limit $over != limited_new_tags $limited"
[ "$after_tags" -le $((site_tags + admitted * fresh)) ] ||
  fleet_fail "$after_tags EPCs stored: more than the site's $site_tags and r2's $((admitted * fresh)) admitted"

# r1's messages exactly once: the store holds r1's odometry (r2 sent none) and r1's inquiries
# next to r2's admitted ones.
for name in before after; do
  stored_inq=$(counter "$name" store_inquiries)
  stored_odo=$(counter "$name" store_odometry)
  r2_stored=$((flood - $(counter "$name" limited_new_tags)))
  [ "$stored_odo" -eq "$r1_odometry" ] && [ "$stored_inq" -eq $((r1_inquiries + r2_stored)) ] ||
    fleet_fail "$name: the store holds $stored_odo odometry samples and $stored_inq inquiries, expected $r1_odometry and $r1_inquiries + $r2_stored of r2"
done
fleet_log "r1: all $r1_total messages acknowledged and stored exactly once, with and without the limit"
fleet_log "PASS"
