#!/bin/bash
# The outlier-injection tables of docs/results.md: supermarket and warehouse-both-ways seeds
# 1-10 (SEEDS overrides), calibrated on the corridor drive with its antennas.csv (cor-mirror.pb),
# solved with closure selection none (Cauchy loss only), guard, gnc, pcm and sequential
# (SELECTIONS overrides), clean and with 10/20/30 % injected wrong closures of each kind (flip,
# alias, group; outlier seed 1). Run in a folder with cor-mirror.pb and the ds-* datasets
# (missing ones are simulated), then format with scripts/outlier_table.py (--seeds, --selections):
#   bash scripts/outlier_table.sh BUILD_BIN_DIR && python3 scripts/outlier_table.py --seeds 1-10
set -euo pipefail
if [ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ]; then
  sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
fi
B=${1:?usage: outlier_table.sh BUILD_BIN_DIR}
SEEDS=${SEEDS:-$(seq 1 10)}
SELECTIONS=${SELECTIONS:-none guard gnc pcm sequential}
if [ ! -f cor-mirror.pb ]; then
  $B/tagfleet simulate --scenario corridor --seed 1 --out corridor1 > /dev/null
  $B/tagfleet calibrate --dataset corridor1 --measure single --theta-d 1 --out cor-mirror.pb > /dev/null
fi
for sc in supermarket warehouse-both-ways; do
  for s in $SEEDS; do
    [ -d ds-$sc-$s ] || $B/tagfleet simulate --scenario $sc --seed $s --out ds-$sc-$s > /dev/null 2>&1
  done
done
jobs() {
  for sel in $SELECTIONS; do
    for sc in supermarket warehouse-both-ways; do
      for s in $SEEDS; do
        echo "$B/tagfleet evaluate --dataset ds-$sc-$s --calibration cor-mirror.pb --out out-$sel-clean-0-$sc-$s --no-tags --quiet --theta-s 0.2 --closure-selection $sel > /dev/null 2>&1"
        for kind in flip alias group; do
          for f in 0.1 0.2 0.3; do
            echo "$B/tagfleet evaluate --dataset ds-$sc-$s --calibration cor-mirror.pb --out out-$sel-$kind-$f-$sc-$s --no-tags --quiet --theta-s 0.2 --closure-selection $sel --inject-outliers $f --outlier-kind $kind --outlier-seed 1 > /dev/null 2>&1"
          done
        done
      done
    done
  done
}
jobs | xargs -P 2 -I{} sh -c "{}"
