#!/usr/bin/env bash
# `tagfleet simulate` with an inventory that changes: the flags reach the simulator, the summary
# counts the changes of each kind, tag_changes.csv holds exactly those rows, a bad rate is a
# usage error naming the flag, and a run without changes writes no tag_changes.csv (also over a
# folder that had one).
set -euo pipefail

FLEET_NAME=simulate_changes_cli
source "$(dirname "$0")/fleet_lib.sh"
fleet_require_bins tagfleet
WORK=$FLEET_WORK
tf() { "$FLEET_BIN/tagfleet" "$@"; }

tf simulate --help > "$WORK/help.txt"
for flag in --moves-per-hour --removals-per-hour --additions-per-hour --change-horizon-h; do
  grep -q -- "$flag" "$WORK/help.txt" || fleet_fail "simulate --help does not list $flag"
done

tf simulate --scenario warehouse --seed 2 --robots 1 --length 60 --moves-per-hour 0.5 \
  --removals-per-hour 0.2 --additions-per-hour 0.2 --change-horizon-h 1 --out "$WORK/ds" \
  > "$WORK/sim.log" 2>&1 || fleet_fail "simulate with changes: $(tail -3 "$WORK/sim.log")"
line=$(grep "^inventory changes over the first 1 h: " "$WORK/sim.log") ||
  fleet_fail "summary has no inventory line: $(cat "$WORK/sim.log")"
fleet_log "$line"
read -r moved missing appeared < <(sed -E 's/.*: ([0-9]+) moved, ([0-9]+) missing, ([0-9]+) appeared/\1 \2 \3/' <<<"$line")
file=$WORK/ds/tag_changes.csv
[ "$(head -1 "$file")" = "stamp_s,epc,change,x_m,y_m" ] || fleet_fail "header of $file: $(head -1 "$file")"
for kind in moved missing appeared; do
  n=$(grep -c ",$kind," "$file" || true)
  [ "$n" = "${!kind}" ] || fleet_fail "$file has $n $kind rows, the summary says ${!kind}"
done
[ "$appeared" = 600 ] || fleet_fail "0.2 x 3000 tags should appear in the hour, got $appeared"

tf simulate --scenario warehouse --seed 2 --robots 1 --length 60 --json --moves-per-hour 0.5 \
  --change-horizon-h 1 --out "$WORK/ds_json" > "$WORK/sim.json" 2>/dev/null ||
  fleet_fail "simulate --json with changes"
python3 - "$WORK/sim.json" <<'PY' || fleet_fail "JSON summary lacks the change counts"
import json, sys
c = json.load(open(sys.argv[1]))["inventory_changes"]
assert c["horizon_h"] == 1 and c["moved"] > 0 and c["missing"] == 0 and c["appeared"] == 0, c
PY

set +e
tf simulate --scenario warehouse --out "$WORK/bad" --removals-per-hour 1.5 > "$WORK/bad.log" 2>&1
rc=$?
set -e
[ $rc = 2 ] || fleet_fail "a rate above 1 should exit 2, got $rc"
grep -q -- "--removals-per-hour" "$WORK/bad.log" || fleet_fail "message does not name the flag: $(cat "$WORK/bad.log")"

tf simulate --scenario warehouse --seed 2 --robots 1 --length 60 --out "$WORK/ds" \
  > "$WORK/plain.log" 2>&1 || fleet_fail "simulate without changes"
[ ! -e "$file" ] || fleet_fail "a run without changes left $file behind"
if grep -q "^inventory changes" "$WORK/plain.log"; then fleet_fail "summary mentions changes without any"; fi
fleet_log "ok"
