# shellcheck shell=bash
# DDS Security credentials of the container deployment (docs/deploy.md, "Credentials"): where
# they live and who owns them. Sourced by provision-credentials.sh (which issues them) and by the
# two entrypoints (which use them), so that the paths and owners are defined here only.
#
#   $TAGFLEET_CREDENTIALS_DIR/NAME/          a service's identity (its own volume), e.g. mapper
#   $TAGFLEET_CREDENTIALS_DIR/robots/ID/     robot ID's identity, in the robots' credential volume
#
# Each robot rN has its own user id, $TAGFLEET_ROBOT_UID_BASE + N: its identity directory (0700)
# and key (0600) belong to that uid, and the agent entrypoint drops to it before it runs the
# agent, so an agent process can read its own robot's key and no other robot's.

TF_CREDENTIALS_DIR=${TAGFLEET_CREDENTIALS_DIR:-/srv/tagfleet/credentials}
TF_MAX_ROBOTS=${TAGFLEET_MAX_ROBOTS:-64}
TF_ROBOT_UID_BASE=${TAGFLEET_ROBOT_UID_BASE:-20000}
# TAGFLEET_INSECURE=1 (deploy/docker-compose.insecure.yml): no credentials, no DDS Security.
# shellcheck disable=SC2034  # used by the scripts that source this file
TF_INSECURE=${TAGFLEET_INSECURE:-0}

tf_robot_identity_dir() { echo "$TF_CREDENTIALS_DIR/robots/$1"; }

tf_robot_uid() {  # tf_robot_uid ID: the uid of robot rN; fails for an id that is not r1..rMAX
  [[ $1 =~ ^r([1-9][0-9]*)$ ]] && [ "${BASH_REMATCH[1]}" -le "$TF_MAX_ROBOTS" ] || return 1
  echo $((TF_ROBOT_UID_BASE + BASH_REMATCH[1]))
}

tf_insecure_warning() {  # tf_insecure_warning WHO: the banner of a deliberately insecure run
  local line='!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!'
  {
    echo "$line"
    echo "$1: WARNING: INSECURE (TAGFLEET_INSECURE=1): DDS Security is OFF. Any process that"
    echo "$1: reaches this network can join the fleet, read everything and publish as any robot"
    echo "$1: or service. For development only (docs/deploy.md, \"Insecure development variant\")."
    echo "$line"
  } >&2
}

# tf_check_identity DIR NAME UID: DIR is NAME's identity, for a process of user UID: its
# certificate names NAME, and its key is UID's file, readable by nobody else (mode 0600).
# Prints what is wrong and fails otherwise.
tf_check_identity() {
  local dir=$1 name=$2 uid=$3 f
  for f in dds-security.properties cert.pem key.pem identity_ca.pem permissions.p7s \
    governance.p7s; do
    if [ ! -r "$dir/$f" ]; then
      echo "no readable $dir/$f (the credentials service provisions it)"
      return 1
    fi
  done
  local owner mode
  read -r owner mode < <(stat -c '%u %a' "$dir/key.pem")
  if [ "$owner" != "$uid" ] || [ "$mode" != 600 ]; then
    echo "$dir/key.pem is uid $owner mode $mode, not uid $uid mode 600"
    return 1
  fi
  command -v openssl >/dev/null || return 0
  local subject part
  subject=$(openssl x509 -in "$dir/cert.pem" -noout -subject -nameopt RFC2253 2>/dev/null) ||
    { echo "$dir/cert.pem is not a certificate"; return 1; }
  IFS=, read -r -a parts <<<"${subject#subject=}"
  for part in "${parts[@]}"; do [ "$part" = "CN=$name" ] && return 0; done
  echo "$dir/cert.pem is not $name's ($subject)"
  return 1
}
