# Shared helpers of the fleet tests (tests/fleet_*_test.sh). Source after `set -euo pipefail`.
#
# Every test is self-contained: its own work directory, its own DDS domain (claimed with a lock
# among 201..230, so that fleet tests running in parallel, or next to the transport unit tests
# that use 1..200, never see each other's traffic), every child recorded and stopped on exit.
# DDS traffic stays on loopback (deploy/cyclonedds/loopback.xml) unless a test builds its own
# network namespaces.

FLEET_NAME=${FLEET_NAME:-fleet}
FLEET_SRC=${TAGFLEET_SOURCE_DIR:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}
FLEET_BIN=${TAGFLEET_BIN_DIR:-$FLEET_SRC/build/bin}
export CYCLONEDDS_URI="file://$FLEET_SRC/deploy/cyclonedds/loopback.xml"
FLEET_PIDS=()
FLEET_CLEANUPS=()
FLEET_SECURED_LOGS=()
FLEET_WORK=$(mktemp -d "${TMPDIR:-/tmp}/tagfleet-$FLEET_NAME.XXXXXX")
FLEET_T0=$(date +%s)

fleet_log() { echo "[$FLEET_NAME $(( $(date +%s) - FLEET_T0 ))s] $*"; }
fleet_fail() {
  echo "[$FLEET_NAME] FAIL: $*" >&2
  exit 1
}

# Stops every recorded child (TERM, then KILL), runs the test's own cleanups (FLEET_CLEANUPS,
# e.g. deleting network namespaces), and removes the work directory; after a failure the
# directory is kept and the tail of every log printed.
fleet_cleanup() {
  local rc=$?
  set +e
  local pid
  for pid in "${FLEET_PIDS[@]}"; do kill -TERM "$pid" 2>/dev/null; done
  for pid in "${FLEET_PIDS[@]}"; do
    for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
  done
  local c
  for c in "${FLEET_CLEANUPS[@]}"; do eval "$c"; done
  # A secured run (FLEET_SECURE=1) passes only if every mapper, agent and inventory it started
  # did run with its identity.
  if [ $rc -eq 0 ]; then
    for c in "${FLEET_SECURED_LOGS[@]}"; do
      grep -q "DDS Security on: identity" "$c" && continue
      echo "[$FLEET_NAME] FAIL: $(basename "$c" .log) did not run secured" >&2
      rc=1
    done
  fi
  if [ $rc -ne 0 ] && [ $rc -ne 77 ]; then  # 77: skipped (SKIP_RETURN_CODE)
    echo "[$FLEET_NAME] failed (exit $rc); logs kept in $FLEET_WORK" >&2
    local f
    for f in "$FLEET_WORK"/*.log; do
      [ -f "$f" ] || continue
      echo "----- tail of $f" >&2
      tail -n 25 "$f" >&2
    done
  elif [ -n "${FLEET_KEEP_WORK:-}" ]; then  # FLEET_KEEP_WORK=1 keeps a passing run's files too
    echo "[$FLEET_NAME] work directory kept: $FLEET_WORK" >&2
  else
    rm -rf "$FLEET_WORK"
  fi
  exit $rc
}
trap fleet_cleanup EXIT
trap 'exit 130' INT TERM

fleet_require_bins() {
  local b
  for b in "$@"; do
    [ -x "$FLEET_BIN/$b" ] || fleet_fail "$FLEET_BIN/$b is missing (build first)"
  done
}

# Claims a DDS domain id in 201..230 for this test (lock held until the test exits).
fleet_claim_domain() {
  local d
  for d in $(seq 201 230); do
    exec {FLEET_DOMAIN_FD}>"${TMPDIR:-/tmp}/tagfleet-dds-domain-$d.lock"
    if flock -n "$FLEET_DOMAIN_FD"; then
      FLEET_DOMAIN=$d
      fleet_log "DDS domain $d, CYCLONEDDS_URI=$CYCLONEDDS_URI"
      fleet_secure_init
      return 0
    fi
    exec {FLEET_DOMAIN_FD}>&-
  done
  fleet_fail "no free DDS domain among 201..230"
}

# FLEET_SECURE=1 runs a test's processes secured (docs/security.md): credentials for robots
# r1..r5 and the mapper, inventory and operator identities in $FLEET_WORK/credentials, the test
# shell itself (probes, queries) as the operator, and each spawned process with the identity its
# command line names (fleet_identity_for). Called by fleet_claim_domain, or by the first
# fleet_spawn of a test that claims no domain (it runs in namespaces of its own).
fleet_secure_init() {
  [ "${FLEET_SECURE:-0}" = 1 ] && [ -z "${FLEET_IDENTITIES:-}" ] || return 0
  command -v openssl >/dev/null || fleet_fail "FLEET_SECURE=1 needs openssl"
  FLEET_IDENTITIES=$FLEET_WORK/credentials/identities
  bash "$FLEET_SRC/deploy/security/make-credentials.sh" --out "$FLEET_WORK/credentials" \
    --robots r1,r2,r3,r4,r5 --quiet || fleet_fail "making the test's credentials failed"
  export TAGFLEET_DDS_IDENTITY=$FLEET_IDENTITIES/operator
  fleet_log "secured: identities in $FLEET_IDENTITIES"
}

# fleet_identity_for CMD... : the identity directory for a command line (secured runs): the
# mapper's, the inventory's, the robot's of an agent's --robot, or the operator's.
fleet_identity_for() {
  local line="$*" robot
  case $line in
    *tagfleet-mapper*) echo "$FLEET_IDENTITIES/mapper" ;;
    *tagfleet-inventory*) echo "$FLEET_IDENTITIES/inventory" ;;
    *tagfleet-agent*)
      robot=""
      [[ $line =~ --robot[\ =]([A-Za-z0-9_.-]+) ]] && robot=${BASH_REMATCH[1]}
      [ -d "$FLEET_IDENTITIES/$robot" ] || fleet_fail "no test identity for robot '$robot'"
      echo "$FLEET_IDENTITIES/$robot" ;;
    *) echo "$FLEET_IDENTITIES/operator" ;;
  esac
}

# fleet_spawn NAME CMD... : runs CMD in the background, output to $FLEET_WORK/NAME.log; sets
# FLEET_LAST_PID. A command that sets TAGFLEET_DDS_IDENTITY itself (env ...) keeps its own.
fleet_spawn() {
  local name=$1
  shift
  fleet_secure_init
  if [ -n "${FLEET_IDENTITIES:-}" ] && [[ "$*" != *TAGFLEET_DDS_IDENTITY* ]]; then
    local identity
    identity=$(fleet_identity_for "$@") || exit 1
    set -- env "TAGFLEET_DDS_IDENTITY=$identity" "$@"
    [[ $identity == */operator ]] || FLEET_SECURED_LOGS+=("$FLEET_WORK/$name.log")
  fi
  "$@" >"$FLEET_WORK/$name.log" 2>&1 &
  FLEET_LAST_PID=$!
  FLEET_PIDS+=("$FLEET_LAST_PID")
}

