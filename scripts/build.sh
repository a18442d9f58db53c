#!/usr/bin/env bash
# Installs dependencies (if missing) and builds tagfleet into build/ (or $TAGFLEET_BUILD_DIR).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${TAGFLEET_BUILD_DIR:-$root/build}
bash "$root/deploy/install-deps.sh"
jobs=${TAGFLEET_JOBS:-$(nproc)}
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=${TAGFLEET_BUILD_TYPE:-RelWithDebInfo} "$@" >/dev/null
cmake --build "$build" -j "$jobs"
