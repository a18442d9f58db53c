#!/usr/bin/env bash
# The site plan prior from the command line: `tagfleet evaluate --site-plan --start-pose` solves
# with the dock as a prior (as the mapper does), so its estimate and tags are in the plan's frame,
# and `map-tags` maps along the estimate it wrote; bad input (a robot the dataset lacks, a
# malformed pose, a plan without any storage area, a start pose with --ground-truth) is refused
# with a clear message before any work.
set -euo pipefail

FLEET_NAME=site_plan_cli
source "$(dirname "$0")/fleet_lib.sh"
fleet_require_bins tagfleet
WORK=$FLEET_WORK
tf() { "$FLEET_BIN/tagfleet" "$@"; }

fleet_tag_training
fleet_simulate "$WORK/run" supermarket 42 80
tf calibrate --dataset "$WORK/corridor" --measure single --theta-d 1 --out "$WORK/calib.pb" \
  --tag-training "$WORK/site" --threads 1 > "$WORK/cal.log" 2>&1 || fleet_fail "calibrate"

plan=$WORK/run/layout.csv
# The robot's dock: its true pose at the first odometry sample.
dock=$(sed -n 2p "$WORK/run/ground_truth.csv" | awk -F, '{print $1"="$3","$4","$5}')

tf evaluate --dataset "$WORK/run" --calibration "$WORK/calib.pb" --out "$WORK/ev" --quiet \
  --site-plan "$plan" --start-pose "$dock" > "$WORK/ev.log" 2>&1 || fleet_fail "evaluate --site-plan: $(tail -1 "$WORK/ev.log")"
grep -q "^tag error: mean" "$WORK/ev.log" || fleet_fail "evaluate printed no tag error"
tf evaluate --dataset "$WORK/run" --calibration "$WORK/calib.pb" --out "$WORK/ev0" --quiet \
  --start-pose "$dock" > "$WORK/ev0.log" 2>&1 || fleet_fail "evaluate without a plan"
fleet_log "with the plan:    $(grep '^tag error' "$WORK/ev.log")"
fleet_log "without the plan: $(grep '^tag error' "$WORK/ev0.log")"
cmp -s "$WORK/ev/estimated.csv" "$WORK/ev0/estimated.csv" ||
  fleet_fail "the site plan changed estimated.csv (it should only change the tag map)"
if cmp -s "$WORK/ev/tags_estimated.csv" "$WORK/ev0/tags_estimated.csv"; then
  fleet_fail "the site plan made no difference to the tag map"
fi
# The estimate is in the dock's frame: its first pose next to the truth at that stamp, not at the
# odometry's origin.
python3 - "$WORK/ev/estimated.csv" "$WORK/run/ground_truth.csv" <<'PY' ||
import csv, math, sys
first = next(csv.DictReader(open(sys.argv[1])))
truth = [r for r in csv.DictReader(open(sys.argv[2])) if r["robot"] == first["robot"]]
near = min(truth, key=lambda r: abs(float(r["t"]) - float(first["t"])))
d = math.hypot(float(first["x"]) - float(near["x"]), float(first["y"]) - float(near["y"]))
print(f"first estimated pose {d:.3f} m from the truth")
sys.exit(0 if d < 0.3 else 1)
PY
  fleet_fail "the estimate is not in the start pose's frame"
# The tag map is in the plan's frame: every tag near some storage area of the plan.
python3 - "$WORK/ev/tags_estimated.csv" "$plan" <<'PY' || fleet_fail "tags far from the plan"
import csv, math, sys
areas = [r for r in csv.DictReader(open(sys.argv[2])) if r["kind"] != "wall"]
def dist(x, y):
    best = 1e9
    for a in areas:
        x0, x1 = sorted((float(a["x0"]), float(a["x1"])))
        y0, y1 = sorted((float(a["y0"]), float(a["y1"])))
        best = min(best, math.hypot(max(x0 - x, 0, x - x1), max(y0 - y, 0, y - y1)))
    return best
d = sorted(dist(float(r["x"]), float(r["y"])) for r in csv.DictReader(open(sys.argv[1])))
median = d[len(d) // 2]
print(f"{len(d)} tags, median distance to the plan {median:.3f} m")
sys.exit(0 if median < 0.3 else 1)
PY

tf map-tags --dataset "$WORK/run" --calibration "$WORK/calib.pb" --estimated "$WORK/ev/estimated.csv" \
  --site-plan "$plan" --start-pose "$dock" --out "$WORK/mt.csv" > "$WORK/mt.log" 2>&1 ||
  fleet_fail "map-tags --site-plan: $(tail -1 "$WORK/mt.log")"
grep -q "^tag error: mean" "$WORK/mt.log" || fleet_fail "map-tags printed no tag error"
fleet_log "map-tags: $(grep '^tag error' "$WORK/mt.log")"

refused() {  # refused LOG PATTERN COMMAND...: the command fails with exit 2 and says PATTERN
  local log=$1 pattern=$2 rc=0
  shift 2
  "$@" > "$log" 2>&1 || rc=$?
  [ "$rc" -eq 2 ] || fleet_fail "expected exit 2, got $rc: $* ($(tail -1 "$log"))"
  grep -q -- "$pattern" "$log" || fleet_fail "unclear message for $*: $(tail -1 "$log")"
  fleet_log "refused: $(head -1 "$log")"
}
refused "$WORK/bad1.log" "has no robot 'r9'" tf evaluate --dataset "$WORK/run" \
  --calibration "$WORK/calib.pb" --out "$WORK/bad" --quiet --site-plan "$plan" --start-pose r9=1,2,0
refused "$WORK/bad2.log" "expected ROBOT=X,Y,THETA" tf evaluate --dataset "$WORK/run" \
  --calibration "$WORK/calib.pb" --out "$WORK/bad" --quiet --site-plan "$plan" --start-pose r1=1,2
refused "$WORK/bad3.log" "excludes --start-pose" tf map-tags --dataset "$WORK/run" \
  --calibration "$WORK/calib.pb" --ground-truth --start-pose "$dock" --out "$WORK/bad.csv"
printf 'kind,x0,y0,x1,y1\nwall,0,0,1,1\n' > "$WORK/walls.csv"
rc=0
tf map-tags --dataset "$WORK/run" --calibration "$WORK/calib.pb" --ground-truth \
  --site-plan "$WORK/walls.csv" --out "$WORK/bad.csv" > "$WORK/bad4.log" 2>&1 || rc=$?
[ "$rc" -eq 1 ] && grep -q "no storage areas" "$WORK/bad4.log" ||
  fleet_fail "a plan of walls only: exit $rc, $(tail -1 "$WORK/bad4.log")"
fleet_log "refused: $(tail -1 "$WORK/bad4.log")"
[ ! -e "$WORK/bad" ] || fleet_fail "a refused evaluate wrote its output folder"
fleet_log "PASS"