# fleet_wait PID TIMEOUT_S : waits for a child; prints nothing; returns its exit code, or 124
# if it is still running after the timeout (it is left running).
fleet_wait() {
  local pid=$1 timeout=$2 end
  end=$(( $(date +%s) + timeout ))
  while kill -0 "$pid" 2>/dev/null; do
    [ "$(date +%s)" -lt "$end" ] || return 124
    sleep 0.2
  done
  local rc=0
  wait "$pid" || rc=$?
  return $rc
}

# fleet_wait_agents TIMEOUT_S PID... : waits for each agent; fails the test on the first that
# does not exit 0 within the timeout (counted per agent, from when its wait begins).
fleet_wait_agents() {
  local timeout=$1 pid rc
  shift
  for pid in "$@"; do
    rc=0
    fleet_wait "$pid" "$timeout" || rc=$?
    [ $rc -eq 0 ] || fleet_fail "agent (pid $pid) exited with $rc"
  done
}

# fleet_wait_for_log FILE REGEX TIMEOUT_S
fleet_wait_for_log() {
  local file=$1 re=$2 timeout=$3 end
  end=$(( $(date +%s) + timeout ))
  until grep -Eq "$re" "$file" 2>/dev/null; do
    [ "$(date +%s)" -lt "$end" ] || return 1
    sleep 0.2
  done
}

# A calibration trained on a simulated corridor (400 m, seed 7) for the mapper's default model
# only (measure single, theta_D 1 m), shared by the fleet tests and cached next to the binaries:
# built once, under a lock, by whichever test needs it first.
fleet_calibration() {
  local cache="$FLEET_BIN/../fleet-test-cache"
  mkdir -p "$cache"
  FLEET_CALIBRATION="$cache/calibration-corridor-7-400m-single-1m.tfcal"
  (
    flock 8
    if [ ! -s "$FLEET_CALIBRATION" ]; then
      "$FLEET_BIN/tagfleet" simulate --scenario corridor --seed 7 --length 400 \
        --out "$cache/corridor-7-400m" >"$cache/calibration.log" 2>&1 || exit 1
      "$FLEET_BIN/tagfleet" calibrate --dataset "$cache/corridor-7-400m" --measure single --theta-d 1 \
        --out "$FLEET_CALIBRATION.partial" >>"$cache/calibration.log" 2>&1 || exit 1
      mv "$FLEET_CALIBRATION.partial" "$FLEET_CALIBRATION"
    fi
  ) 8>"$cache/calibration.lock" || fleet_fail "calibration failed: $(tail -n 5 "$cache/calibration.log")"
  fleet_log "calibration $FLEET_CALIBRATION"
}

