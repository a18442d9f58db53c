#!/usr/bin/env bash
# Checks the include rules, installs dependencies, builds, and runs the full test suite (unit,
# multi-process).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${TAGFLEET_BUILD_DIR:-$root/build}
export CYCLONEDDS_URI="file://$root/deploy/cyclonedds/loopback.xml"
# gtest_discover_tests applies only the first ENVIRONMENT entry, so the suite gets these from here.
export TAGFLEET_SOURCE_DIR="$root"
export TAGFLEET_BIN_DIR="$build/bin"
# The layer rules first (docs/architecture.md): a forbidden include fails before any build.
bash "$root/scripts/check_includes.sh" "$root"
bash "$root/scripts/build.sh"
cd "$build"
ctest --output-on-failure -j "${TAGFLEET_JOBS:-$(nproc)}"
