#!/usr/bin/env bash
# The inventory's HTTP/JSON API, multi-process (docs/http-api.md): tagfleet-inventory with
# --http-listen on a free port (reported through --http-port-file), fed a 400-tag map by
# tagfleet-publish-tag-map, asked with curl. Checks: 503 before the map; each endpoint's answer,
# the same documents as `tagfleet query --json`; paging and a token refused once the map
# changed; GET /v1/changes (empty before any change, 503 while a change history streams in,
# then the document of `tagfleet query --json changes`); every bad-input kind; bearer tokens; CORS; the rate limit of one address not
# starving another; a slow client disconnected; /openapi.json the checked-in file; and every
# response recorded here validated against the schema the OpenAPI document declares for it,
# every declared response (but 500) seen at least once.
set -euo pipefail
FLEET_NAME=inventory-http
source "$(dirname "$0")/fleet_lib.sh"
fleet_require_bins tagfleet-inventory tagfleet-publish-tag-map tagfleet-publish-tag-changes tagfleet
command -v curl >/dev/null || fleet_fail "curl is not installed (deploy/install-deps.sh)"
/usr/bin/python3 -c 'import jsonschema' 2>/dev/null ||
  fleet_fail "python3-jsonschema is not installed (deploy/install-deps.sh)"
fleet_claim_domain
W=$FLEET_WORK
PART="inventory-http-$$"
OPENAPI="$FLEET_SRC/services/inventory/openapi.json"
MANIFEST="$W/responses.txt"
: >"$MANIFEST"
N=0

# 400 tags on 10 shelves (as tests/inventory_replicas_test.sh), every eighth one unplaced.
/usr/bin/python3 - "$W/tags.csv" <<'PY'
import sys
with open(sys.argv[1], "w") as f:
    f.write("epc,x,y,cov_xx,cov_xy,cov_yy,n_reads,last_seen,robot,state\n")
    for i in range(400):
        shelf, k = divmod(i, 40)
        f.write("E28011606000020000%06X,%.3f,%.3f,%.5f,%.5f,%.5f,%d,%.2f,r%d,%s\n" % (
            i, 0.5 * k, 2.0 * shelf, 0.01 + 0.001 * k, 0.002, 0.02, 1 + i % 12,
            1000.0 + i, 1 + i % 3, "unplaced" if i % 8 == 7 else "present"))
PY

# start_inventory NAME ARGS... : an inventory serving HTTP on a free loopback port; sets PORT.
start_inventory() {
  local name=$1
  shift
  fleet_spawn "$name" "$FLEET_BIN/tagfleet-inventory" --partition "$PART" --domain "$FLEET_DOMAIN" \
    --name "$name" --status-period-s 0 --http-listen 127.0.0.1:0 --http-port-file "$W/$name.port" "$@"
  for _ in $(seq 1 100); do
    [ -s "$W/$name.port" ] && break
    kill -0 "$FLEET_LAST_PID" 2>/dev/null || fleet_fail "$name exited: $(tail -n 3 "$W/$name.log")"
    sleep 0.1
  done
  [ -s "$W/$name.port" ] || fleet_fail "$name wrote no port file"
  PORT=$(cat "$W/$name.port")
  grep -q "http: listening on 127.0.0.1:$PORT" "$W/$name.log" || fleet_fail "$name did not log its port"
}

