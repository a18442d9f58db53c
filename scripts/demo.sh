#!/usr/bin/env bash
# The main job: installs dependencies, builds, then simulates a supermarket run, scores its odometry
# against ground truth and draws the map, and finally runs the fleet: `tagfleet demo` starts the
# mapper and three robot agents as separate processes over loopback DDS, replays a simulated
# warehouse 20x faster than real time with live progress, and summarises the merged map.
# Output goes to out/demo/ (or $TAGFLEET_DEMO_DIR) and out/demo-fleet/ (or $TAGFLEET_FLEET_DIR).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${TAGFLEET_BUILD_DIR:-$root/build}
out=${TAGFLEET_DEMO_DIR:-$root/out/demo}
export CYCLONEDDS_URI="file://$root/deploy/cyclonedds/loopback.xml"
bash "$root/scripts/build.sh"
tf="$build/bin/tagfleet"
mkdir -p "$out"
"$tf" simulate --scenario supermarket --seed 1 --out "$out/supermarket"
"$tf" evaluate-trajectory --dataset "$out/supermarket"
"$tf" plot --dataset "$out/supermarket" --out "$out/supermarket.svg"
echo "demo: wrote $out/supermarket (dataset) and $out/supermarket.svg"
"$tf" demo --out "${TAGFLEET_FLEET_DIR:-$root/out/demo-fleet}"
