#!/usr/bin/env bash
# Bad input: while a good agent (robot r1) replays its run, tagfleet-bad-publisher writes
# malformed samples straight onto the wire: NaN poses, inquiries with more reads than the
# mapper accepts, bad robot ids, unknown antennas, malformed EPCs, zero detection counts (all on
# r1's own id where the id is valid, to show they cannot touch its data), and a stream of
# another robot whose seq goes backwards. Checks: the mapper's status counters show every
# rejection under its reason; the backwards stream is counted (passed_backwards, held) and none
# of it is applied; the mapper keeps serving r1 (the agent exits 0: all acknowledged), applies
# exactly r1's messages (nothing of the bad samples) and r1's estimate holds each of its
# inquiries exactly once.
set -euo pipefail
FLEET_NAME=fleet_bad_input
source "$(dirname "$0")/fleet_lib.sh"
fleet_require_bins tagfleet tagfleet-mapper tagfleet-agent tagfleet-status-probe \
  tagfleet-fleet-check tagfleet-bad-publisher
fleet_claim_domain
fleet_calibration

ds=$FLEET_WORK/warehouse
"$FLEET_BIN/tagfleet" simulate --scenario warehouse --seed 14 --robots 1 --length 100 \
  --out "$ds" >"$FLEET_WORK/simulate.log" 2>&1 || fleet_fail "simulate failed"
data=$FLEET_WORK/data
# The mapper accepts at most 512 reads per antenna here; the bad publisher sends 1000 (within the
# wire bound of 4096, so Cyclone delivers it and the mapper's validation has to refuse it).
fleet_mapper mapper "$data" --max-reads-per-antenna 512
mapper=$FLEET_MAPPER_PID
fleet_agent r1 "replay:$ds" 10 150
agent=$FLEET_LAST_PID
fleet_wait_for_log "$FLEET_WORK/agent-r1.log" 'acknowledges up to seq' 40 ||
  fleet_fail "the good agent never got an ack"

n=4
"$FLEET_BIN/tagfleet-bad-publisher" --domain "$FLEET_DOMAIN" --robot r1 --seq-robot backwards1 \
  --count $n --oversized-reads 1000 >"$FLEET_WORK/bad-publisher.log" 2>&1 ||
  fleet_fail "bad publisher failed: $(tail -n 5 "$FLEET_WORK/bad-publisher.log")"
fleet_log "bad publisher sent $(tail -n 1 "$FLEET_WORK/bad-publisher.log")"

# bad_robot_id sends one odometry and one inquiry per round.
fleet_probe mapper 20 "rejected_non_finite>=$n" "rejected_oversized_list>=$n" \
  "rejected_bad_id>=$((2 * n))" "rejected_unknown_antenna>=$n" "rejected_malformed_epc>=$n" \
  "rejected_bad_count>=$n" >"$FLEET_WORK/mapper-status.txt" ||
  { cat "$FLEET_WORK/mapper-status.txt"; fleet_fail "the mapper's reject counters (above) miss rejections"; }
fleet_log "mapper: $(grep -E '^rejected_[a-z_]+ [1-9]' "$FLEET_WORK/mapper-status.txt" | tr '\n' ' ')"
# The backwards stream (seqs 10..10+n-1, then 9 down to 10-n): the mapper passes seqs below the
# topic's last on to its sequencer (passed_backwards) and holds all 2n ahead of the gap (seq 1
# never came); none may be applied (checked below through the applied counts).
fleet_probe mapper 20 "passed_backwards>=$n" "held>=$((2 * n))" >"$FLEET_WORK/backwards.txt" ||
  { cat "$FLEET_WORK/backwards.txt"; fleet_fail "the backwards stream is not counted (above)"; }
fleet_log "mapper on the backwards stream: $(grep -E '^(passed_backwards|held|held_now|duplicates) ' "$FLEET_WORK/backwards.txt" | tr '\n' ' ')"

rc=0
fleet_wait "$agent" 160 || rc=$?
[ $rc -eq 0 ] || fleet_fail "the good agent exited with $rc"
fleet_log "agent r1: $(tail -n 1 "$FLEET_WORK/agent-r1.log")"
# Exactly r1's messages were applied: no bad sample and nothing of the backwards stream.
r1_inquiries=$(grep -c '"robot"' "$ds/rfid.jsonl")
r1_odometry=$(( $(wc -l <"$ds/odometry.csv") - 1 ))
fleet_probe mapper 15 "inquiries_applied==$r1_inquiries" "odometry_applied==$r1_odometry" \
  'robots==1' 'duplicates==0' >"$FLEET_WORK/mapper-final.txt" ||
  { cat "$FLEET_WORK/mapper-final.txt"; fleet_fail "the mapper applied more or less than r1's messages (above)"; }
fleet_log "mapper applied $r1_inquiries inquiries and $r1_odometry odometry samples: r1's, nothing else"
fleet_stop_mapper "$mapper" 120
"$FLEET_BIN/tagfleet-fleet-check" --dataset "$ds" --estimated "$data/estimated.csv" \
  --max-joint-to-odometry 10 | tee "$FLEET_WORK/check.txt"
grep -q '^verdict: PASS' "$FLEET_WORK/check.txt" || fleet_fail "fleet check failed"
grep -q 'backwards1' "$data/estimated.csv" && fleet_fail "the backwards stream reached the estimate"
fleet_log "PASS"
