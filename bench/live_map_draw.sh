#!/usr/bin/env bash
# How fast the live map page draws a large map (docs/benchmarks.md, "Live map"): serves a
# synthetic map (build/bin/live_map_bench: --tags tags along racks, --robots robots with full
# paths, the most loop closures the page is sent) and loads the page in headless Chromium
# through chromedriver (tests/live_map_browser.py bench), RUNS times: navigation start -> the
# performance mark 'tags-drawn' (the first frame with every tag). Prints one JSON line.
# Usage: bench/live_map_draw.sh [TAGS [ROBOTS [RUNS]]]   (defaults 10000 100 5)
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
bin=${TAGFLEET_BIN_DIR:-$src/build/bin}
tags=${1:-10000}
robots=${2:-100}
runs=${3:-5}
[ -x "$bin/live_map_bench" ] || { echo "live_map_draw: build live_map_bench first" >&2; exit 1; }
work=$(mktemp -d "${TMPDIR:-/tmp}/tagfleet-live-map-draw.XXXXXX")
server=
cleanup() {
  [ -n "$server" ] && kill -TERM "$server" 2>/dev/null && wait "$server" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
"$bin/live_map_bench" --tags "$tags" --robots "$robots" --http-listen 127.0.0.1:0 \
  --http-port-file "$work/port" >"$work/server.log" 2>&1 &
server=$!
for _ in $(seq 1 100); do [ -s "$work/port" ] && break; sleep 0.1; done
[ -s "$work/port" ] || { cat "$work/server.log" >&2; exit 1; }
python3 "$src/tests/live_map_browser.py" bench --url "http://127.0.0.1:$(cat "$work/port")/" \
  --runs "$runs"
