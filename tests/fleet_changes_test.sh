#!/usr/bin/env bash
# Inventory changes end to end, multi-process (docs/tag-mapping.md, "Inventory changes"): two
# agents replay a simulated supermarket whose inventory changes while they drive (tags moved to
# other shelves, removed, added: tag_changes.csv), the mapper's running tag map detects changes
# and publishes them on tagfleet/tag_change, and an inventory answers `tagfleet query changes`.
# Checks: changes are reported, each with its kind's positions; most reported moved and missing
# tags did change before they were reported; the listing by state holds the reported missing
# tags; a `--since` later than every change lists none.
set -euo pipefail
FLEET_NAME=fleet_changes
source "$(dirname "$0")/fleet_lib.sh"
fleet_require_bins tagfleet tagfleet-mapper tagfleet-agent tagfleet-inventory tagfleet-status-probe
fleet_claim_domain
fleet_calibration
W=$FLEET_WORK

ds=$W/supermarket
"$FLEET_BIN/tagfleet" simulate --scenario supermarket --seed "${FLEET_SEED:-3}" --robots 2 \
  --length "${FLEET_LENGTH_M:-400}" --moves-per-hour 0.3 --removals-per-hour 0.3 \
  --additions-per-hour 0.1 --out "$ds" >"$W/simulate.log" 2>&1 ||
  fleet_fail "simulate: $(tail -n 5 "$W/simulate.log")"
fleet_log "dataset: $(grep -E 'inquiries|inventory changes' "$W/simulate.log" | tr '\n' ' ')"
total_inquiries=$(grep -c '"robot"' "$ds/rfid.jsonl")
mapfile -t start_poses < <(fleet_start_poses "$ds")

query() {
  "$FLEET_BIN/tagfleet" query --domain "$FLEET_DOMAIN" --partition inv --timeout-s 20 "$@"
}

fleet_spawn inv "$FLEET_BIN/tagfleet-inventory" --domain "$FLEET_DOMAIN" --name inv \
  --query-partition inv --status-period-s 0.5
fleet_spawn mapper "$FLEET_BIN/tagfleet-mapper" --data "$W/data" --calibration "$FLEET_CALIBRATION" \
  --domain "$FLEET_DOMAIN" --tag-map-period-s 1 --status-period-s 0.25 "${start_poses[@]}"
mapper=$FLEET_LAST_PID
agents=()
for r in r1 r2; do
  fleet_agent "$r" "replay:$ds" "${FLEET_RATE:-40}" 150
  agents+=("$FLEET_LAST_PID")
done
fleet_wait_agents 170 "${agents[@]}"
fleet_log "agents done: $total_inquiries inquiries acknowledged"
status=$W/mapper-status.txt
fleet_probe mapper 120 "tag_map_inquiries==$total_inquiries" >"$status" ||
  { cat "$status"; fleet_fail "the tag map never took every inquiry"; }
sleep 3  # the rounds after the last inquiry
fleet_probe mapper 5 >"$status" || fleet_fail "no mapper status"
published=$(fleet_counter "$status" tag_changes_published)
fleet_log "mapper: $published tag changes published"
[ "$published" -ge 1 ] || fleet_fail "no change detected: $(grep -E '^tag' "$status" | tr '\n' ' ')"

for _ in $(seq 1 50); do
  query --json changes --limit 10000 >"$W/changes.json" 2>/dev/null &&
    python3 -c "import json,sys; sys.exit(0 if json.load(open(sys.argv[1]))['count'] >= $published else 1)" \
      "$W/changes.json" && break
  sleep 0.2
done
query changes --limit 10000 >"$W/changes.txt" || fleet_fail "query changes: $(cat "$W/changes.txt")"
fleet_log "tagfleet query changes:"
head -n 12 "$W/changes.txt" | sed 's/^/    /' >&2
python3 - "$W/changes.json" "$ds/tag_changes.csv" "$published" <<'PY' || fleet_fail "changes against the truth"
import csv, json, sys
r = json.load(open(sys.argv[1]))
assert r["status"] == "ok" and r["count"] == int(sys.argv[3]), (r["status"], r["count"], sys.argv[3])
truth = {}
for t in csv.DictReader(open(sys.argv[2])):
    truth.setdefault(t["epc"], []).append(float(t["stamp_s"]))
seqs = [c["seq"] for c in r["results"]]
assert seqs == sorted(seqs) and len(set(seqs)) == len(seqs), seqs
flagged = true_flags = 0
kinds = {}
for c in r["results"]:
    kinds[c["kind"]] = kinds.get(c["kind"], 0) + 1
    assert c["detected_s"] >= c["change_s"], c
    assert ("old_x_m" in c) == (c["kind"] != "appeared"), c
    assert ("new_x_m" in c) == (c["kind"] != "missing"), c
    if c["kind"] in ("moved", "missing"):
        flagged += 1
        true_flags += any(t <= c["detected_s"] for t in truth.get(c["epc"], []))
print("changes: %s; moved or missing %d, of which %d changed before they were reported"
      % (", ".join("%d %s" % (n, k) for k, n in sorted(kinds.items())), flagged, true_flags))
assert flagged == 0 or true_flags >= 0.5 * flagged, (flagged, true_flags)
PY
# Nothing after the last change; the missing tags are listed by state too.
last=$(python3 -c "import json,sys; print(max(c['detected_s'] for c in json.load(open(sys.argv[1]))['results']) + 1)" "$W/changes.json")
query changes --since "$last" >"$W/none.txt" || fleet_fail "query changes --since"
grep -q '^0 changes detected since' "$W/none.txt" || fleet_fail "--since $last: $(head -n 1 "$W/none.txt")"
query --json --limit 10000 --state missing box -500 -500 500 500 >"$W/missing.json" ||
  fleet_fail "query --state missing"
python3 - "$W/missing.json" "$W/changes.json" <<'PY' || fleet_fail "missing listing"
import json, sys
listed = {e["epc"] for e in json.load(open(sys.argv[1]))["results"]}
last = {}
for c in json.load(open(sys.argv[2]))["results"]:
    last[c["epc"]] = c["kind"]
missing = {e for e, k in last.items() if k == "missing"}
assert listed == missing, (sorted(listed ^ missing))
print("listed missing: %d" % len(listed))
PY
fleet_stop_mapper "$mapper" 120
fleet_log "ok"
