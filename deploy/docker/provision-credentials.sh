#!/usr/bin/env bash
# The `credentials` service of the compose deployment (docs/deploy.md, "Credentials"): a one-shot
# step, before the mapper, the inventory and the agents start, that keeps the fleet's DDS
# Security credentials issued and installed. See --help.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# shellcheck source-path=SCRIPTDIR
source "$here/credentials-lib.sh"

usage() {
  cat <<'EOF'
Usage: provision-credentials.sh [--rotate NAME|all]... [--revoke NAME]...

Issues, with deploy/security/make-credentials.sh, the fleet CA (once) and every identity that
has none yet: the services' (mapper, inventory, operator) and one per robot id r1..rMAX. Then
installs each into where its user reads it:

  $TAGFLEET_PKI_DIR                          the CA and the master copies (a volume that only
                                             this step mounts)
  $TAGFLEET_CREDENTIALS_DIR/NAME/            a service's identity (its own volume), owned by
                                             $TAGFLEET_SERVICE_OWNER
  $TAGFLEET_CREDENTIALS_DIR/robots/rN/       robot rN's, owned by uid TAGFLEET_ROBOT_UID_BASE+N

Directories 0700, key.pem 0600. Running again issues only what is missing, so it runs at every
`docker compose up`. Must run as root (it gives each robot's key to that robot's uid).

Options:
  --rotate NAME   a new key and certificate for NAME (a robot id or a service); "all" for all
  --revoke NAME   revoke NAME's current certificate (every identity gets the new crl.pem) and
                  issue NAME a new one
  -h, --help      this text

Environment: TAGFLEET_PKI_DIR (/srv/tagfleet/pki), TAGFLEET_CREDENTIALS_DIR
(/srv/tagfleet/credentials), TAGFLEET_MAX_ROBOTS (64), TAGFLEET_ROBOT_UID_BASE (20000),
TAGFLEET_SERVICE_IDENTITIES (mapper:mapper,inventory:inventory,operator:operator),
TAGFLEET_SERVICE_OWNER (tagfleet:tagfleet), TAGFLEET_INSECURE=1 (issue nothing, warn).

Exit status: 0 done, 1 failure, 2 bad usage.
EOF
}

log() { echo "credentials: $*" >&2; }
usage_error() { log "$*"; exit 2; }

rotate=()
revoke=()
while [ $# -gt 0 ]; do
  case $1 in
    --rotate) rotate+=("${2:?--rotate needs a NAME}"); shift 2 ;;
    --revoke) revoke+=("${2:?--revoke needs a NAME}"); shift 2 ;;
    -h | --help) usage; exit 0 ;;
    *) usage_error "unknown option '$1' (see --help)" ;;
  esac
done

pki=${TAGFLEET_PKI_DIR:-/srv/tagfleet/pki}
make_credentials=${TAGFLEET_MAKE_CREDENTIALS:-$here/../security/make-credentials.sh}
services=${TAGFLEET_SERVICE_IDENTITIES:-mapper:mapper,inventory:inventory,operator:operator}
service_owner=${TAGFLEET_SERVICE_OWNER:-tagfleet:tagfleet}

if [ "$TF_INSECURE" = 1 ]; then
  tf_insecure_warning credentials
  log "no credentials issued or installed"
  exit 0
fi
umask 077
if [ "$(id -u)" != 0 ]; then
  log "must run as root: it gives each robot's key to that robot's uid"
  exit 1
fi
[[ $TF_MAX_ROBOTS =~ ^[1-9][0-9]*$ ]] || usage_error "TAGFLEET_MAX_ROBOTS is not a positive integer"

robots=()
for ((i = 1; i <= TF_MAX_ROBOTS; i++)); do robots+=("r$i"); done
declare -A service_entry=()
IFS=, read -r -a list <<<"$services"
for e in "${list[@]}"; do [ -z "$e" ] || service_entry[${e%%:*}]=$e; done
known() { [ -n "${service_entry[$1]:-}" ] || tf_robot_uid "$1" >/dev/null; }
for name in "${rotate[@]}" "${revoke[@]}"; do
  [ "$name" = all ] || known "$name" ||
    usage_error "'$name' is neither a service (${!service_entry[*]}) nor a robot id r1..r$TF_MAX_ROBOTS"
