#!/usr/bin/env bash
# The deployment files as written: the systemd units pass `systemd-analyze verify` with their
# binaries at the build's paths, and every option of each unit's ExecStart is one the program it
# starts lists in its --help.
set -euo pipefail

FLEET_NAME=deploy_config
source "$(dirname "$0")/fleet_lib.sh"
fleet_require_bins tagfleet-mapper tagfleet-inventory tagfleet-agent
src=${TAGFLEET_SOURCE_DIR:?}

if ! command -v systemd-analyze >/dev/null; then
  echo "systemd-analyze not installed: skipping the unit checks" >&2
  exit 77
fi
units=$FLEET_WORK/units
mkdir -p "$units"
for f in "$src"/deploy/systemd/*.service; do
  sed "s#/opt/tagfleet/bin#$FLEET_BIN#g" "$f" >"$units/$(basename "$f")"
done
# A template unit is verified through an instance.
cp "$units/tagfleet-agent@.service" "$units/tagfleet-agent@r1.service"
systemd-analyze verify "$units/tagfleet-mapper.service" "$units/tagfleet-inventory.service" \
  "$units/tagfleet-agent@r1.service" >"$FLEET_WORK/verify.log" 2>&1 ||
  fleet_fail "systemd-analyze verify: $(cat "$FLEET_WORK/verify.log")"
fleet_log "systemd-analyze verify: 3 units ok"

for f in "$src"/deploy/systemd/*.service; do
  line=$(sed -n 's/^ExecStart=//p' "$f")
  prog=$FLEET_BIN/$(basename "${line%% *}")
  "$prog" --help >"$FLEET_WORK/help.txt" 2>&1 || fleet_fail "$prog --help failed"
  for opt in $(grep -oE -- '--[a-z0-9-]+' <<<"$line"); do
    grep -qE -- "(^|[ ,])$opt([ =,]|$)" "$FLEET_WORK/help.txt" ||
      fleet_fail "$(basename "$f"): $(basename "$prog") has no option $opt"
  done
done
fleet_log "every ExecStart option exists"

# The compose file: it parses, and every command's options are the program's.
python3 - "$src/deploy/docker-compose.yml" >"$FLEET_WORK/compose-commands.txt" <<'PY' ||
import sys, yaml
doc = yaml.safe_load(open(sys.argv[1]))
for name, svc in doc["services"].items():
    cmd = svc.get("command") or []
    entry = svc.get("entrypoint") or []
    if entry and entry[0].endswith("agent-entrypoint.sh"):
        cmd = ["tagfleet-agent"] + cmd  # the entrypoint runs the agent with these arguments
    if not cmd or cmd[0] == "bash":
        cmd = [" ".join(cmd)]
    print(name + "\t" + "\t".join(cmd))
PY
  fleet_fail "docker-compose.yml does not parse"
while IFS=$'\t' read -r service prog rest; do
  case "$prog" in
    tagfleet*) ;;
    *)  # A shell step: check the tagfleet commands it runs.
      for sub in $(grep -oE 'tagfleet [a-z-]+' <<<"$prog" | awk '{print $2}' | sort -u); do
        "$FLEET_BIN/tagfleet" "$sub" --help >"$FLEET_WORK/help.txt" 2>&1 ||
          fleet_fail "compose $service: tagfleet $sub --help failed"
        for opt in $(grep -oE "tagfleet $sub [^&;]*" <<<"$prog" | grep -oE -- '--[a-z0-9-]+'); do
          grep -qE -- "(^|[ ,])$opt([ =,]|$)" "$FLEET_WORK/help.txt" ||
            fleet_fail "compose $service: tagfleet $sub has no option $opt"
        done
      done
      continue ;;
  esac
  "$FLEET_BIN/$prog" --help >"$FLEET_WORK/help.txt" 2>&1 || fleet_fail "compose $service: $prog --help failed"
  for opt in $(tr '\t' '\n' <<<"$rest" | grep -E -- '^--'); do
    grep -qE -- "(^|[ ,])$opt([ =,]|$)" "$FLEET_WORK/help.txt" ||
      fleet_fail "compose $service: $prog has no option $opt"
  done
done <"$FLEET_WORK/compose-commands.txt"
fleet_log "compose: $(cut -f1 "$FLEET_WORK/compose-commands.txt" | tr '\n' ' ')parse, every option exists"

# The agent entrypoint on the host, with a stand-in agent: replicas claim distinct robot ids, a
# restarted container gets its own id back, and each robot's state folder is keyed by its id.
stub=$FLEET_WORK/stub-agent
cat >"$stub" <<'SH'
#!/usr/bin/env bash
echo "$TAGFLEET_ROBOT $TAGFLEET_ROBOT_STATE_DIR $*" >"$STUB_OUT"
exec sleep 30
SH
chmod +x "$stub"
entry=$src/deploy/docker/agent-entrypoint.sh
run_replica() {  # run_replica NAME: one "container" (NAME stands for its id), in the background
  STUB_OUT=$FLEET_WORK/$1.out TAGFLEET_AGENT_BIN=$stub TAGFLEET_CLAIMS_DIR=$FLEET_WORK/claims \
    TAGFLEET_ROBOTS_DIR=$FLEET_WORK/robots TAGFLEET_CONTAINER_ID=$1 \
    "$entry" --source sim:warehouse:1 >"$FLEET_WORK/$1.log" 2>&1 &
  FLEET_LAST_PID=$!
}
wait_out() { for _ in $(seq 50); do [ -s "$FLEET_WORK/$1.out" ] && return 0; sleep 0.1; done; fleet_fail "replica $1 did not start: $(cat "$FLEET_WORK/$1.log")"; }
run_replica a; pid_a=$FLEET_LAST_PID; wait_out a
run_replica b; pid_b=$FLEET_LAST_PID; wait_out b
read -r id_a state_a args_a <"$FLEET_WORK/a.out"
read -r id_b _ _ <"$FLEET_WORK/b.out"
[ "$id_a" = r1 ] && [ "$id_b" = r2 ] || fleet_fail "replicas claimed $id_a and $id_b, expected r1 and r2"
[ "$state_a" = "$FLEET_WORK/robots/r1" ] && [ -d "$state_a" ] || fleet_fail "r1's state folder is $state_a"
[[ $args_a == "--robot r1 --source sim:warehouse:1" ]] || fleet_fail "agent arguments: $args_a"
kill "$pid_a"; wait "$pid_a" 2>/dev/null || true
rm -f "$FLEET_WORK/a.out"
run_replica c; pid_c=$FLEET_LAST_PID; wait_out c   # a new container while a is down
run_replica a; pid_a=$FLEET_LAST_PID; wait_out a   # a restarts
read -r id_c _ _ <"$FLEET_WORK/c.out"
read -r id_a2 _ _ <"$FLEET_WORK/a.out"
[ "$id_c" = r3 ] || fleet_fail "a new replica took $id_c, expected the unowned r3"
[ "$id_a2" = r1 ] || fleet_fail "the restarted replica came back as $id_a2, not r1"
kill "$pid_a" "$pid_b" "$pid_c" 2>/dev/null || true
fleet_log "agent entrypoint: replicas r1, r2, r3; a restarted replica keeps r1"
fleet_log "PASS"
