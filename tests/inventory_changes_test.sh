#!/usr/bin/env bash
# Tag changes end to end, multi-process (docs/inventory.md, "Tag changes"):
#  - a real mapper (its tag map running, so it has its tagfleet/tag_change writer) and an
#    inventory, no robot: `tagfleet query changes` answers an empty list with exit 0, --follow
#    --for ends cleanly, and the mapper's heartbeat counts tag_changes_published 0 (changes
#    detected from robots' reads: fleet_changes_test.sh);
#  - tagfleet-publish-tag-changes standing in for detection: the CLI's lines, --json, --kind,
#    --since, --limit; bad values with their messages and exit codes; --follow printing changes
#    that arrive later (a second writer, as after a mapper restart, re-sending seqs already
#    printed); a replica started last gets the history of the writer still running.
set -euo pipefail
FLEET_NAME=inventory-changes
source "$(dirname "$0")/fleet_lib.sh"
fleet_require_bins tagfleet tagfleet-mapper tagfleet-inventory tagfleet-publish-tag-changes \
  tagfleet-status-probe
fleet_claim_domain
fleet_calibration
W=$FLEET_WORK

query() {  # query PARTITION ARGS...
  local partition=$1
  shift
  "$FLEET_BIN/tagfleet" query --domain "$FLEET_DOMAIN" --partition "$partition" --timeout-s 20 "$@"
}

# --- A real mapper and an inventory: no change yet.
fleet_spawn mapper "$FLEET_BIN/tagfleet-mapper" --data "$W/data" --calibration "$FLEET_CALIBRATION" \
  --domain "$FLEET_DOMAIN" --partition mapped --tag-map-period-s 1 --status-period-s 0.25
MAPPER=$FLEET_LAST_PID
fleet_spawn inv-mapped "$FLEET_BIN/tagfleet-inventory" --domain "$FLEET_DOMAIN" \
  --partition mapped --name inv-mapped --status-period-s 0
"$FLEET_BIN/tagfleet-status-probe" --node mapper --timeout-s 60 --domain "$FLEET_DOMAIN" \
  --partition mapped --until 'tag_changes_published==0' >"$W/mapper-status.txt" ||
  fleet_fail "no mapper heartbeat with tag_changes_published: $(cat "$W/mapper-status.txt")"
grep -q 'tag map covariance scale' "$W/mapper.log" ||
  fleet_fail "the mapper runs no tag map (so no change writer): $(tail -n 5 "$W/mapper.log")"
query mapped changes >"$W/empty.txt" || fleet_fail "query changes failed with a mapper: $(cat "$W/empty.txt")"
[ "$(head -n 1 "$W/empty.txt")" = "0 changes detected since 0 s (map version 0)" ] ||
  fleet_fail "empty changes: $(cat "$W/empty.txt")"
query mapped --json changes --since 10 >"$W/empty.json" || fleet_fail "query --json changes failed"
python3 - "$W/empty.json" <<'PY' || fleet_fail "empty changes document: $(cat "$W/empty.json")"
import json, sys
d = json.load(open(sys.argv[1]))
assert d["status"] == "ok" and d["count"] == 0 and d["results"] == [], d
assert d["query"] == {"kind": "changes", "since_s": 10.0, "limit": 100}, d["query"]
PY
start=$(date +%s.%N)
query mapped changes --follow --for 1 >"$W/follow-empty.txt" || fleet_fail "--follow --for 1 failed"
python3 -c "import sys; sys.exit(0 if $(date +%s.%N) - $start < 15 else 1)" ||
  fleet_fail "--follow --for 1 took too long"
fleet_log "mapper + inventory: no changes, exit 0"
fleet_stop_mapper "$MAPPER" 60

# --- Synthetic changes (tagfleet-publish-tag-changes): seq s detected at 1000 + 10 s s, kinds
# moved, appeared, missing in turn from seq 1, old (s, 1) and new (s, 3).
P=synthetic
fleet_spawn inv-a "$FLEET_BIN/tagfleet-inventory" --domain "$FLEET_DOMAIN" --partition "$P" \
  --name inv-a --status-period-s 0 --map-settle-s 0.2
fleet_spawn changes "$FLEET_BIN/tagfleet-publish-tag-changes" --domain "$FLEET_DOMAIN" \
  --partition "$P" --count 9
fleet_wait_for_log "$W/changes.log" '^published 9$' 20 || fleet_fail "change publisher did not publish"
for _ in $(seq 1 50); do
  query "$P" changes --limit 1000 >"$W/all.txt" 2>/dev/null && grep -q '^9 changes' "$W/all.txt" && break
  sleep 0.2
done
grep -q '^9 changes detected since 0 s (map version 1)$' "$W/all.txt" || fleet_fail "all: $(cat "$W/all.txt")"
# One line per change, in seq order: time, kind, EPC, old and new position ("-" when absent).
python3 - "$W/all.txt" <<'PY' || fleet_fail "change lines: $(cat "$W/all.txt")"
import sys
lines = open(sys.argv[1]).read().splitlines()
assert lines[1].split() == ["detected_s", "change_s", "kind", "epc", "old_x_m", "old_y_m",
                            "new_x_m", "new_y_m", "seq"], lines[1]
rows = [l.split() for l in lines[2:]]
assert len(rows) == 9, rows
for s, r in enumerate(rows, start=1):
    kind = ["moved", "appeared", "missing"][(s - 1) % 3]
    old = ["%.3f" % s, "1.000"] if kind != "appeared" else ["-", "-"]
    new = ["%.3f" % s, "3.000"] if kind != "missing" else ["-", "-"]
    assert r == ["%.3f" % (1000 + 10 * s), "%.3f" % (995 + 10 * s), kind,
                 "E280116060000200000%05X" % s] + old + new + [str(s)], (s, r)
