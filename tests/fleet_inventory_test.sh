#!/usr/bin/env bash
# Mapper, inventory and agents as separate processes over loopback DDS: three agents replay a
# simulated three-robot supermarket (robots start at known docking poses, so the map frame is the
# simulator's and the store plan, layout.csv, applies), the mapper maps the tags while it runs and
# publishes them on tagfleet/tag_map, inventory replicas answer `tagfleet query`. Checks:
#  - the whole map reaches replica A: every tag the mapper mapped, from the mapper's last round;
#  - answers lie within their stated uncertainty of the simulator's truth: at least 90 % of all
#    tags (and of the best-read tags asked one by one with `where`) lie inside their 95 % radius;
#  - replica B, started after the map was complete, receives the whole map and answers exactly
#    as A does;
#  - unknown tags get "not seen", bad queries clear errors, and a query storm from one client
#    does not stop the service answering another;
#  - at SIGTERM the mapper writes tags_estimated.csv with the same tags.
set -euo pipefail
FLEET_NAME=fleet_inventory
source "$(dirname "$0")/fleet_lib.sh"
fleet_require_bins tagfleet tagfleet-mapper tagfleet-agent tagfleet-inventory \
  tagfleet-status-probe tagfleet-query-storm
fleet_claim_domain
fleet_calibration

ds=$FLEET_WORK/supermarket
fleet_dataset "$ds" 1 "${FLEET_LENGTH_M:-80}" supermarket
total_inquiries=$(grep -c '"robot"' "$ds/rfid.jsonl")
mapfile -t start_poses < <(fleet_start_poses "$ds")

query() {  # query REPLICA ARGS...
  local replica=$1
  shift
  "$FLEET_BIN/tagfleet" query --domain "$FLEET_DOMAIN" --partition "$replica" --timeout-s 20 "$@"
}

fleet_spawn inv-a "$FLEET_BIN/tagfleet-inventory" --domain "$FLEET_DOMAIN" --name inv-a \
  --query-partition inv-a --status-period-s 0.5
inv_a=$FLEET_LAST_PID
data=$FLEET_WORK/data
# The store plan is in the simulator's frame, which the start poses make the map frame.
fleet_spawn mapper "$FLEET_BIN/tagfleet-mapper" --data "$data" --calibration "$FLEET_CALIBRATION" \
  --domain "$FLEET_DOMAIN" --tag-map-period-s 1 --status-period-s 0.25 "${start_poses[@]}" \
  --site-plan "$ds/layout.csv"
mapper=$FLEET_LAST_PID
agents=()
for r in r1 r2 r3; do
  fleet_agent "$r" "replay:$ds" "${FLEET_RATE:-40}" 150
  agents+=("$FLEET_LAST_PID")
done
fleet_wait_agents 170 "${agents[@]}"
fleet_log "agents done: $total_inquiries inquiries acknowledged"

# The tag map is complete once a round has taken every inquiry along the final graph version,
# and stays so when no round follows.
status=$FLEET_WORK/mapper-status.txt
fleet_probe mapper 120 "inquiries_applied==$total_inquiries" "tag_map_inquiries==$total_inquiries" \
  >"$status" || { cat "$status"; fleet_fail "the tag map never took every inquiry"; }
stable=0
for _ in $(seq 1 120); do
  fleet_probe mapper 5 >"$status" || fleet_fail "no mapper status"
  version=$(fleet_counter "$status" graph_version)
  if [ "$(fleet_counter "$status" tag_map_version)" = "$version" ]; then
    published=$(fleet_counter "$status" tag_entries_published)
    sleep 3  # three rounds' periods
    fleet_probe mapper 5 >"$status" || fleet_fail "no mapper status"
    if [ "$(fleet_counter "$status" graph_version)" = "$version" ] &&
      [ "$(fleet_counter "$status" tag_entries_published)" = "$published" ]; then
      stable=1
      break
    fi
  fi
  sleep 1
done
[ $stable -eq 1 ] || fleet_fail "the tag map did not settle: $(grep -E '^(graph_version|tag_map)' "$status" | tr '\n' ' ')"
tags=$(fleet_counter "$status" tags_mapped)
fleet_log "mapper: $tags tags mapped from $total_inquiries inquiries at graph v$version"
[ "$tags" -gt 100 ] || fleet_fail "only $tags tags mapped"

fleet_probe inv-a 30 "tags==$tags" >"$FLEET_WORK/inv-a-status.txt" ||
  { cat "$FLEET_WORK/inv-a-status.txt"; fleet_fail "replica A does not hold the whole map"; }
