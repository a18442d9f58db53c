#!/usr/bin/env bash
# Installs every build, test and run-time dependency of tagfleet from Debian 12's archive.
# Idempotent and non-interactive; safe to run repeatedly.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git ca-certificates
  libeigen3-dev libceres-dev libsuitesparse-dev libgoogle-glog-dev libgflags-dev
  cyclonedds-dev cyclonedds-tools libcycloneddsidl0
  protobuf-compiler libprotobuf-dev
  libspdlog-dev libfmt-dev
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  libcli11-dev nlohmann-json3-dev
  # the nodes' HTTP front ends (http/, docs/http.md)
  libcpp-httplib-dev
  iproute2 clang-format
  # clang and libFuzzer (libclang-rt-14-dev) for the fuzz targets, scripts/fuzz.sh
  clang libclang-rt-14-dev
)

# Only the tests and benchmarks need these (tests/inventory_http_test.sh: curl and the OpenAPI
# check's python3-jsonschema; bench/inventory_http_load.sh: wrk). Installed by default;
# TAGFLEET_NO_TEST_PACKAGES=1 skips them on a machine that only builds and runs.
test_packages=(
  curl python3-jsonschema wrk
)
if [ -z "${TAGFLEET_NO_TEST_PACKAGES:-}" ]; then
  packages+=("${test_packages[@]}")
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
