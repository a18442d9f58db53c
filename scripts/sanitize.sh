#!/usr/bin/env bash
# Builds the test binaries with a sanitizer and runs them (docs/sanitizers.md).
#
#   scripts/sanitize.sh asan|tsan [ctest-regex]
#
# asan: AddressSanitizer + UndefinedBehaviorSanitizer (+ LeakSanitizer) in build-asan/, every
#       GoogleTest binary (*_test targets).
# tsan: ThreadSanitizer in build-tsan/, the binaries with concurrent code under test.
# ctest-regex narrows the run to matching test names (ctest -R).
#
# Environment:
#   TAGFLEET_SANITIZE_TARGETS  ERE over CMake target names: which test binaries to build and run
#                              (default per mode, below).
#   TAGFLEET_SANITIZE_BUILD_DIR  build directory (default <root>/build-asan or build-tsan).
#   TAGFLEET_JOBS              build and ctest parallelism (default 2).
#
# Exit status: non-zero if the build fails, a test fails, or any process (tests, their children,
# test discovery) wrote a sanitizer report.
set -euo pipefail

usage() {
  sed -n '2,19s/^# \{0,1\}//p' "$0"
}

mode=${1:-}
case "$mode" in
  asan | tsan) ;;
  -h | --help) usage; exit 0 ;;
  *) usage >&2; exit 2 ;;
esac
regex=${2:-}

root=$(cd "$(dirname "$0")/.." && pwd)
build=${TAGFLEET_SANITIZE_BUILD_DIR:-$root/build-$mode}
jobs=${TAGFLEET_JOBS:-2}
supp=$root/tests/sanitizers

case "$mode" in
  asan)
    option=-DTAGFLEET_SANITIZE=ON
    other=-DTAGFLEET_TSAN=OFF
    default_targets='_test$'
    ;;
  tsan)
    option=-DTAGFLEET_TSAN=ON
    other=-DTAGFLEET_SANITIZE=OFF
    # The threaded code: the mapper (ingest, optimiser, tag map, snapshot and sync threads and the
    # SIGKILL test's child mapper), the inventory service, the fingerprint store (group commit and
    # snapshot threads).
    default_targets='^(tagfleet_mapper_test|mapper_kill_test|tagfleet_inventory_test|tagfleet_fingerprint_db_test)$'
    ;;
esac
targets_re=${TAGFLEET_SANITIZE_TARGETS:-$default_targets}

# Every sanitized process writes its report to $logs/<tool>.<pid> as well as exiting non-zero,
# so a report in a child process whose exit status a test does not check is still counted.
logs=$build/sanitizer-logs
common_opts="log_path=$logs/$mode:log_exe_name=1"
export ASAN_OPTIONS="$common_opts:halt_on_error=1:detect_leaks=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1:suppressions=$supp/asan.supp"
export LSAN_OPTIONS="suppressions=$supp/lsan.supp"
export UBSAN_OPTIONS="$common_opts:halt_on_error=1:print_stacktrace=1:suppressions=$supp/ubsan.supp"
export TSAN_OPTIONS="$common_opts:halt_on_error=1:second_deadlock_stack=1:suppressions=$supp/tsan.supp"
export CYCLONEDDS_URI="file://$root/deploy/cyclonedds/loopback.xml"
export TAGFLEET_SOURCE_DIR="$root"
export TAGFLEET_BIN_DIR="$build/bin"

launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi

seconds() { date +%s; }
# Sets cpu to the CPU seconds (user + system) of the finished child processes so far: on a
# shared machine the wall time depends on the load, this does not. Not called in a subshell,
# whose `times` would count none of them.
cpu_seconds() {
  times >"$build/times.txt"
  cpu=$(awk 'NR == 2 { split($0, f, /[ ms]+/); print int(f[1] * 60 + f[2] + f[3] * 60 + f[4]) }' \
    "$build/times.txt")
}

