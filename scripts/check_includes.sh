#!/usr/bin/env bash
# Fails when a source file includes across a forbidden edge of the layer diagram
# (docs/architecture.md, "What each folder may include"). Usage: check_includes.sh [TREE]
set -euo pipefail
root=$(cd "${1:-$(dirname "$0")/..}" && pwd)
cd "$root"

# The project folders each folder's quoted includes may name ("any" = no limit but the rules
# below). Generated wire types ("tagfleet.h") and <dds/...> are handled separately.
declare -A allowed=(
  [common]="common"
  [slam]="slam common"
  [proto]="proto"
  [io]="io slam common proto"
  [sim]="sim io slam common"
  [fingerprint_db]="fingerprint_db io slam common proto"
  [idl]="idl"
  [transport]="transport slam common"
  [http]="http common"
  [method]="method io slam common proto"
  [services]="services method transport fingerprint_db http io slam common proto"
  [agents]="agents method transport sim io slam common"
  [tools]="any"
  [bench]="any"
  [tests]="any"
  [fuzz]="any"
)

# What tests (*_test.cc, *test_util.h, testing/) may include beyond their folder's list.
declare -A test_allowed=(
  [method]="sim"
)

failures=0
fail() {
  echo "check_includes: $1" >&2
  failures=$((failures + 1))
}

for folder in "${!allowed[@]}"; do
  [[ -d $folder ]] || continue
  while IFS= read -r hit; do
    file=${hit%%:*}
    rest=${hit#*:}
    line=${rest%%:*}
    target=$(sed -E 's/^[^#]*#[[:space:]]*include[[:space:]]*//' <<<"${rest#*:}")
    where="$file:$line: $target"
    name=${target:1:${#target}-2}
    top=${name%%/*}
    # The generated IDL header and the DDS C API stay behind transport/ (idl/ generates them).
    if [[ $name == tagfleet.h || $name == dds/* || $name == dds/dds.h ]]; then
      [[ $folder == transport || $folder == idl ]] || fail "$where: only transport/ sees DDS and the generated wire types"
      continue
    fi
    # transport/'s headers that name DDS or generated types are its own, and its fuzz targets'
    # (fuzz/dds_sample_fuzzer.cc feeds raw samples to its decoders and validators).
    if [[ $name =~ ^transport/(codecs|conversions|validation|typed_reader|typed_writer|qos_profiles|topics)\.h$ &&
          $folder != transport && $folder != fuzz ]]; then
      fail "$where: $name is internal to transport/ (it names DDS or generated wire types)"
      continue
    fi
    if [[ $target == \"* ]]; then
      # tools/ is the top floor: nothing outside it includes it.
      if [[ $top == tools && $folder != tools ]]; then
        fail "$where: $folder/ must not include tools/ (the command-line tool is the top floor)"
        continue
      fi
      [[ ${allowed[$folder]} == any || $name != */* ]] && continue
      [[ " ${allowed[$folder]} " == *" $top "* ]] && continue
      if [[ $file == *_test.cc || $file == *test_util.h || $file == */testing/* ]] &&
        [[ " ${test_allowed[$folder]:-} " == *" $top "* ]]; then
        continue
      fi
      fail "$where: $folder/ may include only ${allowed[$folder]// /, }"
    elif [[ $folder == slam ]]; then
      # slam/ is pure algorithms: the standard library, Eigen and Ceres (and GoogleTest in tests).
      case $name in
        Eigen/* | ceres/* | gtest/* | gmock/*) ;;
        */* | *.h) fail "$where: slam/ may include only the standard library, Eigen and Ceres" ;;
      esac
    fi
  done < <(grep -rnE '^[[:space:]]*#[[:space:]]*include[[:space:]]*["<]' "$folder" \
             --include='*.h' --include='*.cc' || true)
done

# slam/ may see common/status.h only of common/.
while IFS= read -r hit; do
  fail "$hit: slam/ may include only common/status.h of common/"
done < <(grep -rnE '#[[:space:]]*include[[:space:]]*"common/' slam --include='*.h' --include='*.cc' |
           grep -v '"common/status.h"' || true)

if ((failures > 0)); then
  echo "check_includes: $failures forbidden include(s)" >&2
  exit 1
fi
echo "check_includes: ok"