# call TEMPLATE EXPECTED_STATUS CURL_ARGS... : one request; the body lands in $BODY, the
# response is recorded for the OpenAPI check.
call() {
  local template=$1 want=$2
  shift 2
  N=$((N + 1))
  BODY="$W/r$N.json"
  local method=GET
  for a in "$@"; do [ "$a" = "--data" ] || [ "$a" = "--data-binary" ] && method=POST; done
  STATUS=$(curl -sS -o "$BODY" -w '%{http_code}' "$@") || fleet_fail "curl $* failed"
  [ "$STATUS" = "$want" ] || fleet_fail "$method $* -> $STATUS, expected $want: $(head -c 300 "$BODY")"
  echo "$method $template $STATUS $BODY" >>"$MANIFEST"
}
# field FILE EXPR : a Python expression over the parsed body `d`.
field() { /usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print($2)" "$1"; }
expect_error() {  # expect_error REASON WORDS : the last body is the JSON error with REASON
  [ "$(field "$BODY" 'd["status"]')" = "$1" ] || fleet_fail "status not $1: $(cat "$BODY")"
  grep -qF -- "$2" "$BODY" || fleet_fail "message lacks '$2': $(cat "$BODY")"
}

EPC=E2801160600002000000018F
LOOKUP='{"epcs": ["E2801160600002000000018F", "E28011606000020000FFFFFF"]}'

# --- A: open API, started before any map exists.
start_inventory inv-a --map-settle-s 0.3 --http-max-lookup 5 --http-read-timeout-s 1
A="http://127.0.0.1:$PORT"
fleet_log "inv-a serves HTTP on port $PORT"
call /v1/tags/{epc} 503 "$A/v1/tags/$EPC"
expect_error unavailable "no tag map received yet; retry later"
call /v1/tags 503 "$A/v1/tags?near=10,9,1.2"
call /v1/tags:lookup 503 -H 'Content-Type: application/json' --data "$LOOKUP" "$A/v1/tags:lookup"

fleet_spawn publisher "$FLEET_BIN/tagfleet-publish-tag-map" --csv "$W/tags.csv" --partition "$PART" \
  --domain "$FLEET_DOMAIN" --map-version 3
PUBLISHER=$FLEET_LAST_PID
fleet_wait_for_log "$W/publisher.log" '^published 400$' 20 || fleet_fail "publisher did not publish"
fleet_wait_for_log "$W/inv-a.log" 'answering from 400 tags' 20 || fleet_fail "inv-a never became ready"

# where: the document of `tagfleet query --json where`.
call /v1/tags/{epc} 200 "$A/v1/tags/$EPC"
"$FLEET_BIN/tagfleet" query --domain "$FLEET_DOMAIN" --partition "$PART" --timeout-s 10 --json \
  where "$EPC" >"$W/cli-where.json" || fleet_fail "tagfleet query where failed"
/usr/bin/python3 - "$BODY" "$W/cli-where.json" <<'PY' || fleet_fail "HTTP and CLI where documents differ"
import json, sys
http, cli = (json.load(open(p)) for p in sys.argv[1:])
assert http == cli, (http, cli)
(e,) = http["results"]
assert (e["x_m"], e["y_m"], e["n_reads"], e["last_robot"], e["map_version"], e["state"]) == (
    19.5, 18.0, 4, "r1", 3, "unplaced"), e
PY
# The text form carries the state beside last seen.
"$FLEET_BIN/tagfleet" query --domain "$FLEET_DOMAIN" --partition "$PART" --timeout-s 10 \
  where "$EPC" >"$W/cli-where.txt" || fleet_fail "tagfleet query where (text) failed"
grep -q '^  state        unplaced$' "$W/cli-where.txt" || fleet_fail "no state in: $(cat "$W/cli-where.txt")"
call /v1/tags/{epc} 404 "$A/v1/tags/E28011606000020000FFFFFF"
expect_error not_found "tag E28011606000020000FFFFFF not seen"

# near and box: the CLI's documents, plus next_page_token when more matched.
call /v1/tags 200 "$A/v1/tags?near=10,9,1.2"
NEAR=$BODY
"$FLEET_BIN/tagfleet" query --domain "$FLEET_DOMAIN" --partition "$PART" --timeout-s 10 --json \
  near 10 9 1.2 >"$W/cli-near.json" || fleet_fail "tagfleet query near failed"
call /v1/tags 200 "$A/v1/tags?box=2,2,3,4&limit=3"
BOX=$BODY
"$FLEET_BIN/tagfleet" query --domain "$FLEET_DOMAIN" --partition "$PART" --timeout-s 10 --json \
  box 2 2 3 4 --limit 3 >"$W/cli-box.json" || fleet_fail "tagfleet query box failed"
/usr/bin/python3 - "$NEAR" "$W/cli-near.json" "$BOX" "$W/cli-box.json" <<'PY' || fleet_fail "HTTP and CLI listings differ"
import json, sys
near, cli_near, box, cli_box = (json.load(open(p)) for p in sys.argv[1:])
assert near == cli_near and near["count"] == 6, (near, cli_near)
assert "next_page_token" in box, box
box.pop("next_page_token")
assert box == cli_box and box["count"] == 3, (box, cli_box)
PY

# Listing by state: the unplaced tags of an area, the same over HTTP and from the CLI.
call /v1/tags 200 "$A/v1/tags?box=0,0,20,20&state=unplaced&limit=1000"
UNPLACED=$BODY
"$FLEET_BIN/tagfleet" query --domain "$FLEET_DOMAIN" --partition "$PART" --timeout-s 10 --json \
  box 0 0 20 20 --limit 1000 --state unplaced >"$W/cli-unplaced.json" ||
  fleet_fail "tagfleet query box --state failed"
/usr/bin/python3 - "$UNPLACED" "$W/cli-unplaced.json" <<'PY' || fleet_fail "state listings differ"
import json, sys
http, cli = (json.load(open(p)) for p in sys.argv[1:])
assert http == cli, (http, cli)
assert http["count"] == 50 and http["query"]["state"] == "unplaced", http["count"]
assert {e["state"] for e in http["results"]} == {"unplaced"}
assert sorted(int(e["epc"][-6:], 16) % 8 for e in http["results"]) == [7] * 50
PY
"$FLEET_BIN/tagfleet" query --domain "$FLEET_DOMAIN" --partition "$PART" --timeout-s 10 \
  near 10 9 50 --state gone >/dev/null 2>"$W/cli-bad-state.txt" && fleet_fail "--state gone accepted"
grep -qF "query: near: state filter 'gone': 'gone' is not a tag state" "$W/cli-bad-state.txt" ||
  fleet_fail "bad --state message: $(cat "$W/cli-bad-state.txt")"

# Paging: 400 tags in pages of 150, the same as one listing.
call /v1/tags 200 "$A/v1/tags?box=0,0,20,20&limit=10000"
cp "$BODY" "$W/all.json"
TOKEN=""
: >"$W/pages.txt"
for _ in 1 2 3 4; do
  call /v1/tags 200 "$A/v1/tags?box=0,0,20,20&limit=150${TOKEN:+&page_token=$TOKEN}"
  echo "$BODY" >>"$W/pages.txt"
  TOKEN=$(field "$BODY" 'd.get("next_page_token", "")')
  [ -n "$TOKEN" ] || break
done
/usr/bin/python3 - "$W/all.json" $(cat "$W/pages.txt") <<'PY' || fleet_fail "pages do not add up to the listing"
import json, sys
everything = json.load(open(sys.argv[1]))
pages = [json.load(open(p)) for p in sys.argv[2:]]
assert [p["count"] for p in pages] == [150, 150, 100], [p["count"] for p in pages]
assert {p["map_version"] for p in pages} == {3}
assert sum((p["results"] for p in pages), []) == everything["results"]
assert "next_page_token" not in pages[-1]
PY
call /v1/tags 200 "$A/v1/tags?near=10,9,5&limit=2"
STALE_TOKEN=$(field "$BODY" 'd["next_page_token"]')

# Every kind of bad input: 400 invalid_argument with the reason.
bad() {  # bad QUERY WORDS
  call /v1/tags 400 "$A/v1/tags?$1"
  expect_error invalid_argument "$2"
}
bad "near=1,2" "expected X,Y,R"
bad "near=1,2,nan" "near: radius nan is not a finite number"
bad "near=1,2,inf" "near: radius inf is not a finite number"
bad "near=1,2,-1" "near: radius -1 m is negative"
bad "near=1,2,5000" "near: radius 5000 m exceeds the limit of 1000 m"
bad "box=5,0,1,1" "box: inverted box, x0 5 > x1 1"
bad "box=-1e6,-1e6,1e6,1e6" "box: area 4e+12 m² exceeds the limit of 1e+06 m²"
bad "box=0,0,1e6,1e6" "box: area 1e+12 m² exceeds the limit of 1e+06 m²"
bad "near=1,1,1&box=0,0,1,1" "give exactly one of"
bad "near=1,1,1&limit=0" "near: result limit 0 is not in 1..10000"
bad "near=1,1,1&limit=x" "is not a whole number"
bad "near=1,1,1&sort=epc" "unknown query parameter 'sort'"
bad "near=%ZZ,1,1" "expected X,Y,R"
bad "near=1,1,1&page_token=garbage" "malformed page_token"
bad "near=1,1,1&state=lost" "near: state filter 'lost': 'lost' is not a tag state"
call /v1/tags/{epc} 400 "$A/v1/tags/XYZ"
expect_error invalid_argument "malformed EPC 'XYZ': expected 24 hexadecimal digits, got 3 characters"
call /v1/tags/{epc} 400 "$A/v1/tags/G2801160600002000000018F"
expect_error invalid_argument "character 1 ('G') is not a hexadecimal digit"

# Batch lookup.
call /v1/tags:lookup 200 -H 'Content-Type: application/json' --data "$LOOKUP" "$A/v1/tags:lookup"
[ "$(field "$BODY" 'd["count"], d["not_found"]')" = "1 ['E28011606000020000FFFFFF']" ] ||
  fleet_fail "lookup: $(cat "$BODY")"
call /v1/tags:lookup 400 -H 'Content-Type: application/json' --data '{"epcs": ["XYZ"]}' "$A/v1/tags:lookup"
expect_error invalid_argument "epcs[0]: malformed EPC 'XYZ'"
call /v1/tags:lookup 400 -H 'Content-Type: application/json' --data 'not json' "$A/v1/tags:lookup"
expect_error invalid_argument "body is not JSON"
call /v1/tags:lookup 413 -H 'Content-Type: application/json' \
  --data '{"epcs": ["A", "B", "C", "D", "E", "F"]}' "$A/v1/tags:lookup"
expect_error payload_too_large "6 EPCs exceed the limit of 5 per lookup"
head -c 2000000 /dev/zero | tr '\0' ' ' >"$W/huge.json"
call /v1/tags:lookup 413 -H 'Content-Type: application/json' --data-binary "@$W/huge.json" "$A/v1/tags:lookup"
expect_error payload_too_large "request body too large"

# Changes: none detected yet is an empty answer, not an error.
call /v1/changes 200 "$A/v1/changes?since=0"
[ "$(field "$BODY" 'd["count"], d["results"]')" = "0 []" ] || fleet_fail "changes: $(cat "$BODY")"
call /v1/changes 400 "$A/v1/changes?since=-1"
expect_error invalid_argument "changes: since -1 s is negative"
call /v1/changes 400 "$A/v1/changes?kind=lost"
expect_error invalid_argument "'lost' is not a change kind; give one or more of moved, appeared or missing"
# 30 changes, one every 100 ms: the stream does not pause for inv-a's --map-settle-s 0.3 until
# it ends, so meanwhile the replica answers 503.
fleet_spawn changes "$FLEET_BIN/tagfleet-publish-tag-changes" --partition "$PART" \
  --domain "$FLEET_DOMAIN" --count 30 --period-ms 100
CHANGES=$FLEET_LAST_PID
N=$((N + 1))
BODY="$W/r$N.json"
for _ in $(seq 1 50); do
  STATUS=$(curl -sS -o "$BODY" -w '%{http_code}' "$A/v1/changes") || fleet_fail "curl failed"
  [ "$STATUS" = 503 ] && break
  sleep 0.05
done
[ "$STATUS" = 503 ] || fleet_fail "changes: no 503 while the history streamed in: $(cat "$BODY")"
expect_error unavailable "receiving the tag changes ("
echo "GET /v1/changes 503 $BODY" >>"$MANIFEST"
fleet_wait_for_log "$W/changes.log" '^published 30$' 20 || fleet_fail "change publisher did not publish"
for _ in $(seq 1 50); do
  STATUS=$(curl -sS -o "$W/changes-poll.json" -w '%{http_code}' "$A/v1/changes?since=1100") || true
  [ "$STATUS" = 200 ] && break
  sleep 0.1
done
call /v1/changes 200 "$A/v1/changes?since=1100&kind=moved,missing&limit=5"
"$FLEET_BIN/tagfleet" query --domain "$FLEET_DOMAIN" --partition "$PART" --timeout-s 10 --json \
  changes --since 1100 --kind missing,moved --limit 5 >"$W/cli-changes.json" ||
  fleet_fail "tagfleet query changes failed"
/usr/bin/python3 - "$BODY" "$W/cli-changes.json" <<'PY' || fleet_fail "HTTP and CLI changes documents differ"
import json, sys
http, cli = (json.load(open(p)) for p in sys.argv[1:])
assert http.pop("next_page_token"), http
# seq s is detected at 1000 + 10 s, of kind moved, appeared, missing in turn from seq 1.
assert [c["seq"] for c in http["results"]] == [10, 12, 13, 15, 16], http
assert http["message"].startswith("14 changes matched"), http["message"]
assert http == cli, (http, cli)
PY
TOKEN=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["next_page_token"])' "$BODY")
call /v1/changes 200 "$A/v1/changes?since=1100&kind=moved,missing&limit=5&page_token=$TOKEN"
[ "$(field "$BODY" '[c["seq"] for c in d["results"]]')" = "[18, 19, 21, 22, 24]" ] ||
  fleet_fail "changes page 2: $(cat "$BODY")"
