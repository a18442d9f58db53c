#!/usr/bin/env bash
# A live agent on tcp:127.0.0.1:0 (the port it took goes to --port-file) and the C++ example client
# streaming one simulated robot into it at 40x, with deliberately bad lines and one disconnect and
# reconnect in the middle; a second client (the Python example, when python3 is there) tries to
# stream at the same time and is refused. The mapper starts late and the outbox is small, so
# that it fills and the agent stops reading meanwhile. Checks:
#  - every good message is acknowledged: the mapper applied every inquiry and odometry sample of
#    the dataset exactly once and refused nothing;
#  - the agent counted the bad lines (live_bad_lines = the client's --bad-lines), two connections,
#    the refused client, at least one backpressure pause, and nothing skewed or lost;
#  - stopped with SIGTERM once everything is acknowledged, the agent exits 0.
set -euo pipefail
FLEET_NAME=agent_live_source
source "$(dirname "$0")/fleet_lib.sh"
fleet_require_bins tagfleet tagfleet-mapper tagfleet-agent tagfleet-status-probe \
  tagfleet-stream-robot-example
fleet_claim_domain
fleet_calibration

ds=$FLEET_WORK/drive
"$FLEET_BIN/tagfleet" simulate --scenario warehouse --seed 22 --robots 1 --length "${FLEET_LENGTH_M:-80}" \
  --out "$ds" >"$FLEET_WORK/simulate.log" 2>&1 || fleet_fail "simulate: $(tail -n 5 "$FLEET_WORK/simulate.log")"
total_inquiries=$(grep -c '"robot"' "$ds/rfid.jsonl")
total_odometry=$(( $(wc -l <"$ds/odometry.csv") - 1 ))
total=$((total_inquiries + total_odometry))
bad_lines=6
fleet_log "dataset: $total_inquiries inquiries, $total_odometry odometry samples"

# The agent starts before the mapper: it reads and spools what the robot sends meanwhile until its
# 64-message outbox is full, then stops reading (backpressure) until the mapper is there.
port_file=$FLEET_WORK/agent.port
fleet_agent r1 tcp:127.0.0.1:0 1 150 --antennas-file "$ds/antennas.csv" --port-file "$port_file" \
  --spool-dir "$FLEET_WORK/spool" --outbox-capacity 64 --window 32 --status-period-s 0.2
agent=$FLEET_LAST_PID
for _ in $(seq 1 100); do [ -s "$port_file" ] && break; sleep 0.1; done
[ -s "$port_file" ] || fleet_fail "the agent wrote no port file"
port=$(cat "$port_file")
fleet_log "agent listens on 127.0.0.1:$port"

fleet_spawn client "$FLEET_BIN/tagfleet-stream-robot-example" --dataset "$ds" --robot r1 \
  --to "tcp:127.0.0.1:$port" --rate "${FLEET_RATE:-40}" --bad-lines "$bad_lines" \
  --reconnect-after $((total / 2))
client=$FLEET_LAST_PID
fleet_probe agent-r1 30 'live_connections>=1' >/dev/null || fleet_fail "the client never connected"
if command -v python3 >/dev/null; then
  rc=0
  python3 "$FLEET_SRC/deploy/examples/stream_robot.py" --dataset "$ds" --robot r1 \
    --to "tcp:127.0.0.1:$port" --rate 0 >"$FLEET_WORK/second-client.log" 2>&1 || rc=$?
  fleet_log "second client (python) exited $rc: $(tail -n 1 "$FLEET_WORK/second-client.log")"
  [ $rc -eq 1 ] || fleet_fail "the second client was not refused (exit $rc)"
  grep -q 'one at a time' "$FLEET_WORK/second-client.log" ||
    fleet_fail "the refused client did not get the agent's reason"
  refused_check='live_refused>=1'
else
  fleet_log "python3 not installed: the refused-client check is skipped"
  refused_check='live_refused>=0'
fi
fleet_probe agent-r1 30 'live_backpressure_pauses>=1' >"$FLEET_WORK/paused.txt" ||
  fleet_fail "the agent never stopped reading although no mapper acknowledged anything"
fleet_log "no mapper yet: $(grep -E '^(live_lines|outbox|spool_durable_seq|live_backpressure_pauses) ' "$FLEET_WORK/paused.txt" | tr '\n' ' ')"
fleet_mapper mapper "$FLEET_WORK/data"
mapper=$FLEET_MAPPER_PID
rc=0
fleet_wait "$client" 120 || rc=$?
[ $rc -eq 0 ] || fleet_fail "the example client exited with $rc"
fleet_log "client: $(tail -n 1 "$FLEET_WORK/client.log")"

fleet_probe agent-r1 60 "acked_seq==$total" "outbox==0" "live_bad_lines==$bad_lines" \
  "live_connections==2" "live_disconnects>=1" "$refused_check" "live_backpressure_pauses>=1" \
  "live_skewed==0" "live_uncovered==0" >"$FLEET_WORK/agent-status.txt" ||
  { cat "$FLEET_WORK/agent-status.txt"; fleet_fail "agent counters (above)"; }
fleet_log "agent: $(grep -E '^(acked_seq|live_lines|live_bad_lines|live_connections|live_refused|live_backpressure_pauses|spool_syncs) ' "$FLEET_WORK/agent-status.txt" | tr '\n' ' ')"
grep -q 'line [0-9]*: .*line skipped' "$FLEET_WORK/agent-r1.log" ||
  fleet_fail "no bad line was logged with its line number"

fleet_probe mapper 20 "inquiries_applied==$total_inquiries" "odometry_applied==$total_odometry" \
  "rejected_total==0" "nodes==$total_inquiries" >"$FLEET_WORK/mapper-status.txt" ||
  { cat "$FLEET_WORK/mapper-status.txt"; fleet_fail "the mapper does not hold every message exactly once (above)"; }
fleet_log "mapper: $(grep -E '^(inquiries_applied|odometry_applied|rejected_total|nodes) ' "$FLEET_WORK/mapper-status.txt" | tr '\n' ' ')"

kill -TERM "$agent"
rc=0
fleet_wait "$agent" 20 || rc=$?
[ $rc -eq 0 ] || fleet_fail "the agent exited with $rc after SIGTERM with everything acknowledged"
fleet_stop_mapper "$mapper" 120
fleet_log "PASS: $total messages acknowledged, $bad_lines bad lines counted"