done

# A revoked name is a slot that the next agent or service claims again: it gets a new key. The
# revocation runs first, on its own, so that it hits the certificate in use, not the new one.
if [ ${#revoke[@]} -gt 0 ]; then
  args=()
  for name in "${revoke[@]}"; do args+=(--revoke "$name"); done
  bash "$make_credentials" --out "$pki" --robots "" --services "" "${args[@]}" --quiet
  log "revoked ${revoke[*]}"
  rotate+=("${revoke[@]}")
fi

wanted() {  # wanted NAME: NAME has no certificate yet, or is to be rotated
  [ -s "$pki/identities/$1/cert.pem" ] || return 0
  [[ " ${rotate[*]} " == *" all "* || " ${rotate[*]} " == *" $1 "* ]]
}
new_robots=()
new_services=()
for r in "${robots[@]}"; do wanted "$r" && new_robots+=("$r"); done
for s in "${!service_entry[@]}"; do wanted "$s" && new_services+=("${service_entry[$s]}"); done
if [ ${#new_robots[@]} -gt 0 ] || [ ${#new_services[@]} -gt 0 ]; then
  bash "$make_credentials" --out "$pki" --quiet \
    --robots "$(IFS=,; echo "${new_robots[*]}")" --services "$(IFS=,; echo "${new_services[*]}")"
  log "issued ${#new_robots[@]} robot and ${#new_services[@]} service identities:" \
    "${new_robots[*]} ${new_services[*]%%:*}"
else
  log "every identity already issued"
fi

install_identity() {  # install_identity NAME DEST UID GID: NAME's identity into DEST, for UID
  local src=$pki/identities/$1 dest=$2 stage=$2/.new
  # Already there as issued: nothing to do (the usual rerun at `docker compose up`).
  if diff -rq "$src" "$dest" >/dev/null 2>&1 &&
    [ "$(stat -c '%u:%g %a' "$dest" "$dest/key.pem" | tr '\n' ' ')" = "$3:$4 700 $3:$4 600 " ]; then
    return 0
  fi
  mkdir -p "$dest"
  rm -rf "$stage"
  cp -R "$src" "$stage"
  chmod 0644 "$stage"/*
  chmod 0600 "$stage/key.pem"
  chown -R "$3:$4" "$dest"
  chmod 0700 "$dest" "$stage"
  # Each file replaced at once (rename): a process that starts meanwhile reads old or new files,
  # never half of one. A rotation restarts the process anyway (docs/deploy.md).
  mv -f "$stage"/* "$dest"/
  rmdir "$stage"
}

# Traversable by every service's and robot's user: what each may read is decided one level down.
mkdir -p "$TF_CREDENTIALS_DIR/robots"
chmod 0755 "$TF_CREDENTIALS_DIR" "$TF_CREDENTIALS_DIR/robots"
chown 0:0 "$TF_CREDENTIALS_DIR/robots"
for s in "${!service_entry[@]}"; do
  install_identity "$s" "$TF_CREDENTIALS_DIR/$s" "${service_owner%%:*}" "${service_owner#*:}"
done
for r in "${robots[@]}"; do
  uid=$(tf_robot_uid "$r")
  install_identity "$r" "$(tf_robot_identity_dir "$r")" "$uid" "$uid"
done
log "installed ${!service_entry[*]} in $TF_CREDENTIALS_DIR (owner $service_owner)" \
  "and r1..r$TF_MAX_ROBOTS in $TF_CREDENTIALS_DIR/robots" \
  "(uids $((TF_ROBOT_UID_BASE + 1))..$((TF_ROBOT_UID_BASE + TF_MAX_ROBOTS)))"
