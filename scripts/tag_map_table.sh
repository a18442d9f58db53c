#!/bin/bash
# The per-seed tables of docs/tag-mapping.md, "Robust posterior and honest covariances": for
# SCENARIOS (default supermarket sparse) and SEEDS (default 1-10), the tag map along ground truth
# and along the SLAM estimate, "before" (the previous defaults: no outlier component, no unplaced
# state, exact poses, covariance scale 1) and "after" (today's defaults; along SLAM with the
# trajectory's uncertainty from the kept loop closures). The detection model and its covariance
# scale come from a separate drive in the store (supermarket seed 101, 1500 m), stored with the
# corridor's loop-closure models in calib_site.pb (an existing calib_site.pb is reused: delete one
# written before the covariance scale field). Run in a work folder (existing outputs reused):
#   bash scripts/tag_map_table.sh BUILD_BIN_DIR
set -euo pipefail
if [ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ]; then
  sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
fi
B=${1:?usage: tag_map_table.sh BUILD_BIN_DIR}
SEEDS=${SEEDS:-$(seq 1 10)}
SCENARIOS=${SCENARIOS:-supermarket sparse}
JOBS=${JOBS:-2}
[ -d corridor1 ] || $B/tagfleet simulate --scenario corridor --seed 1 --out corridor1 > /dev/null 2>&1
[ -d smtrain ] || $B/tagfleet simulate --scenario supermarket --seed 101 --length 1500 --out smtrain > /dev/null 2>&1
[ -f calib_site.pb ] || $B/tagfleet calibrate --dataset corridor1 --tag-training smtrain --measure single \
  --theta-d 1 --out calib_site.pb > calib_site.log 2>&1
for sc in $SCENARIOS; do
  for s in $SEEDS; do
    echo "[ -d ds-$sc-$s ] || $B/tagfleet simulate --scenario $sc --seed $s --out ds-$sc-$s > /dev/null 2>&1"
  done
done | xargs -P $JOBS -I{} sh -c '{}'
for sc in $SCENARIOS; do
  for s in $SEEDS; do
    echo "[ -f ev-$sc-$s/metrics.json ] || $B/tagfleet evaluate --dataset ds-$sc-$s --calibration calib_site.pb --out ev-$sc-$s --no-tags --quiet > /dev/null 2>&1"
  done
done | xargs -P $JOBS -I{} sh -c '{}'
BEFORE="--outlier-rate 0 --unplaced-places 0 --unplaced-radius 0 --covariance-scale 1"
for sc in $SCENARIOS; do
  for s in $SEEDS; do
    d=ds-$sc-$s
    echo "[ -f tm-gt-before-$sc-$s.json ] || $B/tagfleet map-tags --dataset $d --calibration calib_site.pb --ground-truth $BEFORE --out tm-gt-before-$sc-$s.csv --json > tm-gt-before-$sc-$s.json 2>/dev/null"
    echo "[ -f tm-gt-after-$sc-$s.json ] || $B/tagfleet map-tags --dataset $d --calibration calib_site.pb --ground-truth --out tm-gt-after-$sc-$s.csv --json > tm-gt-after-$sc-$s.json 2>/dev/null"
    echo "[ -f tm-slam-before-$sc-$s.json ] || $B/tagfleet map-tags --dataset $d --calibration calib_site.pb --estimated ev-$sc-$s/estimated.csv $BEFORE --out tm-slam-before-$sc-$s.csv --json > tm-slam-before-$sc-$s.json 2>/dev/null"
    echo "[ -f tm-slam-after-$sc-$s.json ] || $B/tagfleet map-tags --dataset $d --calibration calib_site.pb --estimated ev-$sc-$s/estimated.csv --loop-closures ev-$sc-$s/loop_closures.csv --out tm-slam-after-$sc-$s.csv --json > tm-slam-after-$sc-$s.json 2>/dev/null"
  done
done | xargs -P $JOBS -I{} sh -c '{}'
python3 - "$SCENARIOS" "$SEEDS" <<'PY'
import json, sys
scenarios, seeds = sys.argv[1].split(), sys.argv[2].split()
def cell(j):
    return (f"{j['mean_m']:.3f} / {j['p90_m']:.3f} / {100 * j['inside_95']:.1f} % / "
            f"{j.get('radius_to_error', 0):.2f} / {j.get('unplaced', 0)}")
for sc in scenarios:
    print(f"\n{sc}: each cell mean / p90 (m) / inside the 95 % ellipse / mean 95 % radius over mean error / unplaced\n")
    print("| seed | SLAM residual (m) | tags | GT before | GT after | SLAM before | SLAM after |")
    print("|---|---|---|---|---|---|---|")
    agg = {k: [] for k in ("gt-before", "gt-after", "slam-before", "slam-after")}
    for s in seeds:
        m = json.load(open(f"ev-{sc}-{s}/metrics.json"))
        est = m["estimate"]
        res = est["joint"]["mean_m"] if est.get("joint") else est["mean_m"]
        js = {k: json.load(open(f"tm-{k}-{sc}-{s}.json")) for k in agg}
        for k in agg: agg[k].append(js[k])
        print(f"| {s} | {res:.3f} | {js['gt-after']['compared']} | " +
              " | ".join(cell(js[k]) for k in agg) + " |")
    def mean(k, f): return sum(j[f] for j in agg[k]) / len(agg[k])
    print("| mean | | | " + " | ".join(
        f"{mean(k, 'mean_m'):.3f} / {mean(k, 'p90_m'):.3f} / {100 * mean(k, 'inside_95'):.1f} % / "
        f"{sum(j.get('radius_to_error', 0) for j in agg[k]) / len(agg[k]):.2f} / "
        f"{sum(j.get('unplaced', 0) for j in agg[k])} of {sum(j['compared'] for j in agg[k])}"
        for k in agg) + " |")
PY