# ...and has taken the last round's entries: its update count stays put for a second.
for _ in $(seq 1 30); do
  updates=$(fleet_counter "$FLEET_WORK/inv-a-status.txt" tag_updates)
  sleep 1
  fleet_probe inv-a 5 >"$FLEET_WORK/inv-a-status.txt" || fleet_fail "no status from replica A"
  [ "$(fleet_counter "$FLEET_WORK/inv-a-status.txt" tag_updates)" = "$updates" ] && break
done
# An entry carries the graph version its round used, and a round that moved no tag publishes
# nothing: the map's version is that of the last round that changed an entry, at most the
# mapper's.
map_version=$(sed -n 's/^detail [0-9]* tags, map version \([0-9]*\)$/\1/p' "$FLEET_WORK/inv-a-status.txt")
[ -n "$map_version" ] && [ "$map_version" -ge 1 ] && [ "$map_version" -le "$version" ] ||
  fleet_fail "replica A's map version '$map_version' (mapper at v$version)"

# Everything, from replica A, against the simulator's truth.
query inv-a --json --limit 10000 box -200 -200 800 800 >"$FLEET_WORK/a-all.json" ||
  fleet_fail "replica A: box over the whole map"
python3 - "$FLEET_WORK/a-all.json" "$ds/tags.csv" "$tags" "$map_version" \
  "$FLEET_WORK/best.txt" <<'PY' || fleet_fail "replica A's map against the truth"
import csv, json, math, sys
r = json.load(open(sys.argv[1]))
truth = {t["epc"]: (float(t["x"]), float(t["y"])) for t in csv.DictReader(open(sys.argv[2]))}
assert r["status"] == "ok" and r["count"] == int(sys.argv[3]), (r["status"], r["count"])
assert r["map_version"] == int(sys.argv[4]), r["map_version"]
errors, inside = [], 0
for e in r["results"]:
    assert e["epc"] in truth, e["epc"]
    tx, ty = truth[e["epc"]]
    d = math.hypot(e["x_m"] - tx, e["y_m"] - ty)
    errors.append(d)
    inside += d <= e["radius95_m"]