PY
query "$P" --json changes --since 1040 --kind missing,appeared >"$W/filtered.json" ||
  fleet_fail "filtered query failed"
python3 - "$W/filtered.json" <<'PY' || fleet_fail "filtered: $(cat "$W/filtered.json")"
import json, sys
d = json.load(open(sys.argv[1]))
assert [c["seq"] for c in d["results"]] == [5, 6, 8, 9], d
assert d["query"]["change_kind"] == "appeared,missing", d["query"]
assert "new_x_m" not in d["results"][1] and d["results"][1]["old_x_m"] == 6.0, d["results"][1]
PY
query "$P" changes --limit 2 >"$W/limited.txt" || fleet_fail "limited query failed"
grep -q '^9 changes matched; the 2 earliest by seq are returned (limit 2); continue after seq 2$' \
  "$W/limited.txt" || fleet_fail "limit message: $(cat "$W/limited.txt")"

# Bad values: clear messages, exit 1 for a refused query, 2 for bad usage.
expect_refused() {  # expect_refused EXIT WORDS ARGS...
  local want=$1 words=$2 rc=0
  shift 2
  query "$P" "$@" >"$W/bad.out" 2>"$W/bad.err" || rc=$?
  [ "$rc" = "$want" ] || fleet_fail "query $* exited $rc, expected $want: $(cat "$W/bad.err")"
  grep -qF -- "$words" "$W/bad.err" || fleet_fail "query $*: message lacks '$words': $(cat "$W/bad.err")"
}
expect_refused 1 "query: changes: change kind filter 'lost': 'lost' is not a change kind; give one or more of moved, appeared or missing separated by commas" changes --kind lost
expect_refused 1 "query: changes: change kind filter 'moved,': an empty name is not a change kind" changes --kind moved,
expect_refused 1 "query: changes: since -2 s is negative; give a fleet-clock time of 0 s or more" changes --since -2
expect_refused 1 "query: changes: a state filter applies to near and box queries" --state present changes
expect_refused 2 "--for requires --follow" changes --for 2
expect_refused 2 "Could not convert: --since = soon" changes --since soon
expect_refused 1 "result limit 0 is not in 1..10000" --limit 0 changes
fleet_log "CLI: lines, filters, limit and bad values"

# --follow: the answer, then what arrives, until --for; a second writer (a restarted mapper)
# re-sends seqs 8 and 9 with the same content, and adds 10 and 11: printed once each.
(sleep 1.5; "$FLEET_BIN/tagfleet-publish-tag-changes" --domain "$FLEET_DOMAIN" --partition "$P" \
  --count 4 --first-seq 8 --duration-s 4 >"$W/changes-2.log" 2>&1) &
SECOND=$!
query "$P" changes --since 1070 --follow --for 4 >"$W/follow.txt" || fleet_fail "--follow failed"
wait "$SECOND" || true
python3 - "$W/follow.txt" <<'PY' || fleet_fail "--follow: $(cat "$W/follow.txt")"
import sys
lines = open(sys.argv[1]).read().splitlines()
assert lines[0] == "3 changes detected since 1070 s (map version 1)", lines[0]
seqs = [int(l.split()[-1]) for l in lines[2:]]
assert seqs == [7, 8, 9, 10, 11], seqs
PY
query "$P" --json changes --since 1100 --follow --for 1 >"$W/follow.jsonl" || fleet_fail "--follow --json failed"
python3 - "$W/follow.jsonl" <<'PY' || fleet_fail "--follow --json: $(cat "$W/follow.jsonl")"
import json, sys
docs = [json.loads(l) for l in open(sys.argv[1])]
assert [d["seq"] for d in docs] == [10, 11], docs
assert docs[0]["kind"] == "moved" and docs[1]["kind"] == "appeared", docs
PY
fleet_log "--follow: later changes printed once, JSON lines"

# A replica started after everything was written, and after the second writer left: the history
# of the writer still running brings its 9 changes (a writer's history dies with it; a restarted
# mapper publishes its whole log again).
fleet_spawn inv-b "$FLEET_BIN/tagfleet-inventory" --domain "$FLEET_DOMAIN" --partition "$P" \
  --query-partition "$P-b" --name inv-b --status-period-s 0 --map-settle-s 0.2
for _ in $(seq 1 50); do
  query "$P-b" changes --limit 1000 >"$W/late.txt" 2>/dev/null && grep -q '^9 changes' "$W/late.txt" && break
  sleep 0.2
done
grep -q '^9 changes detected since 0 s' "$W/late.txt" || fleet_fail "late replica: $(cat "$W/late.txt")"
query "$P" changes --limit 1000 >"$W/early.txt" || fleet_fail "early replica query failed"
grep -q '^11 changes detected since 0 s' "$W/early.txt" || fleet_fail "early replica: $(cat "$W/early.txt")"
python3 - "$W/early.txt" "$W/late.txt" <<'PY' || fleet_fail "replicas differ: $(diff "$W/early.txt" "$W/late.txt")"
import sys
early, late = (open(p).read().splitlines()[1:] for p in sys.argv[1:])
assert late == early[:10], (early, late)  # the header and seqs 1..9
PY
fleet_log "late replica: the 9 changes of the writer still running, as the early one has them"
fleet_log "passed"
