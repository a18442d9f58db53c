#!/bin/bash
# The opposite-direction table of docs/results.md: supermarket, sparse and warehouse-both-ways
# seeds 1-10, each under four configurations, calibrated on the corridor training drive with
# (cor-mirror.pb) and without (cor-plain.pb) its antennas.csv. Run in an empty folder:
#   bash scripts/opposite_direction_table.sh BUILD_BIN_DIR && python3 scripts/opposite_direction_table.py
set -euo pipefail
if [ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ]; then
  sed -n '2,5p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
fi
B=${1:?usage: opposite_direction_table.sh BUILD_BIN_DIR}
if [ ! -f cor-mirror.pb ]; then
  $B/tagfleet simulate --scenario corridor --seed 1 --out corridor1 > /dev/null
  mkdir -p corridor1-nomount && cp corridor1/*.csv corridor1/*.jsonl corridor1-nomount/
  rm corridor1-nomount/antennas.csv
  $B/tagfleet calibrate --dataset corridor1 --measure single --theta-d 1 --out cor-mirror.pb > /dev/null
  $B/tagfleet calibrate --dataset corridor1-nomount --measure single --theta-d 1 --out cor-plain.pb > /dev/null
fi
for sc in supermarket sparse warehouse-both-ways; do
  for s in $(seq 1 10); do
    [ -d ds-$sc-$s ] || $B/tagfleet simulate --scenario $sc --seed $s --out ds-$sc-$s > /dev/null 2>&1
  done
done
run() { # name calib extra
  for sc in supermarket sparse warehouse-both-ways; do
    for s in $(seq 1 10); do
      echo "$B/tagfleet evaluate --dataset ds-$sc-$s --calibration $2 --out out-$1-$sc-$s --no-tags --quiet --theta-s 0.2 $3 > /dev/null 2>&1"
    done
  done
}
{ run paper cor-plain.pb --no-closure-guard; run guard cor-plain.pb ""; run mirror-noguard cor-mirror.pb --no-closure-guard; run mirror cor-mirror.pb ""; } | xargs -P 2 -I{} sh -c "{}"
