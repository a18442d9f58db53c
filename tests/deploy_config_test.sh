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
fleet_log "PASS"
