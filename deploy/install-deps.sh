#!/usr/bin/env bash
# Installs tagfleet's dependencies from Debian 12's archive. Idempotent and non-interactive.
#
#   deploy/install-deps.sh             build + test (a development or CI machine; the default)
#   deploy/install-deps.sh --build     what building needs (compilers, -dev packages, tools)
#   deploy/install-deps.sh --test      what the test suite needs beyond the build
#   deploy/install-deps.sh --runtime   only the shared libraries the built programs load (the
#                                      runtime container image, a robot)
# Options combine (--build --test is the default).
set -euo pipefail

build_packages=(
  build-essential cmake ninja-build pkg-config git ca-certificates
  libeigen3-dev libceres-dev libsuitesparse-dev libgoogle-glog-dev libgflags-dev
  cyclonedds-dev cyclonedds-tools libcycloneddsidl0
  protobuf-compiler libprotobuf-dev
  libspdlog-dev libfmt-dev
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  libcli11-dev nlohmann-json3-dev
  # the nodes' HTTP front ends (http/, docs/http.md)
  libcpp-httplib-dev
  clang-format
)

test_packages=(
  iproute2
  # the multi-process tests' checks (tests/*.sh); systemd-analyze, a YAML parser and
  # docker-compose's schema check (`config`, no daemon) for the deployment files
  # (tests/deploy_config_test.sh)
  python3 python3-yaml systemd docker-compose
  # clang and libFuzzer (libclang-rt-14-dev) for the fuzz targets, scripts/fuzz.sh
  clang libclang-rt-14-dev
  # headless Chromium and its WebDriver for the live map's real-browser test
  # (tests/live_map_browser_test.sh) and its benchmark (bench/live_map_draw.sh)
  chromium chromium-driver
  # the HTTP endpoints' tests (tests/telemetry_http_test.sh, tests/inventory_http_test.sh: curl;
  # the OpenAPI check: python3-jsonschema) and the HTTP load benchmark (bench/inventory_http_load.sh)
  curl python3-jsonschema wrk
  # the fleet's DDS Security credentials (deploy/security/make-credentials.sh): their tests and
  # the demo's throwaway credentials (the default install has both --build and --test)
  openssl
)

# What `ldd` of tagfleet, tagfleet-mapper, tagfleet-inventory and tagfleet-agent resolves to
# (dpkg -S), by package; apt adds their own dependencies.
runtime_packages=(
  libddsc0debian libprotobuf32 libspdlog1.10 libfmt9 libgoogle-glog0v6 libgflags2.2
  libcholmod3 libcxsparse3 libamd2 libcamd2 libccolamd2 libcolamd2 libsuitesparseconfig5
  libmetis5 libatlas3-base libgomp1 libcpp-httplib0.11 libssl3 libunwind8
  ca-certificates
  # the compose file's credentials service (deploy/security/make-credentials.sh) and the
  # entrypoints' check of a certificate's name (deploy/docker/credentials-lib.sh)
  openssl
)

packages=()
chosen=0
for arg in "$@"; do
  case "$arg" in
    --build) packages+=("${build_packages[@]}"); chosen=1 ;;
    --test) packages+=("${test_packages[@]}"); chosen=1 ;;
    --runtime) packages+=("${runtime_packages[@]}"); chosen=1 ;;
    -h|--help) sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "install-deps: unknown option '$arg' (--build, --test, --runtime)" >&2; exit 2 ;;
  esac
done
if [ $chosen -eq 0 ]; then packages=("${build_packages[@]}" "${test_packages[@]}"); fi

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
