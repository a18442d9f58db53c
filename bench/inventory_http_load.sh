#!/usr/bin/env bash
# GET /v1/tags/{epc} against a 100 000-tag map: bench/inventory_http_server.cc pinned to CPU 0,
# wrk (keep-alive) pinned to CPU 1, random EPCs of the map. Prints wrk's numbers and the stand-in
# DDS writer's lock waits, then the same writer without HTTP load for comparison.
# Usage: bench/inventory_http_load.sh [BIN_DIR]   (env: CONNECTIONS, DURATION_S, WRK_THREADS,
# TAGS, SERVER_CPU, CLIENT_CPU)
set -euo pipefail
BIN=${1:-$(cd "$(dirname "$0")/.." && pwd)/build/bin}
CONNECTIONS=${CONNECTIONS:-4}  # = the server's worker threads: each holds a connection while open
DURATION_S=${DURATION_S:-10}
WRK_THREADS=${WRK_THREADS:-2}
TAGS=${TAGS:-100000}
SERVER_CPU=${SERVER_CPU:-0}
CLIENT_CPU=${CLIENT_CPU:-1}
command -v wrk >/dev/null || { echo "wrk is not installed (deploy/install-deps.sh)" >&2; exit 1; }
[ -x "$BIN/inventory_http_server" ] || { echo "$BIN/inventory_http_server is missing" >&2; exit 1; }
W=$(mktemp -d)
SERVER=""
cleanup() {
  [ -n "$SERVER" ] && kill -TERM "$SERVER" 2>/dev/null && wait "$SERVER" 2>/dev/null
  rm -rf "$W"
}
trap cleanup EXIT

start_server() {  # start_server ARGS...: sets SERVER, PORT
  rm -f "$W/port"
  taskset -c "$SERVER_CPU" "$BIN/inventory_http_server" --tags "$TAGS" --http-port-file "$W/port" \
    --epc-file "$W/epcs.txt" ${SERVER_ARGS:-} "$@" >"$W/server.log" 2>&1 &
  SERVER=$!
  for _ in $(seq 1 300); do [ -s "$W/port" ] && break; sleep 0.1; done
  [ -s "$W/port" ] || { cat "$W/server.log" >&2; exit 1; }
  PORT=$(cat "$W/port")
}
stop_server() {
  kill -TERM "$SERVER"
  wait "$SERVER" || true
  SERVER=""
  grep '^writer:' "$W/server.log" || true
}

cat >"$W/epcs.lua" <<LUA
local epcs = {}
for line in io.lines("$W/epcs.txt") do epcs[#epcs + 1] = line end
math.randomseed(7)
request = function()
  return wrk.format("GET", "/v1/tags/" .. epcs[math.random(#epcs)])
end
LUA

start_server
echo "server: $(head -n 1 "$W/server.log"), CPU $SERVER_CPU; wrk: CPU $CLIENT_CPU, $WRK_THREADS threads, $CONNECTIONS connections, ${DURATION_S} s, keep-alive"
curl -sS -o /dev/null -w 'check: %{http_code}\n' "http://127.0.0.1:$PORT/v1/tags/$(head -n 1 "$W/epcs.txt")"
taskset -c "$CLIENT_CPU" wrk -t"$WRK_THREADS" -c"$CONNECTIONS" -d"${DURATION_S}s" --latency \
  -s "$W/epcs.lua" "http://127.0.0.1:$PORT" | tee "$W/wrk.txt"
echo "with HTTP load:"
stop_server
start_server
sleep "$DURATION_S"
echo "without HTTP load:"
stop_server
RPS=$(awk '/^Requests\/sec:/ {print $2}' "$W/wrk.txt")
P99=$(awk '$1 == "99%" {print $2}' "$W/wrk.txt")
NON2XX=$(awk '/Non-2xx/ {print $NF}' "$W/wrk.txt")
echo "result: ${RPS} requests/s, p99 ${P99}, non-2xx ${NON2XX:-0} (targets: >= 5000 requests/s, p99 <= 5 ms)"