kill -TERM "$CHANGES"
wait "$CHANGES" 2>/dev/null || true

# The served document is the checked-in file, byte for byte.
call /openapi.json 200 "$A/openapi.json"
cmp -s "$BODY" "$OPENAPI" || fleet_fail "/openapi.json differs from $OPENAPI"

# No CORS unless configured.
curl -sS -D "$W/nocors.h" -o /dev/null -H 'Origin: https://dash.example' "$A/v1/tags/$EPC"
! grep -qi '^access-control-allow-origin' "$W/nocors.h" || fleet_fail "CORS header without --http-cors-origin"

# A slow client (half a request line, then nothing) is disconnected after --http-read-timeout-s 1.
T0=$(date +%s.%N)
timeout 10 bash -c "exec 3<>/dev/tcp/127.0.0.1/$PORT; printf 'GET /v1/tags' >&3; cat <&3 >/dev/null" ||
  fleet_fail "a slow client was not disconnected within 10 s"
SLOW_S=$(/usr/bin/python3 -c "import sys; print('%.1f' % ($(date +%s.%N) - $T0))")
fleet_log "slow client disconnected after $SLOW_S s"

# The map changes (a republished map with another version): the old page token is refused.
kill -TERM "$PUBLISHER"
wait "$PUBLISHER" 2>/dev/null || true
fleet_spawn publisher2 "$FLEET_BIN/tagfleet-publish-tag-map" --csv "$W/tags.csv" --partition "$PART" \
  --domain "$FLEET_DOMAIN" --map-version 4