share = inside / len(errors)
errors.sort()
print("tags %d: error mean %.2f m, median %.2f m, p90 %.2f m; truth inside the 95 %% radius: %.1f %%"
      % (len(errors), sum(errors) / len(errors), errors[len(errors) // 2],
         errors[int(0.9 * len(errors))], 100 * share))
assert share >= 0.90, share
# The mapper's state of every tag reaches the inventory.
states = {e["state"] for e in r["results"]}
assert states <= {"present", "unplaced"}, states
print("states: %d present, %d unplaced" % tuple(
    sum(e["state"] == s for e in r["results"]) for s in ("present", "unplaced")))
# The ten best-read tags, to ask one by one.
best = sorted(r["results"], key=lambda e: (-e["n_reads"], e["epc"]))[:10]
open(sys.argv[5], "w").write("".join(e["epc"] + "\n" for e in best))
PY
fleet_log "replica A: $(python3 -c 'import json,sys; r=json.load(open(sys.argv[1])); print(r["count"], "tags, map version", r["map_version"])' "$FLEET_WORK/a-all.json")"
# Listing by state: exactly the unplaced tags of the whole listing.
query inv-a --json --limit 10000 --state unplaced box -200 -200 800 800 >"$FLEET_WORK/a-unplaced.json" ||
  fleet_fail "replica A: box --state unplaced"
python3 - "$FLEET_WORK/a-all.json" "$FLEET_WORK/a-unplaced.json" <<'PY' || fleet_fail "state listing"
import json, sys
everything, unplaced = (json.load(open(p)) for p in sys.argv[1:])
want = [e for e in everything["results"] if e["state"] == "unplaced"]
assert unplaced["results"] == want, (len(unplaced["results"]), len(want))
assert unplaced["query"]["state"] == "unplaced", unplaced["query"]
PY

inside=0
while read -r epc; do
  query inv-a --json where "$epc" >"$FLEET_WORK/where.json" || fleet_fail "where $epc"
  python3 - "$FLEET_WORK/where.json" "$ds/tags.csv" <<'PY' && inside=$((inside + 1)) || true
import csv, json, math, sys
(e,) = json.load(open(sys.argv[1]))["results"]
assert e["state"] in ("present", "unplaced"), e
truth = {t["epc"]: (float(t["x"]), float(t["y"])) for t in csv.DictReader(open(sys.argv[2]))}
tx, ty = truth[e["epc"]]
d = math.hypot(e["x_m"] - tx, e["y_m"] - ty)
print("where %s: (%.2f, %.2f), truth (%.2f, %.2f), error %.2f m, 95 %% radius %.2f m, %d reads, last seen %.1f s by %s"
      % (e["epc"], e["x_m"], e["y_m"], tx, ty, d, e["radius95_m"], e["n_reads"], e["last_seen_s"], e["last_robot"]))
sys.exit(0 if d <= e["radius95_m"] else 1)
PY
done <"$FLEET_WORK/best.txt"
fleet_log "where: $inside of 10 best-read tags within their 95 % radius of the truth"
[ "$inside" -ge 9 ] || fleet_fail "only $inside of 10 where answers within their stated uncertainty"

# Replica B starts now, after the map is complete: it gets it from the mapper's writer.
fleet_spawn inv-b "$FLEET_BIN/tagfleet-inventory" --domain "$FLEET_DOMAIN" --name inv-b \
  --query-partition inv-b
fleet_wait_for_log "$FLEET_WORK/inv-b.log" "answering from $tags tags \(map version $map_version\)" 30 ||
  fleet_fail "replica B did not receive the whole map: $(tail -n 3 "$FLEET_WORK/inv-b.log")"
query inv-b --json --limit 10000 box -200 -200 800 800 >"$FLEET_WORK/b-all.json" ||
  fleet_fail "replica B: box over the whole map"
cmp -s "$FLEET_WORK/a-all.json" "$FLEET_WORK/b-all.json" || fleet_fail "replicas A and B differ"
epc=$(head -n 1 "$FLEET_WORK/best.txt")
for q in "where $epc" "near 20 10 5" "box 10 5 30 15"; do
  # shellcheck disable=SC2086
  query inv-a --json $q >"$FLEET_WORK/a.json" || fleet_fail "replica A: $q"
  # shellcheck disable=SC2086
  query inv-b --json $q >"$FLEET_WORK/b.json" || fleet_fail "replica B: $q"
  cmp -s "$FLEET_WORK/a.json" "$FLEET_WORK/b.json" || fleet_fail "replicas answer '$q' differently"
done
fleet_log "replica B (started late): the same $tags tags, the same answers"

# Unknown tags and bad queries.
expect() {  # expect EXIT PATTERN ARGS...
  local want=$1 pattern=$2 rc=0
  shift 2
  query inv-b "$@" >"$FLEET_WORK/q.out" 2>&1 || rc=$?
  [ "$rc" -eq "$want" ] && grep -q -- "$pattern" "$FLEET_WORK/q.out" ||
    fleet_fail "'tagfleet query $*': exit $rc (want $want), $(cat "$FLEET_WORK/q.out")"
  fleet_log "query $*: exit $rc, $(head -n 1 "$FLEET_WORK/q.out")"
}
expect 3 "not seen" where E2801160600002000000FFFF
expect 1 "malformed EPC" where 30F4257B04
expect 1 "radius -2 m is negative" near 1 1 -2
expect 1 "inverted box" box 10 0 5 5
expect 1 "exceeds the limit" box -1e6 -1e6 1e6 1e6

# A storm from one client on replica A; another client is still answered, and quickly.
start=$(date +%s%N)
query inv-a --json where "$epc" >"$FLEET_WORK/quiet.json" || fleet_fail "quiet client before the storm"
fleet_log "before the storm, a query answered in $(( ($(date +%s%N) - start) / 1000000 )) ms (process start included)"
fleet_spawn storm "$FLEET_BIN/tagfleet-query-storm" --domain "$FLEET_DOMAIN" --partition inv-a \
  --duration-s 6 --box -200,-200,800,800
storm=$FLEET_LAST_PID
sleep 1
for i in 1 2 3; do
  start=$(date +%s%N)
  query inv-a --json where "$epc" >"$FLEET_WORK/quiet.json" || fleet_fail "quiet client not answered during the storm"
  python3 - "$FLEET_WORK/quiet.json" "$epc" <<'PY' || fleet_fail "quiet client: wrong answer"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["status"] == "ok" and r["results"][0]["epc"] == sys.argv[2], r
PY
  fleet_log "during the storm, quiet query $i answered in $(( ($(date +%s%N) - start) / 1000000 )) ms (process start included)"
done
rc=0
fleet_wait "$storm" 30 || rc=$?
[ $rc -eq 0 ] || fleet_fail "storm client exited with $rc"
fleet_log "$(tail -n 1 "$FLEET_WORK/storm.log")"
kill -0 "$inv_a" || fleet_fail "replica A died in the storm"

fleet_stop_mapper "$mapper" 120
[ -s "$data/tags_estimated.csv" ] || fleet_fail "no $data/tags_estimated.csv"
rows=$(( $(wc -l <"$data/tags_estimated.csv") - 1 ))
[ "$rows" -eq "$tags" ] || fleet_fail "tags_estimated.csv has $rows tags, the map $tags"
fleet_log "mapper stopped: tags_estimated.csv with $rows tags; PASS"
