#!/usr/bin/env bash
# Runs the fleet (mapper, inventory, agents) as separate hosts in network namespaces on this
# machine: one namespace per host, joined by a bridge in a private subnet that exists only
# between them (netns-lib.sh). The same processes and configs as on a real site, except that
# each host's Cyclone config is generated for its namespace. Needs root.
#
#   fleet-netns.sh up    --state DIR [--prefix P] [--subnet 10.231.0] [--agents 3]
#   fleet-netns.sh start --state DIR --bin BUILD/bin --data DATA_DIR --calibration FILE
#                        --source replay:DATASET|sim:SCENARIO[:SEED] [--rate X] [--timeout-s T]
#   fleet-netns.sh link  --state DIR HOST up|down     # unplug / plug a host (e.g. a1)
#   fleet-netns.sh wait  --state DIR [--timeout-s T]  # until every agent has exited; their codes
#   fleet-netns.sh stop  --state DIR                  # SIGTERM mapper (writes estimated.csv), rest
#   fleet-netns.sh down  --state DIR                  # kill whatever is left, delete namespaces
#
# Hosts: mapper (.1), inventory (.2), a1..aN (.11..); agent aK is robot rK. Logs and pids go to
# the state directory. Example:
#   sudo deploy/netns/fleet-netns.sh up --state /tmp/fleet
#   sudo deploy/netns/fleet-netns.sh start --state /tmp/fleet --bin build/bin --data /tmp/fleet/data \
#        --calibration out/calibration.pb --source replay:out/warehouse --rate 20
#   sudo deploy/netns/fleet-netns.sh link --state /tmp/fleet a2 down; sleep 20
#   sudo deploy/netns/fleet-netns.sh link --state /tmp/fleet a2 up
#   sudo deploy/netns/fleet-netns.sh wait --state /tmp/fleet && sudo deploy/netns/fleet-netns.sh stop --state /tmp/fleet
#   sudo deploy/netns/fleet-netns.sh down --state /tmp/fleet
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=netns-lib.sh
source "$here/netns-lib.sh"

usage() { sed -n '2,25p' "$0" >&2; exit 2; }
[ $# -ge 1 ] || usage
cmd=$1
shift
state="" prefix="tf$$" subnet="10.231.0" agents=3 bin="" data="" calibration="" source_spec=""
rate=20 timeout_s=0 positional=()
while [ $# -gt 0 ]; do
  case $1 in
    --state) state=$2; shift 2 ;;
    --prefix) prefix=$2; shift 2 ;;
    --subnet) subnet=$2; shift 2 ;;
    --agents) agents=$2; shift 2 ;;
    --bin) bin=$2; shift 2 ;;
    --data) data=$2; shift 2 ;;
    --calibration) calibration=$2; shift 2 ;;
    --source) source_spec=$2; shift 2 ;;
    --rate) rate=$2; shift 2 ;;
    --timeout-s) timeout_s=$2; shift 2 ;;
    -h|--help) usage ;;
    *) positional+=("$1"); shift ;;
  esac
done
[ -n "$state" ] || { echo "fleet-netns: --state DIR is required" >&2; exit 2; }

read_prefix() {
  [ -f "$state/prefix" ] || { echo "fleet-netns: $state is not set up (run up first)" >&2; exit 1; }
  prefix=$(cat "$state/prefix")
}

# Starts a detached process inside a host; its pid (as seen from here) goes to STATE/NAME.pid.
spawn() {
  local host=$1 name=$2
  shift 2
  tfns_cmd "$prefix" "$host" "$state"
  "${TFNS_CMD[@]}" "$@" >"$state/$name.log" 2>&1 &
  echo $! >"$state/$name.pid"
}

case $cmd in
  up)
    tfns_require
    [[ "$agents" =~ ^[1-9][0-9]?$ ]] || { echo "fleet-netns: --agents 1..99" >&2; exit 2; }
    hosts=(mapper=1 inventory=2)
    for k in $(seq 1 "$agents"); do hosts+=("a$k=$((10 + k))"); done
    mkdir -p "$state"
    echo "$prefix" >"$state/prefix"
    tfns_create "$prefix" "$state" "$subnet" "${hosts[@]}"
    echo "fleet-netns: hosts ${hosts[*]} in $subnet.0/24 (namespaces ${prefix}*), configs in $state"
    ;;
  start)
    read_prefix
    for v in bin data calibration source_spec; do
      [ -n "${!v}" ] || { echo "fleet-netns: start needs --${v/_spec/}" >&2; exit 2; }
    done
    bin=$(cd "$bin" && pwd)
    mkdir -p "$data"
    spawn mapper mapper "$bin/tagfleet-mapper" --data "$data" --calibration "$calibration"
    if [ -x "$bin/tagfleet-inventory" ]; then
      spawn inventory inventory "$bin/tagfleet-inventory"
    else
      echo "fleet-netns: no $bin/tagfleet-inventory yet; inventory host left idle"
    fi
    for host in $(cat "$state/hosts" | tr ' ' '\n' | sed 's/=.*//' | grep '^a'); do
      robot="r${host#a}"
      spawn "$host" "agent-$host" "$bin/tagfleet-agent" --robot "$robot" --source "$source_spec" \
        --rate "$rate" --timeout-s "$timeout_s"
    done
    echo "fleet-netns: started; logs in $state/*.log"
    ;;
  link)
    read_prefix
    [ ${#positional[@]} -eq 2 ] || { echo "fleet-netns: link HOST up|down" >&2; exit 2; }
    tfns_link "$prefix" "${positional[0]}" "${positional[1]}"
    echo "fleet-netns: link of ${positional[0]} ${positional[1]}"
    ;;
  wait)
    read_prefix
    rc=0
    deadline=$(( $(date +%s) + (timeout_s > 0 ? timeout_s : 1000000) ))
    for f in "$state"/agent-*.pid; do
      pid=$(cat "$f")
      while kill -0 "$pid" 2>/dev/null && [ "$(date +%s)" -lt "$deadline" ]; do sleep 0.5; done
      if kill -0 "$pid" 2>/dev/null; then
        echo "fleet-netns: $(basename "$f" .pid) still running after the timeout" >&2
        rc=1
        continue
      fi
      wait "$pid" 2>/dev/null && code=0 || code=$?
      # Not our child when wait runs in another invocation: the agent's last log line says.
      echo "fleet-netns: $(basename "$f" .pid): $(tail -n 1 "$state/$(basename "$f" .pid).log")"
    done
    exit $rc
    ;;
  stop)
    read_prefix
    for f in "$state"/mapper.pid "$state"/inventory.pid "$state"/agent-*.pid; do
      [ -f "$f" ] || continue
      pid=$(cat "$f")
      kill -TERM "$pid" 2>/dev/null || true
    done
    for f in "$state"/mapper.pid "$state"/inventory.pid "$state"/agent-*.pid; do
      [ -f "$f" ] || continue
      pid=$(cat "$f")
      for _ in $(seq 1 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    done
    echo "fleet-netns: stopped"
    ;;
  down)
    read_prefix
    tfns_destroy "$state"
    echo "fleet-netns: removed namespaces ${prefix}*"
    ;;
  *) usage ;;
esac
