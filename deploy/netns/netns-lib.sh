# Network-namespace helpers: run tagfleet nodes as separate "hosts" on one machine.
#
# Source this file (bash). Every host is a network namespace "<prefix><host>" with one interface
# tf0 and an address in a private /24; all hosts hang off a bridge br0 in a switch namespace
# "<prefix>sw", through one veth pair each (tf0 in the host, v<host> on the bridge). Nothing is
# attached to the machine's own interfaces, so DDS traffic never leaves the namespaces. Each
# host gets its own Cyclone DDS config (interface tf0, multicast off, the other hosts as unicast
# peers). Needs root and iproute2 (deploy/install-deps.sh installs it).
#
#   tfns_require                         # fails with a reason unless ip netns can be used
#   tfns_create PREFIX STATE_DIR SUBNET HOST=OCTET...   # e.g. 10.231.0 mapper=1 a1=11
#   tfns_exec PREFIX HOST STATE_DIR CMD...               # runs CMD inside HOST with its config
#   tfns_cmd PREFIX HOST STATE_DIR                       # TFNS_CMD=(the prefix that does so)
#   tfns_link PREFIX HOST up|down                        # plugs / unplugs HOST's cable
#   tfns_destroy STATE_DIR                               # kills what runs inside, removes all
#
# Host names: 1-8 characters [a-z0-9]. PREFIX: 1-6 characters [a-z0-9], unique per set (tests
# use their pid) so that sets never collide.

tfns_require() {
  if [ "$(id -u)" -ne 0 ]; then
    echo "netns: needs root (ip netns add), running as uid $(id -u)" >&2
    return 1
  fi
  if ! command -v ip >/dev/null 2>&1; then
    echo "netns: the ip command is missing (install iproute2; deploy/install-deps.sh lists it)" >&2
    return 1
  fi
  local probe="tfprobe$$"
  local err
  if ! err=$(ip netns add "$probe" 2>&1); then
    echo "netns: 'ip netns add' does not work here: $err" >&2
    return 1
  fi
  if ! err=$(ip -n "$probe" link add tfprobe0 type veth peer name tfprobe1 2>&1); then
    ip netns del "$probe" 2>/dev/null
    echo "netns: cannot create veth pairs inside a namespace: $err" >&2
    return 1
  fi
  ip netns del "$probe"
}

_tfns_check_name() {
  [[ "$1" =~ ^[a-z0-9]{1,8}$ ]] || { echo "netns: bad host name '$1' (1-8 of a-z 0-9)" >&2; return 1; }
}

# Cyclone DDS config of one host: its own tf0, multicast off, every other host a unicast peer.
# SPDP every second so that a host whose link comes back is rediscovered at once; the default
# 10 s lease, so that an outage longer than that unmatches readers and writers (the agent's
# reconnect path) while a shorter one is bridged by DDS reliability.
_tfns_write_config() {
  local file=$1 self=$2
  shift 2
  {
    echo '<CycloneDDS xmlns="https://cdds.io/config">'
    echo '  <Domain id="any">'
    echo '    <General>'
    echo '      <Interfaces><NetworkInterface name="tf0"/></Interfaces>'
    echo '      <AllowMulticast>false</AllowMulticast>'
    echo '    </General>'
    echo '    <Discovery>'
    echo '      <ParticipantIndex>auto</ParticipantIndex>'
    echo '      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>'
    echo '      <SPDPInterval>1 s</SPDPInterval>'
    echo '      <LeaseDuration>10 s</LeaseDuration>'
    echo '      <Peers>'
    echo "        <Peer address=\"$self\"/>"
    local a
    for a in "$@"; do echo "        <Peer address=\"$a\"/>"; done
    echo '      </Peers>'
    echo '    </Discovery>'
    echo '  </Domain>'
    echo '</CycloneDDS>'
  } >"$file"
}

