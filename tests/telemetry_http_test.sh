#!/usr/bin/env bash
# The nodes' HTTP telemetry (docs/metrics.md): a mapper and an agent with --http-listen on port 0
# (bound ports read from --http-port-file), replaying a small simulated warehouse. Checks:
#  - /healthz answers 200 with the node's state, /readyz 200 once RUNNING;
#  - the mapper's /metrics parses as counters, gauges and histograms named after the heartbeat
#    table, and its inquiry counter grows while the agent streams;
#  - the agent's /metrics carries its outbox counters;
#  - `tagfleet status` lists both nodes RUNNING with a rate, also as JSON;
#  - a bad --http-listen is a usage error (exit 2).
set -euo pipefail
FLEET_NAME=telemetry_http
source "$(dirname "$0")/fleet_lib.sh"
fleet_require_bins tagfleet tagfleet-mapper tagfleet-agent
command -v curl >/dev/null || fleet_fail "curl is missing (deploy/install-deps.sh installs it)"

rc=0
"$FLEET_BIN/tagfleet-mapper" --data "$FLEET_WORK/unused" --http-listen nohost >/dev/null 2>&1 || rc=$?
[ $rc -eq 2 ] || fleet_fail "tagfleet-mapper --http-listen nohost exited $rc, not 2"
rc=0
"$FLEET_BIN/tagfleet-agent" --robot r1 --source sim:warehouse --http-port-file x >/dev/null 2>&1 || rc=$?
[ $rc -eq 2 ] || fleet_fail "tagfleet-agent --http-port-file without --http-listen exited $rc, not 2"

fleet_claim_domain
fleet_calibration
ds=$FLEET_WORK/warehouse
fleet_dataset "$ds" 1 60

# wait_port FILE : the port a node wrote once listening.
wait_port() {
  local end=$(( $(date +%s) + 60 ))
  until [ -s "$1" ]; do
    [ "$(date +%s)" -lt "$end" ] || fleet_fail "no port in $1 within 60 s"
    sleep 0.1
  done
  cat "$1"
}
# get PORT PATH : the body; fails on a connection error. HTTP status in $FLEET_WORK/last.status.
get() {
  curl -sS -o "$FLEET_WORK/last.body" -w '%{http_code}' "http://127.0.0.1:$1$2" \
    >"$FLEET_WORK/last.status" || fleet_fail "curl http://127.0.0.1:$1$2 failed"
  cat "$FLEET_WORK/last.body"
}
status_of() { cat "$FLEET_WORK/last.status"; }
# wait_ready PORT : /readyz answers 200 within 60 s.
wait_ready() {
  local end=$(( $(date +%s) + 60 ))
  until [ "$(get "$1" /readyz >/dev/null; status_of)" = 200 ]; do
    [ "$(date +%s)" -lt "$end" ] || fleet_fail "/readyz on $1 not 200 within 60 s: $(cat "$FLEET_WORK/last.body")"
    sleep 0.2
  done
}
# sample PORT NAME : the value of NAME{node=...} on /metrics, or nothing.
sample() {
  get "$1" /metrics | awk -v n="$2" 'index($0, n "{") == 1 { print $2; exit }'
}

fleet_mapper mapper "$FLEET_WORK/data" --http-listen 127.0.0.1:0 \
  --http-port-file "$FLEET_WORK/mapper.port"
mport=$(wait_port "$FLEET_WORK/mapper.port")
fleet_log "mapper HTTP on port $mport"
grep -q "http: listening on 127.0.0.1:$mport" "$FLEET_WORK/mapper.log" ||
  fleet_fail "the mapper's log does not name its bound port"
health=$(get "$mport" /healthz)
[ "$(status_of)" = 200 ] || fleet_fail "mapper /healthz: $(status_of) $health"
grep -Eq '"state":"(STARTING|RUNNING)"' <<<"$health" || fleet_fail "mapper /healthz: $health"
grep -q '"node":"mapper"' <<<"$health" || fleet_fail "mapper /healthz: $health"
wait_ready "$mport"
fleet_log "mapper ready: $(cat "$FLEET_WORK/last.body")"
# The container image's HEALTHCHECK script agrees (deploy/docker/healthcheck.sh, bash /dev/tcp).
TAGFLEET_HTTP_PORT=$mport bash "$TAGFLEET_SOURCE_DIR/deploy/docker/healthcheck.sh" ||
  fleet_fail "deploy/docker/healthcheck.sh calls a RUNNING mapper unhealthy"
fleet_log "deploy/docker/healthcheck.sh: healthy"

# Slow enough (about 15 s of stream) to see the inquiry counter grow between two scrapes.
fleet_agent r1 "replay:$ds" 4 120 --linger-s 60 --http-listen 127.0.0.1:0 \
  --http-port-file "$FLEET_WORK/agent.port"
agent=$FLEET_LAST_PID
aport=$(wait_port "$FLEET_WORK/agent.port")
fleet_log "agent HTTP on port $aport"
wait_ready "$aport"
grep -q '"state":"RUNNING"' "$FLEET_WORK/last.body" || fleet_fail "agent /readyz: $(cat "$FLEET_WORK/last.body")"