fleet_wait_for_log "$W/publisher2.log" '^published 400$' 20 || fleet_fail "publisher2 did not publish"
for _ in $(seq 1 100); do
  curl -sS "$A/v1/tags/$EPC" | grep -q '"map_version":4' && break
  sleep 0.1
done
call /v1/tags 409 "$A/v1/tags?near=10,9,5&limit=2&page_token=$STALE_TOKEN"
expect_error map_changed "the tag map changed since this listing began (now map version 4)"

# --- B: tokens, CORS and a tight rate limit.
printf '# callers\nops 0123456789abcdef0123\ndash ZYXWVUTSRQPONMLKJIHG\n' >"$W/tokens.txt"
start_inventory inv-b --map-settle-s 0.3 --http-token-file "$W/tokens.txt" \
  --http-cors-origin https://dash.example --http-rate-limit-rps 0.01 --http-rate-limit-burst 9
B="http://127.0.0.1:$PORT"
fleet_wait_for_log "$W/inv-b.log" 'answering from 400 tags' 20 || fleet_fail "inv-b never became ready"
! grep -q "is open to anyone" "$W/inv-b.log" || fleet_fail "inv-b warned although it has tokens"
AUTH='Authorization: Bearer 0123456789abcdef0123'
call /v1/tags/{epc} 401 "$B/v1/tags/$EPC"
expect_error unauthenticated "give a bearer token"
call /v1/tags 401 -H 'Authorization: Bearer 0123456789abcdef0124' "$B/v1/tags?near=1,1,1"
expect_error unauthenticated "the bearer token is not known"
call /v1/tags:lookup 401 -H 'Content-Type: application/json' --data "$LOOKUP" "$B/v1/tags:lookup"
call /v1/changes 401 "$B/v1/changes"
call /v1/tags/{epc} 200 -H "$AUTH" "$B/v1/tags/$EPC"
call /v1/tags 200 -H 'Authorization: Bearer ZYXWVUTSRQPONMLKJIHG' "$B/v1/tags?near=10,9,1.2"
call /openapi.json 200 "$B/openapi.json"
curl -sS -D "$W/preflight.h" -o /dev/null -X OPTIONS -H 'Origin: https://dash.example' \
  -H 'Access-Control-Request-Method: GET' -H 'Access-Control-Request-Headers: authorization' \
  "$B/v1/tags/$EPC"