bash "$root/deploy/install-deps.sh"
t0=$(seconds)
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "$option" "$other" \
  "${launcher[@]}" >"$build.configure.log" 2>&1 || { cat "$build.configure.log" >&2; exit 1; }
mv "$build.configure.log" "$build/configure.log"

# Only the test binaries in the set; their CMake dependencies bring the child executables they
# start (fingerprint_db_crash_writer, tagfleet-mapper). Benchmarks and the CLI are not built.
mapfile -t targets < <(cmake --build "$build" --target help | sed -n 's/^\([A-Za-z0-9_.+-]*\): .*/\1/p' |
  grep -E "$targets_re" | sort -u)
if [ ${#targets[@]} -eq 0 ]; then
  echo "sanitize: no target matches '$targets_re'" >&2
  exit 2
fi
echo "sanitize: $mode: building ${targets[*]}"
rm -rf "$logs"
mkdir -p "$logs"
cmake --build "$build" -j "$jobs" --target "${targets[@]}"
t1=$(seconds)
cpu_seconds
c1=$cpu

# The tests of exactly these binaries (a binary built by an earlier run with another set keeps
# its tests registered): ctest -I with explicit test numbers, read from ctest -N -V.
built=" $(for t in "${targets[@]}"; do printf '%s ' "$build/bin/$t"; done)"
numbers=$(cd "$build" && ctest -N -V | awk -v built="$built" '
  /^[0-9]+: Test command: / { if (index(built, " " $4 " ")) print $1 + 0 }' | paste -sd, -)
if [ -z "$numbers" ]; then
  echo "sanitize: no tests registered for ${targets[*]}" >&2
  exit 1
fi
ctest_args=(--output-on-failure -j "$jobs" -I "0,0,0,$numbers")
if [ -n "$regex" ]; then
  ctest_args+=(-R "$regex")
fi
status=0
(cd "$build" && ctest "${ctest_args[@]}") | tee "$build/ctest.log" || status=1
t2=$(seconds)
cpu_seconds
c2=$cpu

# Reports are counted twice over: the report files, and the first line of every report in the
# output of all tests (ctest's LastTest.log). GCC's UBSan, linked beside ASan, ignores log_path
# and writes to stderr only; a test that fails because of a report shows it in both.
reports=$(find "$logs" -type f | sort)
files=0
if [ -n "$reports" ]; then
  files=$(printf '%s\n' "$reports" | wc -l)
  for f in $reports; do
    echo "==== $f"
    cat "$f"
  done
  status=1
fi
report_re='runtime error:|ERROR: (AddressSanitizer|LeakSanitizer|ThreadSanitizer)|WARNING: ThreadSanitizer'
in_output=$(grep -c -E "$report_re" "$build/Testing/Temporary/LastTest.log" 2>/dev/null || true)
in_output=${in_output:-0}
if [ "$in_output" -gt 0 ]; then
  echo "==== reports in the tests' output ($build/Testing/Temporary/LastTest.log):"
  grep -E "$report_re|^[0-9]+/[0-9]+ Testing: " "$build/Testing/Temporary/LastTest.log" |
    grep -B1 -E "$report_re"
  status=1
fi
summary=$(grep -E '^[0-9]+% tests passed' "$build/ctest.log" || echo "no ctest summary")
printf 'sanitize: %s on %s (%s), %s UTC\n' "$mode" "$(git -C "$root" rev-parse --short HEAD)" \
  "$(git -C "$root" diff --quiet HEAD && echo clean || echo modified)" "$(date -u '+%Y-%m-%d %H:%M')"
printf 'sanitize: build %d s wall (%d s CPU), tests %d s wall (%d s CPU); %s; sanitizer reports: %d file(s), %d in the output\n' \
  $((t1 - t0)) "$c1" $((t2 - t1)) $((c2 - c1)) "$summary" "$files" "$in_output"
exit $status
