#!/usr/bin/env bash
# DDS Security's cost on the mapper (docs/security.md, "Overhead"): the mapper and one agent per
# robot as separate processes over loopback (in one process Cyclone delivers locally and no
# cryptography runs), the same simulated warehouse replayed as fast as flow control allows, once
# without security and once with every process secured (credentials from
# deploy/security/make-credentials.sh). For each: the mapper's CPU time (user + system, from
# /proc: from the agents' start, which includes the security handshakes with them, until every
# message is applied; its own start-up is left out) per message applied, and the wall time until
# every agent has everything acknowledged. Not a test.
# Usage: bench/security_overhead.sh [make-credentials.sh governance options, e.g.
#        --rtps-protection NONE]   (env: ROBOTS 3, LENGTH_M 400, SEED 3, RATE 0, REPEAT 3)
set -euo pipefail
FLEET_NAME=security_overhead
TAGFLEET_SOURCE_DIR=${TAGFLEET_SOURCE_DIR:-$(cd "$(dirname "$0")/.." && pwd)}
source "$TAGFLEET_SOURCE_DIR/tests/fleet_lib.sh"
ROBOTS=${ROBOTS:-3}
LENGTH_M=${LENGTH_M:-400}
SEED=${SEED:-3}
RATE=${RATE:-0}
REPEAT=${REPEAT:-3}
fleet_require_bins tagfleet tagfleet-mapper tagfleet-agent tagfleet-status-probe
fleet_claim_domain
fleet_calibration
ds=$FLEET_WORK/drive
"$FLEET_BIN/tagfleet" simulate --scenario warehouse --seed "$SEED" --robots "$ROBOTS" \
  --length "$LENGTH_M" --out "$ds" >"$FLEET_WORK/simulate.log" 2>&1 || fleet_fail "simulate"
inquiries=$(grep -c '"robot"' "$ds/rfid.jsonl")
odometry=$(( $(wc -l <"$ds/odometry.csv") - 1 ))
robots=$(tail -n +2 "$ds/odometry.csv" | cut -d, -f1 | sort -u)
creds=$FLEET_WORK/credentials
bash "$FLEET_SRC/deploy/security/make-credentials.sh" --out "$creds" \
  --robots "$(echo $robots | tr ' ' ',')" --quiet "$@"
tick=$(getconf CLK_TCK)
echo "governance: $(grep -Eo '<(rtps|metadata|data)_protection_kind>[A-Z]+' "$creds/governance.xml" | tr -d '<' | tr '\n' ' ')"
echo "dataset: $ROBOTS robots, $inquiries inquiries, $odometry odometry samples; rate $RATE"

run() {  # run MODE (insecure|secured) N
  local mode=$1 n=$2 mapper_env=(env -u TAGFLEET_DDS_IDENTITY) op_env=(env -u TAGFLEET_DDS_IDENTITY)
  if [ "$mode" = secured ]; then
    mapper_env=(env "TAGFLEET_DDS_IDENTITY=$creds/identities/mapper")
    op_env=(env "TAGFLEET_DDS_IDENTITY=$creds/identities/operator")
  fi
  fleet_spawn "mapper-$mode-$n" "${mapper_env[@]}" "$FLEET_BIN/tagfleet-mapper" --data "$FLEET_WORK/data-$mode-$n" \
    --calibration "$FLEET_CALIBRATION" --domain "$FLEET_DOMAIN" --no-tags --status-period-s 0.25
  local mapper=$FLEET_LAST_PID
  "${op_env[@]}" "$FLEET_BIN/tagfleet-status-probe" --node mapper --domain "$FLEET_DOMAIN" \
    --timeout-s 30 >/dev/null || fleet_fail "$mode: the mapper did not start"
  local t0 agents=() r cpu0
  cpu0=$(awk '{ print $14 + $15 }' "/proc/$mapper/stat")
  t0=$(date +%s%N)
  for r in $robots; do
    local agent_env=(env -u TAGFLEET_DDS_IDENTITY)
    [ "$mode" = secured ] && agent_env=(env "TAGFLEET_DDS_IDENTITY=$creds/identities/$r")
    fleet_spawn "agent-$r-$mode-$n" "${agent_env[@]}" "$FLEET_BIN/tagfleet-agent" --robot "$r" \
      --source "replay:$ds" --rate "$RATE" --timeout-s 600 --domain "$FLEET_DOMAIN"
    agents+=("$FLEET_LAST_PID")
  done
  local pid
  for pid in "${agents[@]}"; do fleet_wait "$pid" 620 || fleet_fail "$mode: an agent failed"; done
  local wall_ms=$(( ($(date +%s%N) - t0) / 1000000 ))
  "${op_env[@]}" "$FLEET_BIN/tagfleet-status-probe" --node mapper --domain "$FLEET_DOMAIN" --timeout-s 30 \
    --until "inquiries_applied==$inquiries" --until "odometry_applied==$odometry" >/dev/null ||
    fleet_fail "$mode: the mapper does not have every message"
  local cpu_ticks
  cpu_ticks=$(( $(awk '{ print $14 + $15 }' "/proc/$mapper/stat") - cpu0 ))
  fleet_stop_mapper "$mapper" 120
  python3 - "$mode" "$cpu_ticks" "$tick" "$((inquiries + odometry))" "$wall_ms" <<'PY'
import sys
mode, ticks, tick, msgs, wall_ms = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
cpu = ticks / tick
print(f"{mode:8s} mapper CPU {cpu:6.2f} s for {msgs} messages: {1e6 * cpu / msgs:6.1f} us/message; "
      f"all acknowledged after {wall_ms / 1000:.2f} s ({msgs / (wall_ms / 1000):.0f} messages/s)")
PY
}
for i in $(seq 1 "$REPEAT"); do
  run insecure "$i"
  run secured "$i"
done
