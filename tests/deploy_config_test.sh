#!/usr/bin/env bash
# The deployment files as written: the systemd units pass `systemd-analyze verify` with their
# binaries at the build's paths, and every option of each unit's ExecStart is one the program it
# starts lists in its --help. The compose files parse, their commands' options exist, their
# credential volumes are mounted by whom they belong to, and the container scripts run on the
# host: the credentials step issues per-robot identities, two agent "containers" claim r1 and r2
# and each runs as its robot's uid with its robot's identity only, and the insecure override
# warns (docs/deploy.md, "What CI checks without Docker").
set -euo pipefail

FLEET_NAME=deploy_config
source "$(dirname "$0")/fleet_lib.sh"
fleet_require_bins tagfleet-mapper tagfleet-inventory tagfleet-agent
src=${TAGFLEET_SOURCE_DIR:?}

if ! command -v systemd-analyze >/dev/null; then
  echo "systemd-analyze not installed: skipping the unit checks" >&2
  exit 77
fi
units=$FLEET_WORK/units
mkdir -p "$units"
for f in "$src"/deploy/systemd/*.service; do
  sed "s#/opt/tagfleet/bin#$FLEET_BIN#g" "$f" >"$units/$(basename "$f")"
done
# A template unit is verified through an instance.
cp "$units/tagfleet-agent@.service" "$units/tagfleet-agent@r1.service"
systemd-analyze verify "$units/tagfleet-mapper.service" "$units/tagfleet-inventory.service" \
  "$units/tagfleet-agent@r1.service" >"$FLEET_WORK/verify.log" 2>&1 ||
  fleet_fail "systemd-analyze verify: $(cat "$FLEET_WORK/verify.log")"
fleet_log "systemd-analyze verify: 3 units ok"

for f in "$src"/deploy/systemd/*.service; do
  line=$(sed -n 's/^ExecStart=//p' "$f")
  prog=$FLEET_BIN/$(basename "${line%% *}")
  "$prog" --help >"$FLEET_WORK/help.txt" 2>&1 || fleet_fail "$prog --help failed"
  for opt in $(grep -oE -- '--[a-z0-9-]+' <<<"$line"); do
    grep -qE -- "(^|[ ,])$opt([ =,]|$)" "$FLEET_WORK/help.txt" ||
      fleet_fail "$(basename "$f"): $(basename "$prog") has no option $opt"
  done
done
fleet_log "every ExecStart option exists"

# The compose files: they parse; every command's options are the program's; the credential
# volumes are mounted only where they belong; the insecure override switches every DDS service.
# Writes the commands to check and, as shell assignments, the paths the host runs below use.
python3 - "$src/deploy/docker-compose.yml" "$src/deploy/docker-compose.insecure.yml" \
  "$src/deploy/Dockerfile" "$src" >"$FLEET_WORK/compose-commands.txt" 3>"$FLEET_WORK/compose.vars" <<'PY' ||
import os, shlex, sys, yaml
base_file, insecure_file, dockerfile, src = sys.argv[1:5]
doc = yaml.safe_load(open(base_file))
over = yaml.safe_load(open(insecure_file))
vars_out = os.fdopen(3, "w")
problems = []
def check(ok, what):
    if not ok:
        problems.append(what)
services = doc["services"]
def mounts(svc):  # {volume: (target, read_only)} of a service's named volumes
    out = {}
    for m in svc.get("volumes") or []:
        parts = m.split(":")
        out[parts[0]] = (parts[1], len(parts) > 2 and "ro" in parts[2].split(","))
    return out
def entry(svc):
    return os.path.basename((svc.get("entrypoint") or [""])[0])
# The programs run by each service, for the --help checks below.
for name, svc in services.items():
    cmd = list(svc.get("command") or [])
    if entry(svc) == "agent-entrypoint.sh":
        cmd = ["tagfleet-agent"] + cmd  # the entrypoint runs the agent with these arguments
    elif entry(svc) == "provision-credentials.sh":
        cmd = ["provision-credentials.sh"] + cmd
    if not cmd or cmd[0] == "bash":
        cmd = [" ".join(cmd)]
    print(name + "\t" + "\t".join(cmd))
# Every /opt/tagfleet/... path the compose file names is in the image (a COPY of the runtime
# stage) and in the source tree.
copies = []
for line in open(dockerfile).read().split("FROM ")[-1].splitlines():
    words = line.split()
    if words[:1] == ["COPY"] and not words[1].startswith("--from"):
        copies.append((words[1:-1], words[-1]))
def in_image(path):
    rel = os.path.relpath(path, "/opt/tagfleet")
    return os.path.exists(os.path.join(src, rel)) and any(
        dest.rstrip("/") == path or (path.startswith(dest.rstrip("/") + "/") and
            any(rel.startswith(s.rstrip("/")) for s in srcs)) for srcs, dest in copies)
for name, svc in services.items():
    for p in svc.get("entrypoint") or []:
        check(in_image(p), f"{name}: entrypoint {p} is not copied into the image")
# make-credentials.sh reads the topics from ../../transport/topics.h next to it.
check(in_image("/opt/tagfleet/deploy/security/make-credentials.sh") and
      in_image("/opt/tagfleet/transport/topics.h"),
      "the image lacks make-credentials.sh or the transport/topics.h it reads")
# Credentials: the provisioning service and who mounts which volume.
prov = [n for n, s in services.items() if entry(s) == "provision-credentials.sh"]
check(len(prov) == 1, f"one credentials service expected, found {prov}")
prov = prov[0]
pm = mounts(services[prov])
check(services[prov].get("user") == "root", f"{prov} must run as root (it chowns robots' keys)")
check(services[prov].get("restart") == "no", f"{prov} is one-shot")
ca_volume = [v for v, (t, _) in pm.items() if t == "/srv/tagfleet/pki"]
check(len(ca_volume) == 1, f"{prov} mounts no volume at TAGFLEET_PKI_DIR's default /srv/tagfleet/pki")
creds = "/srv/tagfleet/credentials"  # TAGFLEET_CREDENTIALS_DIR's default, credentials-lib.sh
robot_volume = [v for v, (t, _) in pm.items() if t == creds + "/robots"]
check(len(robot_volume) == 1, f"{prov} mounts no volume at {creds}/robots")
dds = {}  # DDS services: name -> the identity volume it mounts
for name, svc in services.items():
    if name == prov:
        continue
    m = mounts(svc)
    env = svc.get("environment") or {}
    for v in ca_volume:
        check(v not in m, f"{name} mounts the fleet CA's volume {v}")
    check("TAGFLEET_INSECURE" not in env, f"{name}: TAGFLEET_INSECURE in the secured compose file")
    ident = env.get("TAGFLEET_DDS_IDENTITY")
    if entry(svc) == "agent-entrypoint.sh":
        check(svc.get("user") == "root", f"{name}: the agent entrypoint must start as root to drop to the robot's uid")
        check(ident is None, f"{name}: TAGFLEET_DDS_IDENTITY is the entrypoint's to set")
        rv = robot_volume[0] if robot_volume else None
        check(m.get(rv) == (creds + "/robots", True), f"{name}: {rv} not mounted read-only at {creds}/robots")
        dds[name] = rv
    elif ident is not None:
        check(entry(svc) == "service-entrypoint.sh", f"{name}: a DDS identity without service-entrypoint.sh")
        own = [v for v, (t, ro) in m.items() if t == ident]
        check(len(own) == 1 and m[own[0]][1], f"{name}: {ident} is not a read-only volume")
        check(own and pm.get(own[0], ("",))[0] == ident, f"{name}: {prov} does not fill {ident}")
        check(os.path.dirname(ident) == creds, f"{name}: identity {ident} not under {creds}")
        dds[name] = own[0] if own else None
    else:
        check(not svc.get("entrypoint"), f"{name}: unknown entrypoint")
        continue
    dep = (svc.get("depends_on") or {})
    check(isinstance(dep, dict) and dep.get(prov, {}).get("condition") == "service_completed_successfully",
          f"{name} does not wait for {prov} to complete")
check(set(dds) >= {"mapper", "inventory", "agent"}, f"DDS services with identities: {sorted(dds)}")
for name, vol in dds.items():  # an identity volume belongs to its service (and the provisioning)
    users = [n for n, s in services.items() if vol in mounts(s)]
    check(sorted(users) == sorted([name, prov]), f"volume {vol} is mounted by {users}")
# The insecure override: every DDS service and the provisioning get TAGFLEET_INSECURE=1.
for name in list(dds) + [prov]:
    env = ((over.get("services") or {}).get(name) or {}).get("environment") or {}
    check(str(env.get("TAGFLEET_INSECURE")) == "1", f"insecure override: {name} not TAGFLEET_INSECURE=1")
check(set((over.get("services") or {})) <= set(services), "insecure override names unknown services")
env = doc["x-tagfleet"]["environment"]
for k, v in {"compose_max_robots": env["TAGFLEET_MAX_ROBOTS"], "compose_creds": creds,
             "compose_pki": "/srv/tagfleet/pki",
             "compose_mapper_identity": services["mapper"]["environment"]["TAGFLEET_DDS_IDENTITY"],
             "compose_operator_identity": services["operator"]["environment"]["TAGFLEET_DDS_IDENTITY"]
             }.items():
    print(f"{k}={shlex.quote(str(v))}", file=vars_out)
vars_out.close()
if problems:
    print("\n".join(problems), file=sys.stderr)
    sys.exit(1)
PY
  fleet_fail "docker-compose files: see the problems above"
# shellcheck disable=SC1091
source "$FLEET_WORK/compose.vars"
while IFS=$'\t' read -r service prog rest; do
  case "$prog" in
    tagfleet-*) ;;
    tagfleet)  # a CLI subcommand: check its own --help
      sub=${rest%%$'\t'*}
      "$FLEET_BIN/tagfleet" "$sub" --help >"$FLEET_WORK/help.txt" 2>&1 ||
        fleet_fail "compose $service: tagfleet $sub --help failed"
      for opt in $(tr '\t' '\n' <<<"$rest" | grep -E -- '^--'); do
        grep -qE -- "(^|[ ,])$opt([ =,]|$)" "$FLEET_WORK/help.txt" ||
          fleet_fail "compose $service: tagfleet $sub has no option $opt"
      done
      continue ;;
    *.sh)  # a container script of deploy/docker
      bash "$src/deploy/docker/$prog" --help >"$FLEET_WORK/help.txt" 2>&1 ||
        fleet_fail "compose $service: $prog --help failed"
      for opt in $(tr '\t' '\n' <<<"$rest" | grep -E -- '^--'); do
        grep -qE -- "(^|[ ,])$opt([ =,]|$)" "$FLEET_WORK/help.txt" ||
          fleet_fail "compose $service: $prog has no option $opt"
      done
      continue ;;
    *)  # A shell step: check the tagfleet commands it runs.
      for sub in $(grep -oE 'tagfleet [a-z-]+' <<<"$prog" | awk '{print $2}' | sort -u); do
        "$FLEET_BIN/tagfleet" "$sub" --help >"$FLEET_WORK/help.txt" 2>&1 ||
          fleet_fail "compose $service: tagfleet $sub --help failed"
        for opt in $(grep -oE "tagfleet $sub [^&;]*" <<<"$prog" | grep -oE -- '--[a-z0-9-]+'); do
          grep -qE -- "(^|[ ,])$opt([ =,]|$)" "$FLEET_WORK/help.txt" ||
            fleet_fail "compose $service: tagfleet $sub has no option $opt"
        done
      done
      continue ;;
  esac
  "$FLEET_BIN/$prog" --help >"$FLEET_WORK/help.txt" 2>&1 || fleet_fail "compose $service: $prog --help failed"
  for opt in $(tr '\t' '\n' <<<"$rest" | grep -E -- '^--'); do
    grep -qE -- "(^|[ ,])$opt([ =,]|$)" "$FLEET_WORK/help.txt" ||
      fleet_fail "compose $service: $prog has no option $opt"
  done
done <"$FLEET_WORK/compose-commands.txt"
fleet_log "compose: $(cut -f1 "$FLEET_WORK/compose-commands.txt" | tr '\n' ' ')parse, every option exists; credential volumes: the CA only in the credentials service, each identity volume only in its service, robots' read-only in the agents; the insecure override covers every DDS service"

# Compose's own schema check of both files and their merge (no daemon needed): docker-compose
# 1.29 (Debian's package, deploy/install-deps.sh --test) or the compose plugin.
if command -v docker-compose >/dev/null; then
  compose=(docker-compose)
elif docker compose version >/dev/null 2>&1; then
  compose=(docker compose)
else
  compose=()
fi
if [ ${#compose[@]} -gt 0 ]; then
  for files in "-f $src/deploy/docker-compose.yml" \
    "-f $src/deploy/docker-compose.yml -f $src/deploy/docker-compose.insecure.yml"; do
    # shellcheck disable=SC2086  # word splitting of $files wanted
    "${compose[@]}" $files config -q >"$FLEET_WORK/compose-config.log" 2>&1 ||
      fleet_fail "${compose[*]} $files config: $(cat "$FLEET_WORK/compose-config.log")"
  done
  fleet_log "${compose[*]} config: the compose file and the insecure override are valid"
else
  fleet_log "no docker-compose or compose plugin: compose's own schema check not run"
fi

# The container scripts on the host. They give keys to per-robot uids and drop to them: root only.
if [ "$(id -u)" != 0 ]; then
  echo "not root: skipping the credentials and entrypoint runs (they chown and setpriv)" >&2
  exit 77
fi
command -v openssl >/dev/null || fleet_fail "openssl is needed for the credentials"
# The container paths, under $root; the robots' uids must be able to reach what they run.
root=$FLEET_WORK/root
chmod 0711 "$FLEET_WORK"
mkdir -m 0755 "$root" "$root/srv" "$root/srv/tagfleet"  # in the image: the mount points
mkdir -m 1777 "$FLEET_WORK/out"
uid_base=20000
service_uid=20100  # the image's tagfleet user stands in for the services' user
max=3              # the compose file says $compose_max_robots; three keep the test short
export TAGFLEET_PKI_DIR=$root$compose_pki TAGFLEET_CREDENTIALS_DIR=$root$compose_creds \
  TAGFLEET_MAX_ROBOTS=$max TAGFLEET_ROBOT_UID_BASE=$uid_base \
  TAGFLEET_SERVICE_OWNER=$service_uid:$service_uid
creds=$TAGFLEET_CREDENTIALS_DIR
provision=$src/deploy/docker/provision-credentials.sh
serial() { openssl x509 -in "$1/cert.pem" -noout -serial; }
mode_of() { stat -c '%u %a' "$1"; }

# The credentials step: the CA apart, one identity per robot id and service, each owned by its uid.
"$provision" >"$FLEET_WORK/provision.log" 2>&1 || fleet_fail "provisioning: $(cat "$FLEET_WORK/provision.log")"
for ((i = 1; i <= max; i++)); do
  d=$creds/robots/r$i
  [ "$(mode_of "$d")" = "$((uid_base + i)) 700" ] || fleet_fail "r$i's directory is $(mode_of "$d")"
  [ "$(mode_of "$d/key.pem")" = "$((uid_base + i)) 600" ] || fleet_fail "r$i's key is $(mode_of "$d/key.pem")"
  openssl x509 -in "$d/cert.pem" -noout -subject -nameopt RFC2253 | grep -q "CN=r$i\(,\|$\)" ||
    fleet_fail "r$i's certificate is not r$i's"
  openssl verify -CAfile "$d/identity_ca.pem" "$d/cert.pem" >/dev/null || fleet_fail "r$i's certificate does not verify"
done
[ ! -e "$creds/robots/r$((max + 1))" ] || fleet_fail "a robot beyond TAGFLEET_MAX_ROBOTS was issued"
for s in mapper inventory operator; do
  [ "$(mode_of "$creds/$s/key.pem")" = "$service_uid 600" ] || fleet_fail "$s's key is $(mode_of "$creds/$s/key.pem")"
done
[ -z "$(find "$creds" -name 'ca.key')" ] || fleet_fail "the CA key is among the installed credentials"
[ -s "$TAGFLEET_PKI_DIR/ca/ca.key" ] || fleet_fail "no CA key in the CA volume"
[ "$creds/mapper" = "$root$compose_mapper_identity" ] || fleet_fail "the mapper's identity path differs from the compose file's"
before_r1=$(serial "$creds/robots/r1")
"$provision" >"$FLEET_WORK/provision2.log" 2>&1 || fleet_fail "provisioning again: $(cat "$FLEET_WORK/provision2.log")"
grep -q "every identity already issued" "$FLEET_WORK/provision2.log" &&
  [ "$(serial "$creds/robots/r1")" = "$before_r1" ] || fleet_fail "a second run re-issued identities"
# Rotation and revocation of one robot each: nothing else changes.
old_r2=$(serial "$creds/robots/r2")
old_r3=$(serial "$creds/robots/r3")
"$provision" --rotate r2 --revoke r3 >"$FLEET_WORK/provision3.log" 2>&1 ||
  fleet_fail "rotate/revoke: $(cat "$FLEET_WORK/provision3.log")"
[ "$(serial "$creds/robots/r2")" != "$old_r2" ] && [ "$(serial "$creds/robots/r3")" != "$old_r3" ] &&
  [ "$(serial "$creds/robots/r1")" = "$before_r1" ] || fleet_fail "rotation changed the wrong identities"
revoked=$(openssl crl -in "$creds/robots/r1/crl.pem" -noout -text | sed -n 's/.*Serial Number: *//p')
[ "$revoked" = "${old_r3#serial=}" ] || fleet_fail "the CRL lists '$revoked', expected r3's old ${old_r3#serial=}"
[ "$(mode_of "$creds/robots/r3/key.pem")" = "$((uid_base + 3)) 600" ] || fleet_fail "r3's new key is $(mode_of "$creds/robots/r3/key.pem")"
"$provision" --rotate r9 >/dev/null 2>&1 && fleet_fail "--rotate of an unknown id succeeded"
fleet_log "credentials: r1..r$max (uids $((uid_base + 1))..$((uid_base + max)), 0700/0600) and 3 services, the CA key only in the CA volume; a rerun issues nothing; --rotate r2 and --revoke r3 change those two, the CRL lists r3's old certificate"

