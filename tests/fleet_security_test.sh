#!/usr/bin/env bash
# DDS Security (docs/security.md) with the mapper, an inventory service and agents as separate
# processes over loopback, credentials from deploy/security/make-credentials.sh.
#  - Before: without security, a forged Ack{r1, incarnation 5eedf00d, watermark 1e9} from a third
#    participant makes agent r1 exit 0 ("all acknowledged") with most of its messages never
#    stored by the mapper (the attack of issue 18, reproduced so that the secured run has
#    something to be compared with).
#  - Secured, while agent r1 (identity r1) replays to the mapper (identity mapper):
#    - robot r2's genuine credentials cannot create an ack writer (its permissions do not grant
#      it), and r2's certificate with permissions signed by a CA of its own (granting the ack) is
#      refused by every reader: the forged ack reaches nobody;
#    - a participant without credentials gets no heartbeat, and an agent without credentials
#      gets nothing acknowledged and none of its samples reach the mapper;
#    - an identity whose certificate has expired cannot create a participant, and one revoked
#      (with the revocation list of before its revocation) is refused by the mapper;
#    - r1's credentials cannot write in r2's partition (refused at the writer), and samples
#      naming r2 written from r1's own partition are dropped by the mapper and counted as
#      rejected_robot_mismatch; without security the same impersonation is accepted;
#    - agent r1 exits 0 and the mapper has every one of its messages, exactly once.
#  - A tag map from an inventory identity (not granted) is refused at the writer, one from the
#    rogue permissions is ignored by the inventory; the same map from the mapper's identity
#    arrives (so that the inventory would have shown a forged one).
set -euo pipefail
FLEET_NAME=fleet_security
source "$(dirname "$0")/fleet_lib.sh"
fleet_require_bins tagfleet tagfleet-mapper tagfleet-agent tagfleet-inventory \
  tagfleet-status-probe tagfleet-forge-ack tagfleet-publish-tag-map tagfleet-bad-publisher
command -v openssl >/dev/null || { echo "no openssl: skipped"; exit 77; }
fleet_claim_domain
fleet_calibration

ds=$FLEET_WORK/drive
fleet_dataset "$ds" 5 "${FLEET_LENGTH_M:-40}"
read -r r1_inquiries r1_odometry < <(fleet_robot_messages "$ds" r1)
r1_total=$((r1_inquiries + r1_odometry))
fleet_log "robot r1: $r1_inquiries inquiries, $r1_odometry odometry samples"

creds=$FLEET_WORK/credentials
bash "$FLEET_SRC/deploy/security/make-credentials.sh" --out "$creds" --robots r1,r2,r3 \
  --identity gone:operator --expired old:operator --quiet
ids=$creds/identities
# Revoked before any secured participant starts; the copy made before keeps the old list.
revoked=$FLEET_WORK/gone-before-revocation
cp -r "$ids/gone" "$revoked"
bash "$FLEET_SRC/deploy/security/make-credentials.sh" --out "$creds" --robots "" --services "" \
  --revoke gone --quiet
# A rogue CA's permissions for r2's genuine certificate, granting it everything the mapper has.
bash "$FLEET_SRC/deploy/security/make-credentials.sh" --out "$FLEET_WORK/rogue" --robots "" \
  --services r2:mapper --quiet
rogue=$FLEET_WORK/rogue-r2
mkdir -m 0700 "$rogue"
cp "$ids/r2/"{identity_ca.pem,cert.pem,key.pem,crl.pem,dds-security.properties} "$rogue/"
cp "$FLEET_WORK/rogue/identities/r2/"{permissions_ca.pem,governance.p7s,permissions.p7s} "$rogue/"
fleet_log "credentials: $(ls "$ids" | tr '\n' ' ')(gone revoked), and r2 with rogue permissions"

