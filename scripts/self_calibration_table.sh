#!/bin/bash
# The "Calibration without ground truth" table of docs/results.md: the corridor training drive
# (seed 1) calibrated against its ground truth, self-calibrated without it (hold-out labels) and
# self-calibrated with the full solve's labels (--no-holdout), each evaluated on
# warehouse-both-ways and supermarket seeds 1-10. Run in an empty folder:
#   bash scripts/self_calibration_table.sh BUILD_BIN_DIR [SCENARIO...]
set -euo pipefail
if [ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ]; then
  sed -n '2,6p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
fi
B=${1:?usage: self_calibration_table.sh BUILD_BIN_DIR [SCENARIO...]}
shift
SCENARIOS=${*:-warehouse-both-ways supermarket}
CAL="--measure single --theta-d 1"
if [ ! -d corridor1 ]; then
  $B/tagfleet simulate --scenario corridor --seed 1 --out corridor1 > /dev/null
fi
if [ ! -d corridor1-nogt ]; then
  mkdir -p corridor1-nogt
  cp corridor1/*.csv corridor1/*.jsonl corridor1-nogt/
  rm corridor1-nogt/ground_truth.csv
fi
[ -f cal-truth.pb ] || $B/tagfleet calibrate --dataset corridor1 $CAL --out cal-truth.pb > cal-truth.txt
# Progress per round (stderr) goes to the .log files.
[ -f cal-self.pb ] || $B/tagfleet calibrate --dataset corridor1-nogt $CAL --out cal-self.pb \
  > cal-self.txt 2> cal-self.log
[ -f cal-self-noholdout.pb ] || $B/tagfleet calibrate --dataset corridor1-nogt $CAL --no-holdout \
  --write-unconverged --out cal-self-noholdout.pb > cal-self-noholdout.txt 2> cal-self-noholdout.log
for sc in $SCENARIOS; do
  for s in $(seq 1 10); do
    [ -d ds-$sc-$s ] || $B/tagfleet simulate --scenario $sc --seed $s --out ds-$sc-$s > /dev/null 2>&1
  done
done
for c in truth self self-noholdout; do
  for sc in $SCENARIOS; do
    for s in $(seq 1 10); do
      [ -f out-$c-$sc-$s/metrics.json ] ||
        echo "$B/tagfleet evaluate --dataset ds-$sc-$s --calibration cal-$c.pb --out out-$c-$sc-$s --no-tags --quiet > /dev/null 2>&1"
    done
  done
done | xargs -r -P 2 -I{} sh -c "{}"
SCENARIOS="$SCENARIOS" python3 - <<'EOF'
import json, os
print("| calibration | scenario | mean error (m) | worst seed (m) | mean odometry (m) | constraints per run | dropped |")
print("|---|---|---|---|---|---|---|")
for sc in os.environ["SCENARIOS"].split():
  for c in ["truth", "self", "self-noholdout"]:
    errs, odo, cons, drop = [], [], 0, 0
    for s in range(1, 11):
      p = f"out-{c}-{sc}-{s}/metrics.json"
      if not os.path.exists(p): continue
      m = json.load(open(p))
      e = m["estimate"]["joint"]["mean_m"] if m["estimate"]["joint"] else m["estimate"]["mean_m"]
      errs.append(e); odo.append(m["odometry"]["mean_m"])
      cons += m["constraints"]; drop += m.get("closures_dropped", 0)
    if not errs: continue
    n = len(errs)
    print(f"| {c} | {sc} ({n} seeds) | {sum(errs)/n:.3f} | {max(errs):.3f} | {sum(odo)/n:.3f} | {cons/n:.0f} | {drop/n:.0f} |")
EOF
