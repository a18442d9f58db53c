#!/usr/bin/env bash
# `tagfleet calibrate --tag-training`: the loop-closure models come from one training drive, the
# tag detection model from another (a drive at the site). The stored detection model must be the
# one `map-tags --training` learns from that drive (the same tag map, byte for byte), and not the
# one from --dataset; a tag training set without tags.csv is refused with a clear message.
set -euo pipefail

FLEET_NAME=calibrate_tag_training
source "$(dirname "$0")/fleet_lib.sh"
fleet_require_bins tagfleet
WORK=$FLEET_WORK
tf() { "$FLEET_BIN/tagfleet" "$@"; }

fleet_tag_training
fleet_simulate "$WORK/test" supermarket 42 80

tf calibrate --dataset "$WORK/corridor" --measure single --theta-d 1 --out "$WORK/plain.pb" \
  --threads 1 > "$WORK/cal1.log" 2>&1 || fleet_fail "calibrate without --tag-training"
tf calibrate --dataset "$WORK/corridor" --measure single --theta-d 1 --out "$WORK/site.pb" \
  --tag-training "$WORK/site" --threads 1 > "$WORK/cal2.log" 2>&1 || fleet_fail "calibrate --tag-training"
grep -q "detection model from $WORK/site:" "$WORK/cal2.log" || fleet_fail "calibrate does not name the tag training set"

map() {  # map CALIB OUT [args...]
  local calib=$1 out=$2
  shift 2
  tf map-tags --dataset "$WORK/test" --calibration "$calib" --ground-truth --out "$out" "$@" \
    > "$out.log" 2>&1 || fleet_fail "map-tags $*"
}
map "$WORK/site.pb" "$WORK/stored.csv"
map "$WORK/plain.pb" "$WORK/learned.csv" --training "$WORK/site"
map "$WORK/plain.pb" "$WORK/corridor.csv"
cmp -s "$WORK/stored.csv" "$WORK/learned.csv" ||
  fleet_fail "the stored detection model maps differently from map-tags --training on the same drive"
if cmp -s "$WORK/stored.csv" "$WORK/corridor.csv"; then
  fleet_fail "--tag-training made no difference to the tag map"
fi
[ "$(grep -c '' "$WORK/stored.csv")" -gt 10 ] || fleet_fail "too few tags mapped"
fleet_log "stored model = map-tags --training: $(($(grep -c '' "$WORK/stored.csv") - 1)) tags, identical"

mkdir -p "$WORK/notags"
cp "$WORK/site/ground_truth.csv" "$WORK/site/odometry.csv" "$WORK/site/rfid.jsonl" "$WORK/notags/"
if tf calibrate --dataset "$WORK/corridor" --measure single --theta-d 1 --out "$WORK/x.pb" \
  --tag-training "$WORK/notags" --threads 1 > "$WORK/cal3.log" 2>&1; then
  fleet_fail "calibrate accepted a tag training set without tags.csv"
fi
grep -q "no tags.csv" "$WORK/cal3.log" || fleet_fail "unclear error for a tag training set without tags.csv: $(tail -1 "$WORK/cal3.log")"
[ ! -e "$WORK/x.pb" ] || fleet_fail "a calibration file was written despite the error"
fleet_log "without tags.csv: $(tail -1 "$WORK/cal3.log")"
fleet_log "PASS"