# env_for IDENTITY : ENV_FOR=(env ...) that runs a command with DDS Security as IDENTITY (a name
# under $ids, or a directory; "none": without credentials). env execs the command, so that a
# spawned child's pid is the program's own.
env_for() {
  case $1 in
    none) ENV_FOR=(env -u TAGFLEET_DDS_IDENTITY) ;;
    /*) ENV_FOR=(env "TAGFLEET_DDS_IDENTITY=$1") ;;
    *) ENV_FOR=(env "TAGFLEET_DDS_IDENTITY=$ids/$1") ;;
  esac
}
as() {  # as IDENTITY CMD...
  env_for "$1"
  shift
  "${ENV_FOR[@]}" "$@"
}
spawn_as() {  # spawn_as NAME IDENTITY CMD... (fleet_spawn)
  local name=$1
  env_for "$2"
  shift 2
  fleet_spawn "$name" "${ENV_FOR[@]}" "$@"
}
mapper_cmd=("$FLEET_BIN/tagfleet-mapper" --calibration "$FLEET_CALIBRATION" --domain "$FLEET_DOMAIN"
  --no-tags --status-period-s 0.25)
agent_cmd=("$FLEET_BIN/tagfleet-agent" --source "replay:$ds" --domain "$FLEET_DOMAIN"
  --status-period-s 0.25)
probe() {  # probe IDENTITY NODE TIMEOUT_S CONDITIONS...
  local id=$1 node=$2 timeout=$3
  shift 3
  local args=() c
  for c in "$@"; do args+=(--until "$c"); done
  as "$id" "$FLEET_BIN/tagfleet-status-probe" --node "$node" --timeout-s "$timeout" \
    --domain "$FLEET_DOMAIN" "${args[@]}"
}
impersonate() {  # impersonate IDENTITY LOG [ARGS...] : 3 valid samples of each topic as r2
  local id=$1 log=$2 rc=0
  shift 2
  as "$id" "$FLEET_BIN/tagfleet-bad-publisher" --robot r2 --kinds valid --count 3 \
    --domain "$FLEET_DOMAIN" --wait-readers-s 5 "$@" >"$log" 2>&1 || rc=$?
  echo "$rc"
}
heartbeat_as_r2() {  # heartbeat_as_r2 IDENTITY LOG [ARGS...] : agent-r2's heartbeat; prints the exit code
  local id=$1 log=$2 rc=0
  shift 2
  as "$id" "$FLEET_BIN/tagfleet-bad-publisher" --robot r2 --kinds heartbeat \
    --domain "$FLEET_DOMAIN" --wait-readers-s 5 "$@" >"$log" 2>&1 || rc=$?
  echo "$rc"
}
forge() {  # forge IDENTITY LOG : the forged ack; prints the exit code
  local rc=0
  as "$1" "$FLEET_BIN/tagfleet-forge-ack" --robot r1 --incarnation 5eedf00d --watermark 1000000000 \
    --domain "$FLEET_DOMAIN" --wait-readers-s "${3:-3}" --duration-s 1 >"$2" 2>&1 || rc=$?
  echo "$rc"
}

# Before: no security anywhere.
spawn_as mapper-insecure none "${mapper_cmd[@]}" --data "$FLEET_WORK/data-insecure"
mapper=$FLEET_LAST_PID
# Slow enough that the forged ack lands while it still streams, also on a loaded machine (at 25x
# it once finished first).
spawn_as agent-insecure none "${agent_cmd[@]}" --robot r1 --timeout-s 60 --rate "${FLEET_RATE:-10}"
agent=$FLEET_LAST_PID
probe none agent-r1 30 "acked_seq>=20" >/dev/null || fleet_fail "insecure agent r1: nothing acknowledged"
rc=$(forge none "$FLEET_WORK/forge-insecure.log" 10)
[ "$rc" -eq 0 ] || fleet_fail "insecure forged ack: exit $rc, $(cat "$FLEET_WORK/forge-insecure.log")"
rc=0
fleet_wait "$agent" 60 || rc=$?
probe none mapper 5 >"$FLEET_WORK/insecure-status.txt" || fleet_fail "no insecure mapper status"
stored=$(( $(fleet_counter "$FLEET_WORK/insecure-status.txt" inquiries_applied) +
  $(fleet_counter "$FLEET_WORK/insecure-status.txt" odometry_applied) ))
fleet_log "before (insecure): forged ack accepted; agent exit $rc: $(grep -Eo 'all [0-9]+ message\(s\) acknowledged' "$FLEET_WORK/agent-insecure.log" || true); the mapper stored $stored of $r1_total"
[ "$rc" -eq 0 ] && [ "$stored" -lt "$r1_total" ] ||
  fleet_fail "the insecure run did not show the attack (agent exit $rc, $stored of $r1_total stored)"
# After the agent: a third participant writing as r2 (in r2's partition) is taken for r2.
rc=$(impersonate none "$FLEET_WORK/impersonate-insecure.log")
[ "$rc" -eq 0 ] || fleet_fail "insecure impersonation: exit $rc, $(cat "$FLEET_WORK/impersonate-insecure.log")"
probe none mapper 10 "robots>=2" >"$FLEET_WORK/impersonated-status.txt" ||
  fleet_fail "the insecure mapper did not take r2's samples from a third participant"
fleet_log "before (insecure): a third participant wrote as r2 and the mapper took it (robots $(fleet_counter "$FLEET_WORK/impersonated-status.txt" robots))"
fleet_stop_mapper "$mapper" 60

# Secured.
spawn_as mapper mapper "${mapper_cmd[@]}" --data "$FLEET_WORK/data"
mapper=$FLEET_LAST_PID
spawn_as inventory inventory "$FLEET_BIN/tagfleet-inventory" --domain "$FLEET_DOMAIN" \
  --name inv --status-period-s 0.25
fleet_wait_for_log "$FLEET_WORK/mapper.log" "DDS Security on: identity" 30 ||
  fleet_fail "the mapper did not start secured"
# Slower than the insecure run: the attacks below must find it still running.
spawn_as agent-r1 r1 "${agent_cmd[@]}" --robot r1 --timeout-s 60 --rate "${FLEET_SECURED_RATE:-12}"
agent=$FLEET_LAST_PID
probe operator agent-r1 30 "acked_seq>=20" >/dev/null || fleet_fail "secured agent r1: nothing acknowledged"
fleet_log "secured: agent r1's heartbeat (from its own partition) is read by the operator"

rc=$(forge r2 "$FLEET_WORK/forge-r2.log")
[ "$rc" -eq 3 ] && grep -q "Not Allowed By Security" "$FLEET_WORK/forge-r2.log" ||
  fleet_fail "r2's forged ack: exit $rc (want 3, refused), $(cat "$FLEET_WORK/forge-r2.log")"
fleet_log "r2's credentials: $(grep -o 'forge-ack: FAILED.*' "$FLEET_WORK/forge-r2.log")"
rc=$(forge "$rogue" "$FLEET_WORK/forge-rogue.log")
[ "$rc" -eq 4 ] || fleet_fail "the rogue-permissions forged ack: exit $rc (want 4, no reader), $(cat "$FLEET_WORK/forge-rogue.log")"
fleet_log "r2 with rogue permissions: $(tail -n 1 "$FLEET_WORK/forge-rogue.log")"
rc=$(forge none "$FLEET_WORK/forge-none.log")
[ "$rc" -eq 4 ] || fleet_fail "the uncredentialed forged ack: exit $rc (want 4), $(cat "$FLEET_WORK/forge-none.log")"
kill -0 "$agent" 2>/dev/null || fleet_fail "agent r1 finished before the forged acks (FLEET_SECURED_RATE lower)"
# r1 writing as r2: in r2's partition it gets no writer; from its own, the mapper drops it.
rc=$(impersonate r1 "$FLEET_WORK/impersonate-r2-partition.log")
[ "$rc" -eq 3 ] && grep -q "Not Allowed By Security" "$FLEET_WORK/impersonate-r2-partition.log" ||
  fleet_fail "r1's credentials in r2's partition: exit $rc (want 3), $(cat "$FLEET_WORK/impersonate-r2-partition.log")"
fleet_log "r1's credentials writing in r2's partition: $(grep -o 'dds_create_writer[^)]*): Not Allowed By Security' "$FLEET_WORK/impersonate-r2-partition.log" | head -n 1)"
rc=$(impersonate r1 "$FLEET_WORK/impersonate-r1-partition.log" --bind-to r1)
[ "$rc" -eq 0 ] || fleet_fail "r1 writing r2's samples from its own partition: exit $rc, $(cat "$FLEET_WORK/impersonate-r1-partition.log")"
probe operator mapper 10 "rejected_robot_mismatch==6" >"$FLEET_WORK/mismatch-status.txt" ||
  fleet_fail "the mapper did not refuse r1's samples naming r2: $(grep -E '^rejected_robot_mismatch ' "$FLEET_WORK/mismatch-status.txt")"
fleet_log "r1's credentials writing samples that name r2 from its own partition: the mapper refused and counted them (rejected_robot_mismatch $(fleet_counter "$FLEET_WORK/mismatch-status.txt" rejected_robot_mismatch))"
# r1 writing the heartbeat of r2's agent: no writer in r2's partition; from its own, a status
# reader drops it. The probe would exit at the first heartbeat of agent-r2 it takes, so once it
# has logged the drop and still runs, it took none.
spawn_as probe-agent-r2 operator "$FLEET_BIN/tagfleet-status-probe" --node agent-r2 \
  --timeout-s 60 --domain "$FLEET_DOMAIN"
probe_r2=$FLEET_LAST_PID
probe_log=$FLEET_WORK/probe-agent-r2.log
rc=$(heartbeat_as_r2 r1 "$FLEET_WORK/heartbeat-r2-partition.log")
[ "$rc" -eq 3 ] && grep -q "Not Allowed By Security" "$FLEET_WORK/heartbeat-r2-partition.log" ||
  fleet_fail "r1's credentials writing a heartbeat in r2's partition: exit $rc (want 3), $(cat "$FLEET_WORK/heartbeat-r2-partition.log")"
fleet_log "r1's credentials writing a heartbeat in r2's partition: $(grep -o 'dds_create_writer[^)]*): Not Allowed By Security' "$FLEET_WORK/heartbeat-r2-partition.log" | head -n 1)"
rc=$(heartbeat_as_r2 r1 "$FLEET_WORK/heartbeat-r1-partition.log" --bind-to r1)
[ "$rc" -eq 0 ] || fleet_fail "r1 writing agent-r2's heartbeat from its own partition: exit $rc, $(cat "$FLEET_WORK/heartbeat-r1-partition.log")"
drop="robot_mismatch \(agent 'agent-r2' from a writer in partition\(s\) \[/robot/r1\]"
fleet_wait_for_log "$probe_log" "$drop" 10 && kill -0 "$probe_r2" 2>/dev/null ||
  fleet_fail "the heartbeat of r2's agent from r1's partition was not dropped: $(cat "$probe_log")"
{ kill "$probe_r2" && wait "$probe_r2"; } 2>/dev/null || true
fleet_log "r1's credentials writing agent-r2's heartbeat from r1's own partition: no agent-r2 seen; the status reader logged $(grep -o "robot_mismatch (agent 'agent-r2' from a writer in partition(s) \[[^]]*\]" "$probe_log" | head -n 1)"
# After the forged acks: an agent without credentials would be a reader of the uncredentialed one.
spawn_as agent-r2-none none "${agent_cmd[@]}" --robot r2 --timeout-s 5 --rate "${FLEET_RATE:-25}"
agent_none=$FLEET_LAST_PID

rc=0
probe none mapper 3 >"$FLEET_WORK/probe-none.txt" 2>&1 || rc=$?
[ "$rc" -eq 1 ] && grep -q "no heartbeat" "$FLEET_WORK/probe-none.txt" ||
  fleet_fail "a participant without credentials read the mapper's status: $(cat "$FLEET_WORK/probe-none.txt")"
rc=0
probe old mapper 3 >"$FLEET_WORK/probe-expired.txt" 2>&1 || rc=$?
[ "$rc" -eq 1 ] && grep -q "certificate has expired" "$FLEET_WORK/probe-expired.txt" ||
  fleet_fail "the expired identity: exit $rc, $(cat "$FLEET_WORK/probe-expired.txt")"
fleet_log "expired certificate: $(grep -o 'Certificate not valid[^(]*' "$FLEET_WORK/probe-expired.txt" | head -n 1)"
rc=0
probe "$revoked" mapper 3 >"$FLEET_WORK/probe-revoked.txt" 2>&1 || rc=$?
[ "$rc" -eq 1 ] && grep -q "no heartbeat" "$FLEET_WORK/probe-revoked.txt" ||
  fleet_fail "the revoked identity read the mapper's status: exit $rc, $(cat "$FLEET_WORK/probe-revoked.txt")"
grep -q "certificate revoked; subject: /CN=gone" "$FLEET_WORK/mapper.log" ||
  fleet_fail "the mapper did not log the revoked certificate"
fleet_log "revoked certificate (with the list from before its revocation): no heartbeat; mapper: $(grep -o 'certificate revoked[^(]*' "$FLEET_WORK/mapper.log" | head -n 1)"

rc=0
fleet_wait "$agent" 60 || rc=$?
[ "$rc" -eq 0 ] || fleet_fail "secured agent r1 exited with $rc"
grep -qi "5eedf00d" "$FLEET_WORK/agent-r1.log" && fleet_fail "agent r1 saw the forged incarnation"
rc=0
fleet_wait "$agent_none" 30 || rc=$?
[ "$rc" -eq 1 ] || fleet_fail "the agent without credentials exited with $rc (want 1: nothing acknowledged)"
probe operator mapper 10 "inquiries_applied==$r1_inquiries" "odometry_applied==$r1_odometry" "robots==1" \
  >"$FLEET_WORK/status.txt" || { cat "$FLEET_WORK/status.txt"; fleet_fail "the mapper does not have r1's messages exactly"; }
for c in inquiries_received odometry_received; do
  n=$(fleet_counter "$FLEET_WORK/status.txt" $c)
  want=$r1_inquiries
  [ $c = odometry_received ] && want=$r1_odometry
  [ "$n" -eq "$want" ] || fleet_fail "the mapper received $n ($c), r1 sent $want: samples from elsewhere"
done
fleet_log "secured: agent r1 $(grep -Eo 'all [0-9]+ message\(s\) acknowledged' "$FLEET_WORK/agent-r1.log"); the mapper stored $r1_inquiries + $r1_odometry, nothing from r2"

# Tag maps.
map=$FLEET_WORK/tags.csv
printf 'epc,x,y,cov_xx,cov_xy,cov_yy,n_reads,last_seen\n' >"$map"
for i in 1 2 3; do printf '30F4257B040000000000000%d,%d,1,0.1,0,0.1,5,10\n' "$i" "$i" >>"$map"; done
rc=0
as inventory "$FLEET_BIN/tagfleet-publish-tag-map" --csv "$map" --domain "$FLEET_DOMAIN" \
  --duration-s 1 >"$FLEET_WORK/map-inventory.log" 2>&1 || rc=$?
[ "$rc" -eq 1 ] && grep -q "Not Allowed By Security" "$FLEET_WORK/map-inventory.log" ||
  fleet_fail "a tag map from the inventory's identity: exit $rc, $(cat "$FLEET_WORK/map-inventory.log")"
spawn_as map-rogue "$rogue" "$FLEET_BIN/tagfleet-publish-tag-map" --csv "$map" \
  --domain "$FLEET_DOMAIN" --duration-s 30
fleet_wait_for_log "$FLEET_WORK/map-rogue.log" "published 3" 10 || fleet_fail "the rogue map was not written"
sleep 3
probe operator inv 5 "tags==0" >"$FLEET_WORK/inv-status.txt" ||
  fleet_fail "the inventory took the rogue tag map: $(grep -E '^(tags|detail) ' "$FLEET_WORK/inv-status.txt")"
spawn_as map-mapper mapper "$FLEET_BIN/tagfleet-publish-tag-map" --csv "$map" \
  --domain "$FLEET_DOMAIN" --duration-s 30
probe operator inv 15 "tags==3" >"$FLEET_WORK/inv-status.txt" ||
  fleet_fail "the inventory did not take the mapper's tag map"
fleet_log "tag map: refused at the inventory identity's writer, ignored from rogue permissions, taken from the mapper's identity"
fleet_stop_mapper "$mapper" 60
fleet_log "PASS"