# fleet_dataset DIR SEED LENGTH_M [SCENARIO] : the small three-robot warehouse (or SCENARIO) the
# tests replay.
fleet_dataset() {
  "$FLEET_BIN/tagfleet" simulate --scenario "${4:-warehouse}" --seed "$2" --robots 3 --length "$3" \
    --out "$1" >"$FLEET_WORK/simulate.log" 2>&1 || fleet_fail "simulate: $(tail -n 5 "$FLEET_WORK/simulate.log")"
  fleet_log "dataset $1: $(grep -Eo '[0-9]+ inquiries' "$FLEET_WORK/simulate.log" | head -n 1)"
}

# fleet_robot_messages DATASET ROBOT : "INQUIRIES ODOMETRY", the robot's message counts in a
# dataset, e.g. `read -r inq odo < <(fleet_robot_messages "$ds" r1)`.
fleet_robot_messages() {
  echo "$(grep -c "\"robot\":\"$2\"" "$1/rfid.jsonl") $(grep -c "^$2," "$1/odometry.csv")"
}

# fleet_start_poses DATASET : "--start-pose ROBOT=x,y,theta" (one word per line) for every robot
# of the dataset: its docking station, the true pose at its first ground-truth sample, so that
# the map frame is the simulator's.
fleet_start_poses() {
  python3 - "$1/ground_truth.csv" <<'PY'
import csv, sys
first = {}
for r in csv.DictReader(open(sys.argv[1])):
    first.setdefault(r["robot"], r)
for robot, r in first.items():
    print("--start-pose")
    print(f"{robot}={r['x']},{r['y']},{r['theta']}")
PY
}

# fleet_simulate OUT SCENARIO SEED LENGTH_M : one robot's simulated dataset.
fleet_simulate() {
  "$FLEET_BIN/tagfleet" simulate --scenario "$2" --seed "$3" --length "$4" --out "$1" \
    >"$1.log" 2>&1 || fleet_fail "simulate $2 (seed $3): $(tail -n 5 "$1.log")"
}

# fleet_tag_training : two short training drives in $FLEET_WORK for the tag-mapping tests: a
# corridor (corridor/, the loop-closure models) and a supermarket drive (site/, the detection
# model from a drive at the site).
fleet_tag_training() {
  fleet_simulate "$FLEET_WORK/corridor" corridor 3 120
  fleet_simulate "$FLEET_WORK/site" supermarket 41 120
}

# fleet_mapper NAME DATA_DIR [extra mapper args...] : starts a mapper in the test's domain.
# --no-tags: the tests check trajectories; tag mapping at shutdown would take minutes.
fleet_mapper() {
  local name=$1 data=$2
  shift 2
  fleet_spawn "$name" "$FLEET_BIN/tagfleet-mapper" --data "$data" --calibration "$FLEET_CALIBRATION" \
    --domain "$FLEET_DOMAIN" --no-tags "$@"
  FLEET_MAPPER_PID=$FLEET_LAST_PID
}

# fleet_agent ROBOT SOURCE RATE TIMEOUT_S [extra agent args...] : sets FLEET_LAST_PID.
fleet_agent() {
  local robot=$1 source=$2 rate=$3 timeout=$4
  shift 4
  fleet_spawn "agent-$robot" "$FLEET_BIN/tagfleet-agent" --robot "$robot" --source "$source" \
    --rate "$rate" --timeout-s "$timeout" --domain "$FLEET_DOMAIN" "$@"
}

# fleet_stop_mapper PID TIMEOUT_S : SIGTERM (final optimisation, estimated.csv) and wait.
fleet_stop_mapper() {
  kill -TERM "$1" 2>/dev/null || true
  local rc=0
  fleet_wait "$1" "$2" || rc=$?
  [ $rc -eq 0 ] || fleet_fail "mapper exited with $rc after SIGTERM (124: did not stop in $2 s)"
}

# fleet_counter FILE NAME : one counter of a saved fleet_probe output.
fleet_counter() {
  awk -v n="$2" '$1 == n { print $2 }' "$1"
}

# fleet_probe NODE TIMEOUT_S CONDITIONS... : the node's heartbeat counters (status-probe).
fleet_probe() {
  local node=$1 timeout=$2
  shift 2
  local args=()
  local c
  for c in "$@"; do args+=(--until "$c"); done
  "$FLEET_BIN/tagfleet-status-probe" --node "$node" --timeout-s "$timeout" \
    --domain "$FLEET_DOMAIN" "${args[@]}"
}
