#!/bin/bash
# The "Calibration without ground truth" table of docs/results.md: the corridor training drive
# (seed 1) calibrated against its ground truth (truth), self-calibrated without it with the
# default odometry noise (self), with the odometry noise of a ground-truth calibration of another
# corridor drive, seed 2 (self-odo), and with the full solve's labels (self-noholdout); with
# protoc, also the two calibrations with their odometry noise swapped (truth-defnoise,
# self-truthnoise). Each is evaluated on warehouse-both-ways and supermarket seeds 1-10.
# Run in an empty folder (each self-calibration takes about 8 min on 2 shared cores):
#   bash scripts/self_calibration_table.sh BUILD_BIN_DIR [PROTO_DIR]
set -euo pipefail
if [ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ]; then
  sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
fi
B=${1:?usage: self_calibration_table.sh BUILD_BIN_DIR [PROTO_DIR]}
PROTO=${2:-$(dirname "$0")/../proto}
SCENARIOS="warehouse-both-ways supermarket"
CONFIGS="truth self self-odo self-noholdout"
CAL="--measure single --theta-d 1"
for s in 1 2; do
  [ -d corridor$s ] || $B/tagfleet simulate --scenario corridor --seed $s --out corridor$s > /dev/null
done
if [ ! -d corridor1-nogt ]; then
  mkdir -p corridor1-nogt
  cp corridor1/*.csv corridor1/*.jsonl corridor1-nogt/
  rm corridor1-nogt/ground_truth.csv
fi
# Progress per round (stderr) goes to the .log files, the models' tables to the .txt files.
[ -f cal-truth.pb ] || $B/tagfleet calibrate --dataset corridor1 $CAL --out cal-truth.pb > cal-truth.txt
[ -f cal-corridor2.pb ] ||
  $B/tagfleet calibrate --dataset corridor2 $CAL --out cal-corridor2.pb > cal-corridor2.txt
[ -f cal-self.pb ] || $B/tagfleet calibrate --dataset corridor1-nogt $CAL --out cal-self.pb \
  > cal-self.txt 2> cal-self.log
[ -f cal-self-odo.pb ] || $B/tagfleet calibrate --dataset corridor1-nogt $CAL \
  --motion-noise-from cal-corridor2.pb --out cal-self-odo.pb > cal-self-odo.txt 2> cal-self-odo.log
[ -f cal-self-noholdout.pb ] || $B/tagfleet calibrate --dataset corridor1-nogt $CAL --no-holdout \
  --write-unconverged --out cal-self-noholdout.pb > cal-self-noholdout.txt 2> cal-self-noholdout.log
# Diagnostic: each calibration with the other's odometry noise (the 4 variance rates swapped in
# the protobuf text form).
if command -v protoc > /dev/null && [ -f "$PROTO/calibration.proto" ]; then
  dec() { tail -c +9 "$1" | protoc -I"$PROTO" --decode=tagfleet.calib.CalibrationFile "$PROTO/calibration.proto"; }
  enc() { { printf 'TFCALIB\n'; protoc -I"$PROTO" --encode=tagfleet.calib.CalibrationFile "$PROTO/calibration.proto"; } > "$1"; }
  rates() { dec "$1" | grep -E '^  (forward|lateral|heading)_var_per_(m|rad):'; }
  swap() { # calibration whose models to keep, calibration whose odometry noise to take, output
    { dec "$1" | awk -v r="$(rates "$2")" '
        /^motion_noise {/ { print; print r; skip = 1; next }
        skip && /^  (forward|lateral|heading)_var_per_(m|rad):/ { next }
        /^}/ { skip = 0 } { print }'; } | enc "$3"
  }
  [ -f cal-truth-defnoise.pb ] || swap cal-truth.pb cal-self.pb cal-truth-defnoise.pb
  [ -f cal-self-truthnoise.pb ] || swap cal-self.pb cal-truth.pb cal-self-truthnoise.pb
  CONFIGS="$CONFIGS truth-defnoise self-truthnoise"
fi
for sc in $SCENARIOS; do
  for s in $(seq 1 10); do
    [ -d ds-$sc-$s ] || $B/tagfleet simulate --scenario $sc --seed $s --out ds-$sc-$s > /dev/null 2>&1
  done
done
for c in $CONFIGS; do
  for sc in $SCENARIOS; do
    for s in $(seq 1 10); do
      [ -f out-$c-$sc-$s/metrics.json ] ||
        echo "$B/tagfleet evaluate --dataset ds-$sc-$s --calibration cal-$c.pb --out out-$c-$sc-$s --no-tags --quiet > /dev/null 2>&1"
    done
  done
done | xargs -r -P 2 -I{} sh -c "{}"
SCENARIOS="$SCENARIOS" CONFIGS="$CONFIGS" python3 - <<'EOF'
import json, os
print("| calibration | scenario | mean error (m) | worst seed (m) | mean odometry (m) | constraints per run | dropped |")
print("|---|---|---|---|---|---|---|")
for sc in os.environ["SCENARIOS"].split():
  for c in os.environ["CONFIGS"].split():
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
