#!/usr/bin/env bash
# Inventory service, multi-process: a stand-in for the mapper publishes a tag map CSV on
# tagfleet/tag_map; replica A starts before, replica B after the map was published (it gets the
# map from the writer's transient-local history only). `tagfleet query` asks each replica in
# its own query partition; every answer must be the same from both and match the CSV; bad
# queries must fail with clear messages, unknown tags with "not seen" (exit 3).
set -euo pipefail

BIN="${TAGFLEET_BIN_DIR:?TAGFLEET_BIN_DIR must name the bin directory of a build}"
: "${CYCLONEDDS_URI:?CYCLONEDDS_URI must name the loopback configuration}"
WORK=$(mktemp -d)
PART="inventory-test-$$"
PIDS=()
cleanup() {
  for pid in "${PIDS[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${PIDS[@]}"; do wait "$pid" 2>/dev/null || true; done
  [ -n "${KEEP_WORK:-}" ] || rm -rf "$WORK"  # KEEP_WORK=1 keeps the files for a look
}
trap cleanup EXIT
# A signal (or a closed output pipe) ends the script through exit, so the EXIT trap stops the
# children too.
trap 'exit 1' INT TERM HUP PIPE

fail() {
  echo "FAIL: $*" >&2
  for f in "$WORK"/*.log; do
    [ -f "$f" ] && { echo "--- $f" >&2; tail -20 "$f" >&2; }
  done
  exit 1
}

# 400 tags on 10 shelves, 40 per shelf every 0.5 m; covariance grows along the shelf.
python3 - "$WORK/tags.csv" <<'EOF'
import sys
with open(sys.argv[1], "w") as f:
    f.write("epc,x,y,cov_xx,cov_xy,cov_yy,n_reads,last_seen,robot\n")
    for i in range(400):
        shelf, k = divmod(i, 40)
        f.write("E28011606000020000%06X,%.3f,%.3f,%.5f,%.5f,%.5f,%d,%.2f,r%d\n" % (
            i, 0.5 * k, 2.0 * shelf, 0.01 + 0.001 * k, 0.002, 0.02, 1 + i % 12,
            1000.0 + i, 1 + i % 3))
EOF

query() {  # query PARTITION ARGS...: JSON on stdout, exit status kept
  local part=$1
  shift
  "$BIN/tagfleet" query --partition "$part" --timeout-s 10 "$@"
}

"$BIN/tagfleet-inventory" --partition "$PART" --query-partition "$PART-a" --name inv-a \
  --status-period-s 0.5 >"$WORK/inv-a.log" 2>&1 &
PIDS+=($!)

"$BIN/tagfleet-publish-tag-map" --csv "$WORK/tags.csv" --partition "$PART" --map-version 3 \
  >"$WORK/publisher.log" 2>&1 &
PIDS+=($!)
for _ in $(seq 1 200); do
  grep -q '^published 400$' "$WORK/publisher.log" && break
  sleep 0.05
done
grep -q '^published 400$' "$WORK/publisher.log" || fail "publisher did not publish the map"

# Replica A answers once the map is in (the client retries while it is still unavailable).
EPC_LAST=E2801160600002000000018F
query "$PART-a" --json where "$EPC_LAST" >"$WORK/a-first.json" || fail "replica A did not answer"

# Replica B starts only now.
"$BIN/tagfleet-inventory" --partition "$PART" --query-partition "$PART-b" --name inv-b \
  >"$WORK/inv-b.log" 2>&1 &
PIDS+=($!)

# Where is EPC X: the CSV's entry, with its 95 % radius sqrt(5.991 λmax).
query "$PART-b" --json where "$EPC_LAST" >"$WORK/b-where.json" || fail "replica B where failed"
python3 - "$WORK/b-where.json" <<'EOF' || fail "where answer does not match the CSV"
import json, math, sys
r = json.load(open(sys.argv[1]))
assert r["status"] == "ok", r
(e,) = r["results"]
assert e["epc"] == "E2801160600002000000018F", e
# Row 399: shelf 9, k 39.
assert e["x_m"] == 19.5 and e["y_m"] == 18.0, e
assert e["n_reads"] == 1 + 399 % 12 and e["last_robot"] == "r1", e
assert e["last_seen_s"] == 1399.0, e
# The CSV has no state column: every tag is present.
assert e["state"] == "present", e
xx, xy, yy = e["cov_xx_m2"], e["cov_xy_m2"], e["cov_yy_m2"]
assert (xx, xy, yy) == (0.049, 0.002, 0.02), e
lam = 0.5 * (xx + yy) + math.hypot(0.5 * (xx - yy), xy)
assert abs(e["radius95_m"] - math.sqrt(5.991464547107979 * lam)) < 1e-12, e
assert r["map_version"] == 3, r
EOF

# The late replica holds the whole map: it says so when it starts answering.
grep -q "inventory inv-b: answering from 400 tags (map version 3)" "$WORK/inv-b.log" ||
  fail "replica B did not receive the whole map"

# Both replicas give the same answers.
QUERIES=(
  "where E28011606000020000000000"
  "where e2801160600002000000018f"
  "near 10 9 1.2"
  "near 0 0 3 --limit 4"
  "near 19.5 18 0"
  "near 500 500 10"
  "box 2 2 6 6.5"
  "box -1 -1 100 100"
  "box 0 0 19.5 18 --limit 1000"
)
for q in "${QUERIES[@]}"; do
  # shellcheck disable=SC2086
  query "$PART-a" --json $q >"$WORK/a.json" || fail "replica A: query $q"
  # shellcheck disable=SC2086
  query "$PART-b" --json $q >"$WORK/b.json" || fail "replica B: query $q"
  cmp -s "$WORK/a.json" "$WORK/b.json" || {
    diff "$WORK/a.json" "$WORK/b.json" >&2 || true
    fail "replicas answer '$q' differently"
  }
done
python3 - "$WORK/a.json" <<'EOF' || fail "box over the whole map"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["status"] == "ok" and r["count"] == 400, (r["status"], r.get("count"))
d = [(e["distance_m"], e["epc"]) for e in r["results"]]
assert d == sorted(d), "not ordered by distance then EPC"
EOF
query "$PART-b" --json box -1 -1 100 100 >"$WORK/limited.json"
python3 - "$WORK/limited.json" <<'EOF' || fail "default limit"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["count"] == 100 and "400 tags matched" in r["message"], r["message"]
EOF

# Human-readable output.
query "$PART-b" where "$EPC_LAST" >"$WORK/human.txt" || fail "human where"
grep -q "position     x 19.500 m, y 18.000 m" "$WORK/human.txt" || fail "human where: $(cat "$WORK/human.txt")"
grep -q "last seen    1399.000 s by robot r1" "$WORK/human.txt" || fail "human where: last seen"
grep -q "^  state        present$" "$WORK/human.txt" || fail "human where: state"
query "$PART-b" near 0 0 0.6 >"$WORK/human-near.txt" || fail "human near"
grep -q "^2 tags within 0.6 m of (0, 0), nearest first (map version 3)" "$WORK/human-near.txt" ||
  fail "human near: $(cat "$WORK/human-near.txt")"

# Bad queries: exit 1 and a message that says what is wrong. Those the transport would drop are
# caught by the client, the rest by the service; either way the words are the same.
expect_error() {  # expect_error EXIT PATTERN ARGS...
  local want=$1 pattern=$2
  shift 2
  local rc=0
  query "$PART-b" "$@" >"$WORK/err.out" 2>"$WORK/err.txt" || rc=$?
  [ "$rc" -eq "$want" ] || fail "'$*' exited $rc, not $want: $(cat "$WORK/err.txt")"
  grep -q -- "$pattern" "$WORK/err.txt" "$WORK/err.out" ||
    fail "'$*': no '$pattern' in: $(cat "$WORK/err.txt" "$WORK/err.out")"
  echo "ok: tagfleet query $* -> exit $rc: $(cat "$WORK/err.txt" "$WORK/err.out" | head -1)"
}
expect_error 1 "malformed EPC 'XYZ': expected 24 hexadecimal digits, got 3 characters" where XYZ
expect_error 1 "character 1 ('G') is not a hexadecimal digit" where G2801160600002000000018F
expect_error 1 "near: radius -1 m is negative" near 1 1 -1
expect_error 1 "box: inverted box, x0 5 > x1 1" box 5 0 1 1
expect_error 1 "box: area 4e+12 m² exceeds the limit of 1e+06 m²" box -1e6 -1e6 1e6 1e6
expect_error 1 "near: radius 5000 m exceeds the limit of 1000 m" near 0 0 5000
expect_error 1 "result limit 0 is not in 1..10000" near 0 0 1 --limit 0
expect_error 3 "tag E2801160600002000000FFFF: not seen" where E2801160600002000000FFFF
expect_error 3 '"status": "not_found"' --json where E2801160600002000000FFFF
expect_error 2 "Y1" box 1 2 3
rc=0
"$BIN/tagfleet" query --partition "$PART-nobody" --timeout-s 0.5 where "$EPC_LAST" \
  2>"$WORK/err.txt" || rc=$?
[ "$rc" -eq 1 ] && grep -q "no inventory service found" "$WORK/err.txt" ||
  fail "no service: exit $rc, $(cat "$WORK/err.txt")"

# Both replicas are still up and answered every query.
for pid in "${PIDS[@]}"; do kill -0 "$pid" || fail "process $pid died"; done
kill -TERM "${PIDS[0]}"
wait "${PIDS[0]}" || fail "replica A did not stop cleanly"
grep -q "inventory inv-a: stopped (SIGTERM); 400 tags" "$WORK/inv-a.log" || fail "replica A summary"
echo "inventory replicas test passed"
