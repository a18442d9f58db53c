#!/usr/bin/env bash
# A live agent is SIGKILLed in the middle of a stream and restarted on the same spool. The robot
# side (tagfleet-stream-robot-example piping one simulated robot into the agent's stdin) dies with
# the agent and, started again, sends the whole stream again from the beginning. Checks:
#  - the restarted agent reloads what was unacknowledged and numbers on after the last seq (its
#    log, spool_restored > 0), skips the lines it already had (live_resent), refuses nothing;
#  - the mapper ends with every message exactly once: inquiries_applied and odometry_applied
#    equal the dataset's counts, nothing rejected (a seq reused after the restart would be
#    dropped as already acknowledged; a message spooled twice would be refused as going
#    backwards), and one graph node per inquiry;
#  - the second agent exits 0 at the end of its input, everything acknowledged.
set -euo pipefail
FLEET_NAME=agent_restart
source "$(dirname "$0")/fleet_lib.sh"
fleet_require_bins tagfleet tagfleet-mapper tagfleet-agent tagfleet-status-probe \
  tagfleet-stream-robot-example
fleet_claim_domain
fleet_calibration

ds=$FLEET_WORK/drive
"$FLEET_BIN/tagfleet" simulate --scenario warehouse --seed 21 --robots 1 --length "${FLEET_LENGTH_M:-100}" \
  --out "$ds" >"$FLEET_WORK/simulate.log" 2>&1 || fleet_fail "simulate: $(tail -n 5 "$FLEET_WORK/simulate.log")"
total_inquiries=$(grep -c '"robot"' "$ds/rfid.jsonl")
total_odometry=$(( $(wc -l <"$ds/odometry.csv") - 1 ))
total=$((total_inquiries + total_odometry))
fleet_log "dataset: $total_inquiries inquiries, $total_odometry odometry samples"

# Acks every 1.5 s, so that the kill finds a good part of the stream spooled but unacknowledged.
fleet_mapper mapper "$FLEET_WORK/data" --sync-interval-ms 1500
mapper=$FLEET_MAPPER_PID
spool=$FLEET_WORK/spool

# stream_into NAME RATE : the example client piped into a live agent on stdin; the agent's pid
# goes to $FLEET_WORK/NAME.pid.
stream_into() {
  local name=$1 rate=$2
  fleet_spawn "$name" bash -c '
    "$1/tagfleet-stream-robot-example" --dataset "$2" --robot r1 --to - --rate "$3" 2>"$4.client.log" |
      "$1/tagfleet-agent" --robot r1 --source stdin: --antennas-file "$2/antennas.csv" \
        --spool-dir "$5" --domain "$6" --timeout-s 150 --status-period-s 0.2 &
    echo $! >"$4.pid"
    wait $!' _ "$FLEET_BIN" "$ds" "$rate" "$FLEET_WORK/$name" "$spool" "$FLEET_DOMAIN"
  for _ in $(seq 1 50); do [ -s "$FLEET_WORK/$name.pid" ] && break; sleep 0.1; done
}

stream_into agent-1 "${FLEET_RATE:-12}"
agent1=$(cat "$FLEET_WORK/agent-1.pid")
third=$((total / 3))
fleet_probe agent-r1 60 "acked_seq>=$third" >"$FLEET_WORK/before-kill.txt" ||
  fleet_fail "the agent never had $third messages acknowledged"
# Right after an ack, so about a second of stream (the mapper acks every 1.5 s) is spooled and
# unacknowledged when the agent dies.
sleep 1
fleet_probe agent-r1 5 'last_seq>=1' >"$FLEET_WORK/before-kill.txt" || fleet_fail "no heartbeat"
kill -KILL "$agent1"
fleet_log "agent SIGKILLed at $(grep -E '^(last_seq|spool_durable_seq|acked_seq) ' "$FLEET_WORK/before-kill.txt" | tr '\n' ' ')of $total"
killed_last=$(fleet_counter "$FLEET_WORK/before-kill.txt" last_seq)
[ "$killed_last" -lt "$total" ] || fleet_fail "the stream was over before the kill (last_seq $killed_last)"
rc=0
fleet_wait "$FLEET_LAST_PID" 20 || rc=$?
fleet_log "first pipeline ended ($rc): $(cat "$FLEET_WORK/agent-1.client.log")"

stream_into agent-2 0
agent2_pipeline=$FLEET_LAST_PID
rc=0
fleet_wait "$agent2_pipeline" 150 || rc=$?
[ $rc -eq 0 ] || fleet_fail "the restarted agent exited with $rc"
fleet_log "restarted agent: $(grep -E 'spool .*numbering from' "$FLEET_WORK/agent-2.log" | cut -d' ' -f2-)"
fleet_log "restarted agent: $(grep -E 'end of input' "$FLEET_WORK/agent-2.log" | cut -d' ' -f2-)"
fleet_log "restarted agent: $(tail -n 1 "$FLEET_WORK/agent-2.log" | cut -d' ' -f2-)"
grep -Eq 'spool .*last seq [1-9][0-9]*, .*resending [0-9]+ message\(s\), numbering from' "$FLEET_WORK/agent-2.log" ||
  fleet_fail "the restarted agent did not resume from its spool"
restored=$(grep -Eo 'resending [0-9]+ message' "$FLEET_WORK/agent-2.log" | head -n 1 | awk '{print $2}')
grep -Eq "done: $total message\(s\)" "$FLEET_WORK/agent-2.log" ||
  fleet_fail "the restarted agent did not end at seq $total (one seq per message of the stream)"
grep -q 'were lost by the mapper' "$FLEET_WORK/agent-2.log" && fleet_fail "watermark went backwards"
end_line=$(grep -E 'stdin: end of input' "$FLEET_WORK/agent-2.log") || fleet_fail "no end of input logged"
resent=$(grep -Eo '[0-9]+ resent' <<<"$end_line" | awk '{print $1}')
bad=$(grep -Eo '[0-9]+ bad' <<<"$end_line" | awk '{print $1}')
[ "$resent" -gt 0 ] || fleet_fail "the restarted agent skipped no resent line: $end_line"
[ "$bad" -eq 0 ] || fleet_fail "the restarted agent refused lines of a clean stream: $end_line"

fleet_probe mapper 20 "inquiries_applied==$total_inquiries" "odometry_applied==$total_odometry" \
  "rejected_total==0" "nodes==$total_inquiries" "robots==1" >"$FLEET_WORK/mapper-status.txt" ||
  { cat "$FLEET_WORK/mapper-status.txt"; fleet_fail "the mapper does not hold every message exactly once (above)"; }
fleet_log "mapper: $(grep -E '^(inquiries_applied|odometry_applied|duplicates|rejected_total|nodes) ' "$FLEET_WORK/mapper-status.txt" | tr '\n' ' ')"
[ "${restored:-0}" -gt 0 ] || fleet_fail "nothing unacknowledged was restored from the spool"
fleet_stop_mapper "$mapper" 120
fleet_log "PASS: killed at seq $killed_last, restored $restored, every one of $total messages applied once"