tfns_create() {
  local prefix=$1 state=$2 subnet=$3
  shift 3
  [[ "$prefix" =~ ^[a-z0-9]{1,6}$ ]] || { echo "netns: bad prefix '$prefix'" >&2; return 1; }
  [[ "$subnet" =~ ^10\.[0-9]+\.[0-9]+$ ]] || { echo "netns: subnet must be 10.X.Y, got '$subnet'" >&2; return 1; }
  mkdir -p "$state"
  local sw="${prefix}sw"
  : >"$state/namespaces"
  ip netns add "$sw" || return 1
  echo "$sw" >>"$state/namespaces"
  ip -n "$sw" link set lo up
  ip -n "$sw" link add br0 type bridge
  ip -n "$sw" link set br0 up
  local spec host octet ns addrs=()
  for spec in "$@"; do
    host=${spec%%=*}
    octet=${spec#*=}
    _tfns_check_name "$host" || return 1
    ns="${prefix}${host}"
    ip netns add "$ns" || return 1
    echo "$ns" >>"$state/namespaces"
    ip -n "$ns" link set lo up
    ip -n "$ns" link add tf0 type veth peer name "v${host}" netns "$sw" || return 1
    ip -n "$sw" link set "v${host}" master br0
    ip -n "$sw" link set "v${host}" up
    ip -n "$ns" addr add "${subnet}.${octet}/24" dev tf0
    ip -n "$ns" link set tf0 up
    echo "${subnet}.${octet}" >"$state/$host.addr"
    addrs+=("$host=${subnet}.${octet}")
  done
  local a self others
  for spec in "${addrs[@]}"; do
    host=${spec%%=*}
    self=${spec#*=}
    others=()
    for a in "${addrs[@]}"; do
      [ "$a" = "$spec" ] || others+=("${a#*=}")
    done
    _tfns_write_config "$state/$host.cyclonedds.xml" "$self" "${others[@]}"
  done
  echo "$*" >"$state/hosts"
}

# Runs a command inside HOST with CYCLONEDDS_URI pointing at that host's config.
tfns_exec() {
  local prefix=$1 host=$2 state=$3
  shift 3
  ip netns exec "${prefix}${host}" env CYCLONEDDS_URI="file://$state/$host.cyclonedds.xml" "$@"
}

# Sets the array TFNS_CMD to the command prefix that runs something inside HOST. For background
# processes: `"${TFNS_CMD[@]}" prog args &` gives $! = the program's own pid (ip netns exec and
# env both exec), so signals reach it; a function in the background would get a subshell's pid.
tfns_cmd() {
  local prefix=$1 host=$2 state=$3
  TFNS_CMD=(ip netns exec "${prefix}${host}" env CYCLONEDDS_URI="file://$state/$host.cyclonedds.xml")
}

# Unplugs or plugs a host's cable: both ends of its veth pair go down / up, so neither side can
# send and nothing is buffered in the kernel meanwhile.
tfns_link() {
  local prefix=$1 host=$2 state=$3
  ip -n "${prefix}${host}" link set tf0 "$state" && ip -n "${prefix}sw" link set "v${host}" "$state"
}

# Stops every process still running inside the set's namespaces (listed in STATE_DIR/namespaces;
# everything inside them was started by these scripts), then deletes the namespaces; deleting one
# deletes its veth ends.
tfns_destroy() {
  local state=$1 ns pids
  [ -f "$state/namespaces" ] || return 0
  local namespaces
  namespaces=$(cat "$state/namespaces")
  for ns in $namespaces; do
    pids=$(ip netns pids "$ns" 2>/dev/null || true)
    if [ -n "$pids" ]; then
      kill -TERM $pids 2>/dev/null || true
    fi
  done
  sleep 0.5
  for ns in $namespaces; do
    pids=$(ip netns pids "$ns" 2>/dev/null || true)
    if [ -n "$pids" ]; then
      kill -KILL $pids 2>/dev/null || true
    fi
    ip netns del "$ns" 2>/dev/null || true
  done
  rm -f "$state/namespaces"
}
