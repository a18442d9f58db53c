#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, docs/fuzzing.md) with clang, ASan and UBSan into
# build-fuzz/ (or $TAGFLEET_FUZZ_BUILD_DIR) and runs one of them, or each, for SECONDS.
#   scripts/fuzz.sh TARGET SECONDS [libFuzzer flags...]
# TARGET is a fuzzer name without "_fuzzer" (g2o, rfid_jsonl, dataset_csv, calibration,
# wal_record, snapshot, dds_sample, inventory_query, mapper_config) or "all". The run starts from
# the seeds in fuzz/corpus/TARGET (which includes every fixed crash), keeps what it finds in
# build-fuzz/corpus/TARGET, writes a crashing input to build-fuzz/crashes/TARGET/ and fails.
# One summary line per target: executions, coverage (cov, ft) and corpus size.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${TAGFLEET_FUZZ_BUILD_DIR:-$root/build-fuzz}
if [ $# -lt 2 ] || [ "$1" = "--help" ] || [ "$1" = "-h" ]; then
  sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'
  [ $# -ge 1 ] && { [ "$1" = "--help" ] || [ "$1" = "-h" ]; } && exit 0
  exit 2
fi
target=$1
seconds=$2
shift 2

all_targets=(dataset_csv rfid_jsonl g2o calibration wal_record snapshot dds_sample inventory_query
  mapper_config)
if [ "$target" = all ]; then
  targets=("${all_targets[@]}")
else
  if [ ! -f "$root/fuzz/${target}_fuzzer.cc" ]; then
    echo "fuzz.sh: no fuzz target '$target' (fuzz/${target}_fuzzer.cc); known: ${all_targets[*]}" >&2
    exit 2
  fi
  targets=("$target")
fi

launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
cmake -S "$root" -B "$build" -G Ninja -DTAGFLEET_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ "${launcher[@]}" >/dev/null
build_targets=()
for t in "${targets[@]}"; do build_targets+=("${t}_fuzzer"); done
cmake --build "$build" -j "${TAGFLEET_JOBS:-$(nproc)}" --target "${build_targets[@]}"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
status=0
for t in "${targets[@]}"; do
  mkdir -p "$build/corpus/$t" "$build/crashes/$t" "$build/logs"
  log="$build/logs/$t.log"
  echo "fuzz.sh: $t for ${seconds}s"
  if ! "$build/bin/${t}_fuzzer" -max_total_time="$seconds" -print_final_stats=1 \
      -timeout=10 -rss_limit_mb=2048 -artifact_prefix="$build/crashes/$t/" "$@" \
      "$build/corpus/$t" "$root/fuzz/corpus/$t" >"$log" 2>&1; then
    echo "fuzz.sh: $t FAILED; log $log, input in $build/crashes/$t/" >&2
    tail -n 40 "$log" >&2
    status=1
    continue
  fi
  done_line=$(grep -E '^#[0-9]+[[:space:]]+DONE' "$log" | tail -n 1 || true)
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$done_line")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$done_line")
  corp=$(sed -n 's/.* corp: \([0-9]*\/[0-9]*[a-zA-Z]*\).*/\1/p' <<<"$done_line")
  echo "fuzz.sh: $t ok: execs=$execs cov=$cov ft=$ft corpus=$corp"
done
exit $status