grep -q '^HTTP/1.1 204' "$W/preflight.h" || fleet_fail "preflight not 204: $(cat "$W/preflight.h")"
grep -qi '^access-control-allow-origin: https://dash.example' "$W/preflight.h" || fleet_fail "preflight without origin"
grep -qi '^access-control-allow-headers: Authorization' "$W/preflight.h" || fleet_fail "preflight without headers"
curl -sS -D "$W/cors.h" -o /dev/null -H "$AUTH" -H 'Origin: https://dash.example' "$B/v1/tags/$EPC"
grep -qi '^access-control-allow-origin: https://dash.example' "$W/cors.h" || fleet_fail "no CORS header"
# 9 requests so far from 127.0.0.1 (the preflight and the CORS GET included): the burst is spent.
call /v1/tags/{epc} 429 -H "$AUTH" "$B/v1/tags/$EPC"
expect_error rate_limited "too many requests from 127.0.0.1"
call /v1/tags 429 -H "$AUTH" "$B/v1/tags?near=1,1,1"
call /v1/tags:lookup 429 -H "$AUTH" -H 'Content-Type: application/json' --data "$LOOKUP" "$B/v1/tags:lookup"
call /v1/changes 429 -H "$AUTH" "$B/v1/changes"
call /openapi.json 429 "$B/openapi.json"
# ...while another address is served.
call /v1/tags/{epc} 200 --interface 127.0.0.2 -H "$AUTH" "$B/v1/tags/$EPC"
curl -sS -D "$W/429.h" -o /dev/null -H "$AUTH" "$B/v1/tags/$EPC"
grep -qi '^retry-after: [0-9]' "$W/429.h" || fleet_fail "429 without Retry-After"

# --- Every response against the OpenAPI document.
/usr/bin/python3 "$FLEET_SRC/tests/openapi_responses_check.py" "$OPENAPI" "$MANIFEST" --require-all \
  >"$W/openapi-check.log" 2>&1 || fleet_fail "OpenAPI check: $(cat "$W/openapi-check.log")"
fleet_log "$(tail -n 1 "$W/openapi-check.log")"
fleet_log "PASS: $N HTTP responses checked"
