#!/bin/bash
# The reduced-graph table of docs/lifelong.md: supermarket, sparse and warehouse-both-ways seeds
# 1-10 (SEEDS overrides), calibrated on the corridor drive with its antennas.csv (cor-mirror.pb),
# each evaluated with --graph full and --graph places at the defaults; prints per scenario the
# mean joint trajectory error of both, the nodes and the condensed share. Run in a folder with
# cor-mirror.pb and the ds-* datasets (missing ones are simulated):
#   bash scripts/places_table.sh BUILD_BIN_DIR
set -euo pipefail
if [ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ]; then
  sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
fi
B=${1:?usage: places_table.sh BUILD_BIN_DIR}
SEEDS=${SEEDS:-$(seq 1 10)}
SCENARIOS=${SCENARIOS:-supermarket sparse warehouse-both-ways}
if [ ! -f cor-mirror.pb ]; then
  $B/tagfleet simulate --scenario corridor --seed 1 --out corridor1 > /dev/null
  $B/tagfleet calibrate --dataset corridor1 --measure single --theta-d 1 --out cor-mirror.pb > /dev/null
fi
for sc in $SCENARIOS; do
  for s in $SEEDS; do
    [ -d ds-$sc-$s ] || $B/tagfleet simulate --scenario $sc --seed $s --out ds-$sc-$s > /dev/null 2>&1
  done
done
for sc in $SCENARIOS; do
  for s in $SEEDS; do
    for g in full places; do
      echo "$B/tagfleet evaluate --dataset ds-$sc-$s --calibration cor-mirror.pb --graph $g --out out-$g-$sc-$s --no-tags --quiet > /dev/null 2>&1"
    done
  done
done | xargs -P 2 -I{} sh -c "[ -f \$(echo '{}' | grep -o 'out-[^ ]*')/metrics.json ] || {}"
python3 - "$SCENARIOS" "$SEEDS" <<'PY'
import json, sys
scenarios, seeds = sys.argv[1].split(), sys.argv[2].split()
print("| scenario | full: joint mean / worst seed | places: joint mean / worst seed | nodes full / places | condensed |")
print("|---|---|---|---|---|")
for sc in scenarios:
    row = {}
    for g in ("full", "places"):
        m = [json.load(open(f"out-{g}-{sc}-{s}/metrics.json")) for s in seeds]
        # One alignment for the whole fleet; a single robot's own where there is one robot.
        e = [(x["estimate"]["joint"] or x["estimate"]["pooled"])["mean_m"] for x in m]
        row[g] = (sum(e) / len(e), max(e), sum(x["nodes"] for x in m),
                  sum(x["condensed_inquiries"] for x in m), sum(x["inquiries"] for x in m))
    f, p = row["full"], row["places"]
    print(f"| {sc} | {f[0]:.3f} / {f[1]:.3f} m | {p[0]:.3f} / {p[1]:.3f} m | {f[2]} / {p[2]} | "
          f"{100.0 * p[3] / p[4]:.0f} % |")
PY