end=$(( $(date +%s) + 30 ))
v1=0
until [ "${v1:-0}" -gt 0 ]; do
  [ "$(date +%s)" -lt "$end" ] || fleet_fail "tagfleet_inquiries_received stayed 0"
  sleep 0.5
  v1=$(sample "$mport" tagfleet_inquiries_received)
done
sleep 2.5
v2=$(sample "$mport" tagfleet_inquiries_received)
fleet_log "tagfleet_inquiries_received: $v1, 2.5 s later $v2"
[ "$v2" -gt "$v1" ] || fleet_fail "the inquiry counter did not grow ($v1 -> $v2)"

metrics=$(get "$mport" /metrics)
[ "$(status_of)" = 200 ] || fleet_fail "mapper /metrics: $(status_of)"
echo "$metrics" >"$FLEET_WORK/mapper-metrics.txt"
for line in '# TYPE tagfleet_inquiries_received counter' '# TYPE tagfleet_inquiries_applied counter' \
  '# TYPE tagfleet_held_now gauge' '# TYPE tagfleet_nodes gauge' '# TYPE tagfleet_acks_published counter' \
  '# TYPE tagfleet_rejected_bad_id counter' '# TYPE tagfleet_store_inquiries gauge' \
  '# TYPE tagfleet_detection_seconds histogram' '# TYPE tagfleet_optimizer_round_seconds histogram' \
  'tagfleet_node_state{node="mapper",state="RUNNING"} 1' \
  'tagfleet_detection_seconds_bucket{node="mapper",le="+Inf"} '; do
  grep -qF -- "$line" <<<"$metrics" || fleet_fail "mapper /metrics lacks '$line' (in $FLEET_WORK/mapper-metrics.txt)"
done
# Every line is a comment or NAME{LABELS} VALUE.
bad=$(grep -Ev '^(# (HELP|TYPE) [a-z_]+ .+|[a-z_]+\{[^}]*\} [-+0-9.eEInfNa]+)$' <<<"$metrics" || true)
[ -z "$bad" ] || fleet_fail "mapper /metrics lines out of format: $bad"
[ "$(sample "$mport" tagfleet_detection_seconds_count)" -gt 0 ] || fleet_fail "no detection timed"

# The whole trajectory on request (docs/mapper.md, "Trajectories over HTTP"): one robot in the
# map frame with poses in increasing stamps; an unknown robot is 404.
traj=$(get "$mport" /v1/trajectories/r1)
[ "$(status_of)" = 200 ] || fleet_fail "mapper /v1/trajectories/r1: $(status_of) $traj"
python3 - "$FLEET_WORK/last.body" <<'PY' || fleet_fail "bad /v1/trajectories/r1 document"
import json, sys
doc = json.load(open(sys.argv[1]))
stamps = [p[0] for p in doc["poses"]]
assert doc["robot"] == "r1" and stamps and stamps == sorted(set(stamps)), doc.get("robot")
assert doc["latest"]["t"] >= stamps[-1]
print(f'/v1/trajectories/r1: {len(stamps)} poses, graph v{doc["graph_version"]}')
PY
get "$mport" /v1/trajectories/r9 >/dev/null
[ "$(status_of)" = 404 ] || fleet_fail "mapper /v1/trajectories/r9: $(status_of), expected 404"

agent_metrics=$(get "$aport" /metrics)
for line in '# TYPE tagfleet_first_sends counter' '# TYPE tagfleet_acked_seq gauge' \
  'tagfleet_connected{node="agent-r1"} 1'; do
  grep -qF -- "$line" <<<"$agent_metrics" || fleet_fail "agent /metrics lacks '$line'"
done

"$FLEET_BIN/tagfleet" status --domain "$FLEET_DOMAIN" --wait-s 3 >"$FLEET_WORK/status.txt" ||
  fleet_fail "tagfleet status failed: $(cat "$FLEET_WORK/status.txt")"
cat "$FLEET_WORK/status.txt"
grep -Eq '^mapper +mapper +RUNNING +[0-9.]+ +[0-9.]+ inquiries/s +[0-9]+ ' "$FLEET_WORK/status.txt" ||
  fleet_fail "tagfleet status: no RUNNING mapper with a rate"
grep -Eq '^agent +agent-r1 +RUNNING +[0-9.]+ +[0-9.]+ messages/s +[0-9]+ ' "$FLEET_WORK/status.txt" ||
  fleet_fail "tagfleet status: no RUNNING agent-r1 with a rate"
"$FLEET_BIN/tagfleet" status --domain "$FLEET_DOMAIN" --wait-s 2 --json >"$FLEET_WORK/status.json" ||
  fleet_fail "tagfleet status --json failed"
[ "$(grep -c '"state": "RUNNING"' "$FLEET_WORK/status.json")" -eq 2 ] ||
  fleet_fail "tagfleet status --json: $(cat "$FLEET_WORK/status.json")"

kill -TERM "$agent"
fleet_wait "$agent" 30 || true
fleet_stop_mapper "$FLEET_MAPPER_PID" 120
fleet_log "PASS"
