#!/usr/bin/env bash
# The live map page (docs/live-map.md) in headless Chromium, driven through chromedriver's
# WebDriver API by tests/live_map_browser.py: a mapper with --http-listen, an inventory and three
# agents replaying a small simulated supermarket (known docking poses, so layout.csv is the
# site plan). Checks, on the page's own model and canvas:
#  - a robot's pose moves between two snapshots while the agents stream;
#  - once the map has settled, the page holds as many tags (the same EPCs) as the mapper's
#    /v1/live/tags reports and as the inventory answers, and the robots and loop closures of
#    /v1/live/state;
#  - the pixels at isolated tags' positions (world -> canvas by the page's transform) carry the
#    colour of the tag's state;
#  - an EPC typed into the search field centres the view on that tag and rings it.
# Leaves a screenshot in the build folder (live_map_browser_test.png). Skipped (77) without
# chromium and chromium-driver.
set -euo pipefail
FLEET_NAME=live_map_browser
source "$(dirname "$0")/fleet_lib.sh"
for exe in "${TAGFLEET_CHROMIUM:-/usr/bin/chromium}" "${TAGFLEET_CHROMEDRIVER:-/usr/bin/chromedriver}"; do
  if [ ! -x "$exe" ]; then
    echo "[$FLEET_NAME] $exe is missing: skipped (deploy/install-deps.sh --test installs chromium and chromium-driver)"
    exit 77
  fi
done
fleet_require_bins tagfleet tagfleet-mapper tagfleet-agent tagfleet-inventory tagfleet-status-probe
fleet_claim_domain
fleet_calibration

ds=$FLEET_WORK/supermarket
fleet_dataset "$ds" 3 "${FLEET_LENGTH_M:-40}" supermarket
total_inquiries=$(grep -c '"robot"' "$ds/rfid.jsonl")
mapfile -t start_poses < <(fleet_start_poses "$ds")

fleet_spawn inventory "$FLEET_BIN/tagfleet-inventory" --domain "$FLEET_DOMAIN" --name live-inv \
  --query-partition live-inv
port_file=$FLEET_WORK/http.port
fleet_spawn mapper "$FLEET_BIN/tagfleet-mapper" --data "$FLEET_WORK/data" \
  --calibration "$FLEET_CALIBRATION" --domain "$FLEET_DOMAIN" --tag-map-period-s 1 \
  --status-period-s 0.25 "${start_poses[@]}" --site-plan "$ds/layout.csv" \
  --http-listen 127.0.0.1:0 --http-port-file "$port_file"
for _ in $(seq 1 100); do [ -s "$port_file" ] && break; sleep 0.1; done
[ -s "$port_file" ] || fleet_fail "the mapper wrote no $port_file"
url="http://127.0.0.1:$(cat "$port_file")/"
fleet_log "live map at $url"

ready=$FLEET_WORK/browser-ready
settled=$FLEET_WORK/settled
screenshot=$FLEET_WORK/live_map.png
fleet_spawn browser python3 "$FLEET_SRC/tests/live_map_browser.py" check --url "$url" \
  --ready "$ready" --settled "$settled" --screenshot "$screenshot"
browser=$FLEET_LAST_PID
# The robots start once the page is open, so that it sees them drive.
for _ in $(seq 1 600); do
  [ -e "$ready" ] && break
  kill -0 "$browser" 2>/dev/null || break
  sleep 0.1
done
[ -e "$ready" ] || { cat "$FLEET_WORK/browser.log"; fleet_fail "the browser did not open the page"; }
fleet_log "page open"
agents=()
for r in r1 r2 r3; do
  fleet_agent "$r" "replay:$ds" "${FLEET_RATE:-8}" 120
  agents+=("$FLEET_LAST_PID")
done
fleet_wait_agents 130 "${agents[@]}"
fleet_log "agents done: $total_inquiries inquiries acknowledged"
kill -0 "$browser" 2>/dev/null || { cat "$FLEET_WORK/browser.log"; fleet_fail "the browser check ended early"; }

# Settled: a tag map round took every inquiry along the final graph version, and nothing
# changes for two rounds' periods.
status=$FLEET_WORK/mapper-status.txt
fleet_probe mapper 60 "inquiries_applied==$total_inquiries" "tag_map_inquiries==$total_inquiries" \
  >"$status" || { cat "$status"; fleet_fail "the tag map never took every inquiry"; }
stable=0
for _ in $(seq 1 60); do
  fleet_probe mapper 5 >"$status" || fleet_fail "no mapper status"
  version=$(fleet_counter "$status" graph_version)
  if [ "$(fleet_counter "$status" tag_map_version)" = "$version" ]; then
    published=$(fleet_counter "$status" tag_entries_published)
    sleep 2
    fleet_probe mapper 5 >"$status" || fleet_fail "no mapper status"
    if [ "$(fleet_counter "$status" graph_version)" = "$version" ] &&
      [ "$(fleet_counter "$status" tag_entries_published)" = "$published" ]; then
      stable=1
      break
    fi
  fi
  sleep 0.5
done
[ $stable -eq 1 ] || fleet_fail "the tag map did not settle"
tags=$(fleet_counter "$status" tags_mapped)
fleet_log "mapper: $tags tags at graph v$version"
[ "$tags" -gt 50 ] || fleet_fail "only $tags tags mapped"
fleet_probe live-inv 30 "tags==$tags" >"$FLEET_WORK/inv-status.txt" ||
  { cat "$FLEET_WORK/inv-status.txt"; fleet_fail "the inventory does not hold the whole map"; }
"$FLEET_BIN/tagfleet" query --domain "$FLEET_DOMAIN" --partition live-inv --timeout-s 20 --json \
  --limit 10000 box -200 -200 800 800 >"$FLEET_WORK/inventory-all.json" || fleet_fail "inventory box query"
python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["count"])' \
  "$FLEET_WORK/inventory-all.json" >"$settled.partial"
mv "$settled.partial" "$settled"
fleet_log "inventory answers $(cat "$settled") tags; the page is checked against them"

rc=0
fleet_wait "$browser" 60 || rc=$?
sed 's/^/  /' "$FLEET_WORK/browser.log"
[ $rc -eq 0 ] || fleet_fail "browser check failed (exit $rc)"
cp "$screenshot" "$FLEET_BIN/../live_map_browser_test.png"
fleet_log "screenshot $(cd "$FLEET_BIN/.." && pwd)/live_map_browser_test.png; PASS"
