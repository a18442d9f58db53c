#!/usr/bin/env bash
# `tagfleet demo --json`: the demo end to end on a short two-robot warehouse (60 m each, unpaced),
# with the inventory step; stdout is exactly one JSON document with the documented keys and
# consistent numbers (exactly once, every inquiry a node, the inventory's answers), while the live
# display goes to stderr.
set -euo pipefail
FLEET_NAME=demo_json
source "$(dirname "$0")/fleet_lib.sh"
fleet_require_bins tagfleet tagfleet-mapper tagfleet-agent tagfleet-inventory
fleet_claim_domain
fleet_calibration

rc=0
"$FLEET_BIN/tagfleet" demo --json --robots 2 --length 60 --rate 0 --seed 3 \
  --calibration "$FLEET_CALIBRATION" --domain "$FLEET_DOMAIN" --timeout-s 120 \
  --out "$FLEET_WORK/demo" > "$FLEET_WORK/demo.json" 2> "$FLEET_WORK/demo.log" || rc=$?
[ "$rc" -eq 0 ] || fleet_fail "demo exited with $rc: $(tail -n 3 "$FLEET_WORK/demo.log")"
grep -q "== summary ==" "$FLEET_WORK/demo.log" || fleet_fail "the human summary is not on stderr"
for log in mapper agent-r1 inventory; do
  grep -q "DDS Security on: identity" "$FLEET_WORK/demo/logs/$log.log" ||
    fleet_fail "the demo's $log did not run secured"
done
python3 - "$FLEET_WORK/demo.json" <<'PY' || fleet_fail "bad JSON document"
import json, sys
doc = json.load(open(sys.argv[1]))  # Fails on anything but one JSON document.
for key in ("scenario", "seed", "robots", "dataset", "exactly_once", "per_robot", "fleet", "run",
            "files", "inventory", "ok"):
    assert key in doc, key
assert doc["ok"] is True and doc["exactly_once"] is True
assert doc["secured"] is True  # the default: every process with its own identity
assert doc["robots"] == 2 and len(doc["per_robot"]) == 2
assert sum(r["nodes"] for r in doc["per_robot"]) == doc["dataset"]["inquiries"]
assert all(r["exactly_once"] and r["missing"] == 0 for r in doc["per_robot"])
assert doc["fleet"]["joint_mean_m"] >= 0 and doc["run"]["stream_s"] > 0
inv = doc["inventory"]
assert inv["asked"] == len(inv["answers"]) > 0 and inv["unknown_epc_not_found"] is True
assert inv["tag_map"]["compared"] > 0 and inv["tag_map"]["aligned"] is True
print(f'{doc["dataset"]["inquiries"]} inquiries, joint error {doc["fleet"]["joint_mean_m"]:.3f} m, '
      f'{inv["inside_95"]} of {inv["asked"]} answers inside their 95 % radius')
PY
fleet_log "$(python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); print("ok:", d["ok"], "frames:", d["run"]["frames"])' "$FLEET_WORK/demo.json")"
fleet_log "PASS"
