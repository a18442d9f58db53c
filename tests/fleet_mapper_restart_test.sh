#!/usr/bin/env bash
# The mapper is SIGKILLed in the middle of a three-robot run and restarted on the same data
# directory. The agents keep everything above the last ack, notice the new mapper (new readers,
# new incarnation) and resend. Checks:
#  - nothing acknowledged is lost: the restarted mapper's first ack to every agent is at or above
#    what the killed one had acknowledged (the agent logs "mapper restarted ... it holds up to
#    seq W" and would log "were lost by the mapper" otherwise), and the store recovered at least
#    as many messages as were acknowledged before the kill;
#  - nothing is duplicated: the mapper holds exactly the dataset's messages after the restart
#    (recovered + applied live = total), and the final estimate has one node per inquiry;
#  - the run completes: every agent exits 0 (everything acknowledged).
set -euo pipefail
FLEET_NAME=fleet_mapper_restart
source "$(dirname "$0")/fleet_lib.sh"
fleet_require_bins tagfleet tagfleet-mapper tagfleet-agent tagfleet-status-probe tagfleet-fleet-check
fleet_claim_domain
fleet_calibration

ds=$FLEET_WORK/warehouse
fleet_dataset "$ds" 12 "${FLEET_LENGTH_M:-150}"
total_inquiries=$(grep -c '"robot"' "$ds/rfid.jsonl")
total_odometry=$(( $(wc -l <"$ds/odometry.csv") - 1 ))
data=$FLEET_WORK/data
fleet_mapper mapper-1 "$data"
mapper=$FLEET_MAPPER_PID
agents=()
for r in r1 r2 r3; do
  fleet_agent "$r" "replay:$ds" "${FLEET_RATE:-15}" 170
  agents+=("$FLEET_LAST_PID")
done

# Kill once about a third of the inquiries are in.
third=$(( total_inquiries / 3 ))
fleet_probe mapper 90 "inquiries_applied>=$third" >"$FLEET_WORK/before-kill.txt" ||
  fleet_fail "the mapper never reached $third inquiries"
# What the agents hold as acknowledged right before the kill (an ack in flight may add more).
acked_before=0
for r in r1 r2 r3; do
  fleet_probe "agent-$r" 10 'acked_seq>=1' >"$FLEET_WORK/before-kill-$r.txt" ||
    fleet_fail "no heartbeat from agent $r"
  w=$(fleet_counter "$FLEET_WORK/before-kill-$r.txt" acked_seq)
  acked_before=$((acked_before + w))
done
kill -KILL "$mapper"
fleet_log "mapper at $(grep '^inquiries_applied ' "$FLEET_WORK/before-kill.txt") of $total_inquiries, $acked_before messages acknowledged: SIGKILLed"
wait "$mapper" 2>/dev/null || true
sleep 3
fleet_log "restarting the mapper on $data"
fleet_mapper mapper-2 "$data"
mapper=$FLEET_MAPPER_PID
fleet_wait_for_log "$FLEET_WORK/mapper-2.log" 'recovered [0-9]+ robots' 60 ||
  fleet_fail "the restarted mapper did not recover its store"
recovered=$(grep -Eo 'recovered [0-9]+ robots, [0-9]+ inquiries, [0-9]+ odometry' "$FLEET_WORK/mapper-2.log" |
  awk '{print $4 + $6}')
fleet_log "restarted mapper recovered $recovered messages (acknowledged before the kill: $acked_before)"
[ "$recovered" -ge "$acked_before" ] ||
  fleet_fail "the store recovered $recovered messages, fewer than the $acked_before acknowledged"

i=1
for pid in "${agents[@]}"; do
  rc=0
  fleet_wait "$pid" 200 || rc=$?
  [ $rc -eq 0 ] || fleet_fail "agent r$i exited with $rc"
  grep -q 'mapper restarted (incarnation [0-9a-f]*, was' "$FLEET_WORK/agent-r$i.log" ||
    fleet_fail "agent r$i did not notice the mapper restart"
  grep -q 'were lost by the mapper' "$FLEET_WORK/agent-r$i.log" &&
    fleet_fail "agent r$i: the restarted mapper acknowledged less than before the kill"
  fleet_log "agent r$i: $(tail -n 1 "$FLEET_WORK/agent-r$i.log")"
  i=$((i + 1))
done
# Exactly once in the mapper: what it recovered plus what it applied live is the dataset, so no
# resend was stored a second time (the resends show up as duplicates instead).
recovered_inquiries=$(grep -Eo 'recovered [0-9]+ robots, [0-9]+ inquiries' "$FLEET_WORK/mapper-2.log" | awk '{print $4}')
recovered_odometry=$(grep -Eo '[0-9]+ odometry samples in' "$FLEET_WORK/mapper-2.log" | head -n 1 | awk '{print $1}')
fleet_probe mapper 15 "robots==3" "inquiries_applied==$((total_inquiries - recovered_inquiries))" \
  "odometry_applied==$((total_odometry - recovered_odometry))" 'nodes=='"$total_inquiries" \
  >"$FLEET_WORK/mapper-status.txt" ||
  { cat "$FLEET_WORK/mapper-status.txt"; fleet_fail "the restarted mapper does not hold every message exactly once (above)"; }
fleet_log "mapper after restart: recovered $recovered_inquiries inquiries + $recovered_odometry odometry, $(grep -E '^(detail|duplicates|inquiries_applied|odometry_applied) ' "$FLEET_WORK/mapper-status.txt" | tr '\n' ' ')"
fleet_stop_mapper "$mapper" 180
"$FLEET_BIN/tagfleet-fleet-check" --dataset "$ds" --estimated "$data/estimated.csv" \
  --max-joint-to-odometry 0.6 | tee "$FLEET_WORK/check.txt"
grep -q '^verdict: PASS' "$FLEET_WORK/check.txt" || fleet_fail "fleet check failed"
fleet_log "PASS"
