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
# Every fuzz target briefly, starting from its seeds (which hold every fixed crash):
# docs/fuzzing.md. TAGFLEET_FUZZ_SMOKE=0 skips it.
if [ "${TAGFLEET_FUZZ_SMOKE:-1}" != 0 ]; then
  cd "$root"
  bash "$root/scripts/fuzz.sh" all "${TAGFLEET_FUZZ_SMOKE_SECONDS:-5}"
fi
# CI's sanitizer step (docs/sanitizers.md): ASan+UBSan over the unit tests that fit CI's time,
# in build-asan/ beside the normal build. .ci/run sets TAGFLEET_CI_SANITIZE=1.
if [ "${TAGFLEET_CI_SANITIZE:-0}" = 1 ]; then
  TAGFLEET_SANITIZE_TARGETS='^tagfleet_(slam_[a-z_]+|io|fingerprint_db)_test$' \
    bash "$root/scripts/sanitize.sh" asan
fi
