#!/usr/bin/env bash
# Entrypoint of the mapper, inventory and operator containers: runs PROGRAM [ARGS...] with the
# DDS identity that TAGFLEET_DDS_IDENTITY names (the service's own credential volume, filled by
# the credentials service: docs/deploy.md, "Credentials"), after checking that it is there, is
# the identity named like its directory (or TAGFLEET_DDS_IDENTITY_NAME) and that its key is this
# user's alone. Without it the service refuses to start rather than run insecure;
# TAGFLEET_INSECURE=1 runs without security, loudly.
set -euo pipefail
# shellcheck source-path=SCRIPTDIR
source "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/credentials-lib.sh"

log() { echo "service-entrypoint: $*" >&2; }
[ $# -gt 0 ] || { log "usage: service-entrypoint.sh PROGRAM [ARGS...]"; exit 2; }

if [ "$TF_INSECURE" = 1 ]; then
  tf_insecure_warning "$(basename "$1")"
  unset TAGFLEET_DDS_IDENTITY
  exec "$@"
fi
refuse() {
  log "$1; not running insecure (TAGFLEET_INSECURE=1 does, for development)"
  exit 2
}
identity=${TAGFLEET_DDS_IDENTITY:-}
[ -n "$identity" ] || refuse "$1: TAGFLEET_DDS_IDENTITY is not set"
name=${TAGFLEET_DDS_IDENTITY_NAME:-$(basename "$identity")}
why=$(tf_check_identity "$identity" "$name" "$(id -u)") || refuse "$1: $why"
log "$1: DDS identity $identity ($name)"
exec "$@"
