#!/usr/bin/env bash
# Installs dependencies, builds, and runs the full test suite (unit, multi-process).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${TAGFLEET_BUILD_DIR:-$root/build}
export CYCLONEDDS_URI="file://$root/deploy/cyclonedds/loopback.xml"
# gtest_discover_tests applies only the first ENVIRONMENT entry, so the suite gets these from here.
export TAGFLEET_SOURCE_DIR="$root"
export TAGFLEET_BIN_DIR="$build/bin"
bash "$root/scripts/build.sh"
cd "$build"
ctest --output-on-failure -j "${TAGFLEET_JOBS:-$(nproc)}"
# Every fuzz target briefly, starting from its seeds (which hold every fixed crash):
# docs/fuzzing.md. TAGFLEET_FUZZ_SMOKE=0 skips it.
if [ "${TAGFLEET_FUZZ_SMOKE:-1}" != 0 ]; then
  cd "$root"
  bash "$root/scripts/fuzz.sh" all "${TAGFLEET_FUZZ_SMOKE_SECONDS:-5}"
fi
