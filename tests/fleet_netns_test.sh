#!/usr/bin/env bash
# A robot's link is cut for 20 s and restored, with the mapper and the agent on separate "hosts":
# network namespaces created here (deploy/netns/netns-lib.sh), joined by veth pairs on a bridge in
# the private subnet 10.231.0.0/24 that exists only between them. Each side runs with a Cyclone
# config generated for its namespace (its own interface, unicast peers inside the subnet, no
# multicast). During the cut the agent keeps publishing into its outbox; DDS loses the peer after
# its 10 s lease; when the link is back the agent rediscovers the mapper and resends from the
# ack watermark. Checks: the agent finishes (everything acknowledged), it went through a
# disconnect and a resend, and the estimate holds each inquiry exactly once.
# Needs root and `ip netns` (CI runs as root); without them the test says why and exits 77,
# which CTest reports as skipped (SKIP_RETURN_CODE in tests/CMakeLists.txt).
set -euo pipefail
FLEET_NAME=fleet_netns
source "$(dirname "$0")/fleet_lib.sh"
source "$FLEET_SRC/deploy/netns/netns-lib.sh"
fleet_require_bins tagfleet tagfleet-mapper tagfleet-agent tagfleet-fleet-check tagfleet-status-probe
if ! tfns_require; then
  echo "[$FLEET_NAME] SKIP: network namespaces are not available (see above)" >&2
  exit 77
fi
fleet_calibration

ds=$FLEET_WORK/warehouse
# One robot is enough here; keep the dataset single-robot so the run is short.
"$FLEET_BIN/tagfleet" simulate --scenario warehouse --seed 13 --robots 1 --length "${FLEET_LENGTH_M:-100}" \
  --out "$ds" >"$FLEET_WORK/simulate.log" 2>&1 || fleet_fail "simulate failed"
state=$FLEET_WORK/netns
# netns-lib.sh allows 1-6 characters: "tf" and up to four digits of the pid.
prefix="tf$(( $$ % 10000 ))"
FLEET_CLEANUPS+=("tfns_destroy '$state'")
tfns_create "$prefix" "$state" 10.231.0 mapper=1 a1=11 || fleet_fail "creating namespaces failed"
fleet_log "namespaces ${prefix}mapper (10.231.0.1) and ${prefix}a1 (10.231.0.11) on bridge ${prefix}sw"

# deploy/cyclonedds/lan.xml (the site config) must load: a DDS participant on the namespace's own
# interface, multicast confined to the test's bridge; the probe then times out looking for a
# node that does not exist, which is the expected outcome.
if ip netns exec "${prefix}a1" env CYCLONEDDS_URI="file://$FLEET_SRC/deploy/cyclonedds/lan.xml" \
    TAGFLEET_DDS_INTERFACE=tf0 "$FLEET_BIN/tagfleet-status-probe" --node lan-xml-check \
    --timeout-s 1 >"$FLEET_WORK/lan-xml.log" 2>&1 ||
  ! grep -q 'no heartbeat from "lan-xml-check"' "$FLEET_WORK/lan-xml.log"; then
  fleet_fail "deploy/cyclonedds/lan.xml does not load: $(cat "$FLEET_WORK/lan-xml.log")"
fi
fleet_log "deploy/cyclonedds/lan.xml loads (checked on ${prefix}a1's tf0)"

data=$FLEET_WORK/data
tfns_cmd "$prefix" mapper "$state"
fleet_spawn mapper "${TFNS_CMD[@]}" "$FLEET_BIN/tagfleet-mapper" --data "$data" \
  --calibration "$FLEET_CALIBRATION" --no-tags
mapper=$FLEET_LAST_PID
# Real time would take minutes; 5x leaves the stream running through the whole cut.
tfns_cmd "$prefix" a1 "$state"
fleet_spawn agent-r1 "${TFNS_CMD[@]}" "$FLEET_BIN/tagfleet-agent" --robot r1 \
  --source "replay:$ds" --rate "${FLEET_RATE:-5}" --timeout-s 170
agent=$FLEET_LAST_PID

fleet_wait_for_log "$FLEET_WORK/agent-r1.log" 'acknowledges up to seq' 40 ||
  fleet_fail "the agent never heard an ack from the mapper across the namespaces"
sleep 3
fleet_log "cutting the link of a1 for 20 s"
tfns_link "$prefix" a1 down
sleep 20
tfns_link "$prefix" a1 up
fleet_log "link of a1 restored"

rc=0
fleet_wait "$agent" 180 || rc=$?
[ $rc -eq 0 ] || fleet_fail "agent exited with $rc"
fleet_log "agent: $(tail -n 1 "$FLEET_WORK/agent-r1.log")"
grep -q "lost the mapper's readers" "$FLEET_WORK/agent-r1.log" ||
  fleet_fail "the agent never lost the mapper during the 20 s cut"
grep -Eq 'reconnected to|new mapper endpoint matched|watermark stuck' "$FLEET_WORK/agent-r1.log" ||
  fleet_fail "the agent never resent after the link came back"
grep -q 'were lost by the mapper' "$FLEET_WORK/agent-r1.log" &&
  fleet_fail "the mapper acknowledged less after the outage than before"
fleet_stop_mapper "$mapper" 180
"$FLEET_BIN/tagfleet-fleet-check" --dataset "$ds" --estimated "$data/estimated.csv" \
  --max-joint-to-odometry 10 | tee "$FLEET_WORK/check.txt"
grep -q '^verdict: PASS' "$FLEET_WORK/check.txt" || fleet_fail "fleet check failed"
fleet_log "PASS"
