#!/usr/bin/env bash
# Entrypoint of the agent container: gives each replica of `docker compose up --scale agent=N`
# its own robot id, the same one across restarts of that container, then runs tagfleet-agent
# as that robot with the remaining arguments.
#
# Ids r1..rMAX are claimed in the shared claims folder ($TAGFLEET_CLAIMS_DIR, a volume all
# agent replicas mount) by holding an flock on <id>.lock for the agent's lifetime, so two running
# replicas never hold the same id. <id>.owner names the container that claimed it ($HOSTNAME,
# which Docker keeps across restarts of one container): a restarted container takes its own id
# back (waiting for the lock if its previous run is still exiting); a new container takes the
# lowest id no container owns, or, when every id has an owner, the lowest one no agent holds.
# TAGFLEET_ROBOT set explicitly skips the claim.
#
# Per-robot state (the agent's spool, in XDG_STATE_HOME) lives under $TAGFLEET_ROBOTS_DIR/<id>/,
# keyed by the robot id, not by the container. So do its DDS Security credentials
# (credentials-lib.sh): the agent runs with TAGFLEET_DDS_IDENTITY set to the identity of the id
# it claimed, and no other. Started as root (the compose file), the entrypoint claims, then drops
# to that robot's own uid, which owns its identity directory (0700) and key (0600): the agent
# cannot read another robot's key. Without that identity it refuses to start;
# TAGFLEET_INSECURE=1 runs without security, loudly.
set -euo pipefail
# shellcheck source-path=SCRIPTDIR
source "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/credentials-lib.sh"

claims=${TAGFLEET_CLAIMS_DIR:-/var/lib/tagfleet/claims}
max=$TF_MAX_ROBOTS
agent=${TAGFLEET_AGENT_BIN:-tagfleet-agent}
me=${TAGFLEET_CONTAINER_ID:-${HOSTNAME:-$(hostname)}}

log() { echo "agent-entrypoint: $*" >&2; }

claim() {  # claim ID [WAIT_S]: takes the lock on fd 9; true on success
  exec 9>"$claims/$1.lock"
  if flock -w "${2:-0}" 9; then
    echo "$me" >"$claims/$1.owner.tmp" && mv "$claims/$1.owner.tmp" "$claims/$1.owner"
    return 0
  fi
  exec 9>&-
  return 1
}

robot=${TAGFLEET_ROBOT:-}
if [ -z "$robot" ]; then
  mkdir -p "$claims"
  mine=$(grep -lx -- "$me" "$claims"/*.owner 2>/dev/null | head -n 1 || true)
  if [ -n "$mine" ]; then
    robot=$(basename "$mine" .owner)
    claim "$robot" 30 || { log "robot id $robot (owned by $me) is held by another agent"; exit 1; }
  else
    for pass in unowned any; do
      for ((i = 1; i <= max; i++)); do
        [ $pass = unowned ] && [ -s "$claims/r$i.owner" ] && continue
        if claim "r$i"; then robot=r$i; break 2; fi
      done
    done
    [ -n "$robot" ] || { log "all $max robot ids are in use in $claims (raise TAGFLEET_MAX_ROBOTS)"; exit 1; }
  fi
fi
log "robot id $robot"
state=${TAGFLEET_ROBOTS_DIR:-/var/lib/tagfleet/robots}/$robot
mkdir -p "$state"
run_as=()
if [ "$(id -u)" = 0 ]; then
  if ! uid=$(tf_robot_uid "$robot"); then
    log "robot id $robot has no uid of its own (only r1..r$max do): not running it as root"
    exit 2
  fi
  [ "$(stat -c %u "$state")" = "$uid" ] || chown -R "$uid:$uid" "$state"
  run_as=(setpriv "--reuid=$uid" "--regid=$uid" --clear-groups --no-new-privs --inh-caps=-all)
else
  uid=$(id -u)
fi
if [ "$TF_INSECURE" = 1 ]; then
  tf_insecure_warning agent-entrypoint
  unset TAGFLEET_DDS_IDENTITY
else
  identity=$(tf_robot_identity_dir "$robot")
  if ! why=$(tf_check_identity "$identity" "$robot" "$uid"); then
    log "robot $robot: $why; not running insecure (TAGFLEET_INSECURE=1 does, for development)"
    exit 2
  fi
  export TAGFLEET_DDS_IDENTITY=$identity
  log "robot $robot: DDS identity $identity, uid $uid"
fi
# The agent's default spool ($XDG_STATE_HOME/tagfleet/spool-ID) and anything else it keeps go
# to the robot's state folder, which its uid owns, not to root's or the container's home.
export TAGFLEET_ROBOT=$robot TAGFLEET_ROBOT_STATE_DIR=$state HOME=$state XDG_STATE_HOME=$state
# exec keeps fd 9, so the claim lasts as long as the agent runs.
exec "${run_as[@]}" "$agent" --robot "$robot" "$@"