# The agent entrypoint with a stand-in agent that reports its uid, its robot, its identity and
# which robots' keys it can read: replicas claim distinct robot ids and each gets its own only;
# a restarted container gets its own id back; each robot's state folder is keyed by its id.
stub=$FLEET_WORK/stub-agent
cat >"$stub" <<'SH'
#!/usr/bin/env bash
readable=""
for d in "$TAGFLEET_CREDENTIALS_DIR"/robots/*/; do
  cat "$d/key.pem" >/dev/null 2>&1 && readable+="$(basename "$d"),"
done
[ "$XDG_STATE_HOME" = "$TAGFLEET_ROBOT_STATE_DIR" ] && touch "$XDG_STATE_HOME/written" || exit 3
echo "$(id -u) $TAGFLEET_ROBOT $TAGFLEET_ROBOT_STATE_DIR ${TAGFLEET_DDS_IDENTITY:--} ${readable:--} $*" >"$STUB_OUT"
exec sleep 30
SH
chmod 0755 "$stub"
entry=$src/deploy/docker/agent-entrypoint.sh
run_replica() {  # run_replica NAME: one "container" (NAME stands for its id), in the background
  STUB_OUT=$FLEET_WORK/out/$1.out TAGFLEET_AGENT_BIN=$stub TAGFLEET_CLAIMS_DIR=$FLEET_WORK/claims \
    TAGFLEET_ROBOTS_DIR=$FLEET_WORK/robots TAGFLEET_CONTAINER_ID=$1 \
    "$entry" --source sim:warehouse:1 >"$FLEET_WORK/$1.log" 2>&1 &
  FLEET_LAST_PID=$!
  FLEET_PIDS+=("$FLEET_LAST_PID")
}
wait_out() { for _ in $(seq 50); do [ -s "$FLEET_WORK/out/$1.out" ] && return 0; sleep 0.1; done; fleet_fail "replica $1 did not start: $(cat "$FLEET_WORK/$1.log")"; }
run_replica a; pid_a=$FLEET_LAST_PID; wait_out a
run_replica b; pid_b=$FLEET_LAST_PID; wait_out b
read -r uid_a id_a state_a ident_a keys_a args_a <"$FLEET_WORK/out/a.out"
read -r uid_b id_b _ ident_b keys_b _ <"$FLEET_WORK/out/b.out"
[ "$id_a" = r1 ] && [ "$id_b" = r2 ] || fleet_fail "replicas claimed $id_a and $id_b, expected r1 and r2"
[ "$uid_a" = $((uid_base + 1)) ] && [ "$uid_b" = $((uid_base + 2)) ] ||
  fleet_fail "r1 ran as uid $uid_a, r2 as $uid_b: not their robots' uids"
[ "$ident_a" = "$creds/robots/r1" ] && [ "$ident_b" = "$creds/robots/r2" ] ||
  fleet_fail "TAGFLEET_DDS_IDENTITY of r1 is $ident_a, of r2 $ident_b"
[ "$keys_a" = "r1," ] && [ "$keys_b" = "r2," ] ||
  fleet_fail "keys readable by r1's agent: $keys_a, by r2's: $keys_b (each its own only)"
[ "$state_a" = "$FLEET_WORK/robots/r1" ] && [ "$(mode_of "$state_a/written" | cut -d' ' -f1)" = $((uid_base + 1)) ] ||
  fleet_fail "r1's state folder (its XDG_STATE_HOME) is $state_a, not written by r1's uid"
[[ $args_a == "--robot r1 --source sim:warehouse:1" ]] || fleet_fail "agent arguments: $args_a"
grep -q "robot r1: DDS identity $creds/robots/r1, uid $((uid_base + 1))" "$FLEET_WORK/a.log" ||
  fleet_fail "r1's entrypoint did not log its identity: $(cat "$FLEET_WORK/a.log")"
kill "$pid_a"; wait "$pid_a" 2>/dev/null || true
rm -f "$FLEET_WORK/out/a.out"
run_replica c; pid_c=$FLEET_LAST_PID; wait_out c   # a new container while a is down
run_replica a; pid_a=$FLEET_LAST_PID; wait_out a   # a restarts
read -r _ id_c _ ident_c keys_c _ <"$FLEET_WORK/out/c.out"
read -r _ id_a2 _ ident_a2 _ _ <"$FLEET_WORK/out/a.out"
[ "$id_c" = r3 ] && [ "$ident_c" = "$creds/robots/r3" ] && [ "$keys_c" = "r3," ] ||
  fleet_fail "a new replica took $id_c ($ident_c, keys $keys_c), expected the unowned r3"
[ "$id_a2" = r1 ] && [ "$ident_a2" = "$creds/robots/r1" ] || fleet_fail "the restarted replica came back as $id_a2 ($ident_a2), not r1"
run_replica d; pid_d=$FLEET_LAST_PID
wait "$pid_d" && fleet_fail "a fourth replica started with only $max ids"
kill "$pid_a" "$pid_b" "$pid_c" 2>/dev/null || true
wait "$pid_a" "$pid_b" "$pid_c" 2>/dev/null || true
fleet_log "agent entrypoint: replicas r1, r2, r3 each as its robot's uid with its own identity, able to read its own key only; a restarted replica keeps r1; a fourth finds no id"

# Fail closed: no identity for the claimed id, or a key others can read, and the agent does not
# start (rather than run insecure).
rm -rf "$FLEET_WORK/claims"
mv "$creds/robots/r1" "$creds/robots/r1.away"
run_replica e; pid_e=$FLEET_LAST_PID
rc=0; wait "$pid_e" || rc=$?
[ $rc = 2 ] && grep -q "not running insecure" "$FLEET_WORK/e.log" && [ ! -e "$FLEET_WORK/out/e.out" ] ||
  fleet_fail "an agent without its identity: exit $rc, $(cat "$FLEET_WORK/e.log")"
mv "$creds/robots/r1.away" "$creds/robots/r1"
chmod 0640 "$creds/robots/r1/key.pem"
rm -rf "$FLEET_WORK/claims"
run_replica f; pid_f=$FLEET_LAST_PID
rc=0; wait "$pid_f" || rc=$?
[ $rc = 2 ] && grep -q "key.pem is uid $((uid_base + 1)) mode 640" "$FLEET_WORK/f.log" ||
  fleet_fail "an agent with a key of mode 0640: exit $rc, $(cat "$FLEET_WORK/f.log")"
chmod 0600 "$creds/robots/r1/key.pem"
fleet_log "agent entrypoint: no identity, or a key of mode 0640, and it exits 2 without running the agent"

# The services' entrypoint, as the services' user, with the real CLI: secured with the operator's
# identity (Cyclone loads it), refused without one.
fleet_claim_domain
service_entry=$src/deploy/docker/service-entrypoint.sh
as_service() { setpriv "--reuid=$service_uid" "--regid=$service_uid" --clear-groups "$@"; }
as_service env TAGFLEET_DDS_IDENTITY="$root$compose_operator_identity" "$service_entry" \
  "$FLEET_BIN/tagfleet" status --wait-s 0.2 --domain "$FLEET_DOMAIN" >"$FLEET_WORK/operator.log" 2>&1 || true
grep -q "DDS Security on: identity $creds/operator" "$FLEET_WORK/operator.log" ||
  fleet_fail "tagfleet status through service-entrypoint.sh did not run secured: $(cat "$FLEET_WORK/operator.log")"
rc=0
as_service env -u TAGFLEET_DDS_IDENTITY "$service_entry" "$FLEET_BIN/tagfleet" status --wait-s 0.2 \
  --domain "$FLEET_DOMAIN" >"$FLEET_WORK/noident.log" 2>&1 || rc=$?
[ $rc = 2 ] && grep -q "TAGFLEET_DDS_IDENTITY is not set; not running insecure" "$FLEET_WORK/noident.log" ||
  fleet_fail "a service without TAGFLEET_DDS_IDENTITY: exit $rc, $(cat "$FLEET_WORK/noident.log")"
rc=0
env TAGFLEET_DDS_IDENTITY="$creds/mapper" "$service_entry" "$FLEET_BIN/tagfleet" status --wait-s 0.2 \
  --domain "$FLEET_DOMAIN" >"$FLEET_WORK/wronguser.log" 2>&1 || rc=$?
[ $rc = 2 ] && grep -q "not uid 0 mode 600" "$FLEET_WORK/wronguser.log" ||
  fleet_fail "a service of another user than its key's: exit $rc, $(cat "$FLEET_WORK/wronguser.log")"
fleet_log "service entrypoint: tagfleet status with the operator's identity runs secured; without an identity, or as another user than its key's, exit 2"

# The insecure override's environment (TAGFLEET_INSECURE=1, checked above for every service):
# each script warns, nothing is issued, no identity reaches a program.
export TAGFLEET_INSECURE=1
"$provision" >"$FLEET_WORK/insecure-provision.log" 2>&1 || fleet_fail "insecure provisioning failed"
grep -q "WARNING: INSECURE" "$FLEET_WORK/insecure-provision.log" ||
  fleet_fail "insecure provisioning did not warn: $(cat "$FLEET_WORK/insecure-provision.log")"
rm -rf "$FLEET_WORK/claims"
run_replica g; pid_g=$FLEET_LAST_PID; wait_out g
read -r _ id_g _ ident_g _ _ <"$FLEET_WORK/out/g.out"
[ "$id_g" = r1 ] && [ "$ident_g" = - ] && grep -q "WARNING: INSECURE" "$FLEET_WORK/g.log" ||
  fleet_fail "insecure agent: robot $id_g, identity $ident_g, log $(cat "$FLEET_WORK/g.log")"
kill "$pid_g"; wait "$pid_g" 2>/dev/null || true
as_service env TAGFLEET_DDS_IDENTITY="$creds/operator" "$service_entry" "$FLEET_BIN/tagfleet" status \
  --wait-s 0.2 --domain "$FLEET_DOMAIN" >"$FLEET_WORK/insecure-operator.log" 2>&1 || true
grep -q "WARNING: INSECURE" "$FLEET_WORK/insecure-operator.log" &&
  grep -q "DDS Security is off" "$FLEET_WORK/insecure-operator.log" ||
  fleet_fail "insecure service: $(cat "$FLEET_WORK/insecure-operator.log")"
unset TAGFLEET_INSECURE
fleet_log "insecure variant: the credentials step, the agent and tagfleet status each print the INSECURE banner, no identity is used, and the participant logs that DDS Security is off"
fleet_log "PASS"
