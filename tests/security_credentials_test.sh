#!/usr/bin/env bash
# deploy/security/make-credentials.sh without DDS: every identity's certificate verifies against
# the fleet CA (the expired one does not), every permissions document and the governance verify
# as signed by it, the roles grant what docs/security.md says, the topics are those of
# transport/topics.h, keys are 0600 and directories 0700, and usage errors exit 2.
set -euo pipefail
src=${TAGFLEET_SOURCE_DIR:-$(cd "$(dirname "$0")/.." && pwd)}
script=$src/deploy/security/make-credentials.sh
work=$(mktemp -d "${TMPDIR:-/tmp}/tagfleet-security-credentials.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "[security_credentials] FAIL: $*" >&2; exit 1; }
command -v openssl >/dev/null || { echo "no openssl: skipped"; exit 77; }

bash "$script" --help | grep -q -- "--expired NAME:ROLE" || fail "--help"
rc=0; bash "$script" --out "$work/x" --robots "bad id!" >/dev/null 2>&1 || rc=$?
[ $rc -eq 2 ] || fail "a bad robot id exits $rc, not 2"
rc=0; bash "$script" --out "$work/x" --identity x:nobody >/dev/null 2>&1 || rc=$?
[ $rc -eq 2 ] || fail "an unknown role exits $rc, not 2"
rc=0; bash "$script" >/dev/null 2>&1 || rc=$?
[ $rc -eq 2 ] || fail "no --out exits $rc, not 2"

# The topics: every constant of transport/topics.h, nothing else (the role table's own check
# makes the script fail when one has no role).
want=$(grep -Eo 'k[A-Za-z]+Topic = "[^"]+"' "$src/transport/topics.h" | sed 's/ = "/ /; s/"$//' | sort)
got=$(bash "$script" --list-topics)
[ -n "$want" ] && [ "$want" = "$got" ] || fail "topics: script has '$got', topics.h '$want'"

out=$work/fleet
bash "$script" --out "$out" --robots r1,r2 --expired old:robot --quiet
ids=$out/identities
for name in r1 r2 mapper inventory operator old; do
  d=$ids/$name
  [ "$(stat -c %a "$d")" = 700 ] || fail "$d is mode $(stat -c %a "$d")"
  [ "$(stat -c %a "$d/key.pem")" = 600 ] || fail "$d/key.pem is mode $(stat -c %a "$d/key.pem")"
  openssl smime -verify -text -in "$d/permissions.p7s" -CAfile "$d/permissions_ca.pem" \
    -out "$work/p.xml" 2>/dev/null || fail "$name: permissions do not verify"
  cmp -s <(tr -d '\r' <"$work/p.xml") "$d/permissions.xml" || fail "$name: signed permissions differ"
  grep -q "<subject_name>CN=$name,O=tagfleet</subject_name>" "$d/permissions.xml" || fail "$name: subject"
  openssl smime -verify -in "$d/governance.p7s" -CAfile "$d/permissions_ca.pem" \
    -out "$work/g.xml" 2>/dev/null || fail "$name: governance does not verify"
  [ "$(openssl x509 -in "$d/cert.pem" -noout -subject)" = "subject=CN = $name, O = tagfleet" ] ||
    fail "$name: certificate subject $(openssl x509 -in "$d/cert.pem" -noout -subject)"
  for k in identity_ca cert key permissions_ca; do [ -s "$d/$k.pem" ] || fail "$d/$k.pem"; done
  grep -q '^dds.sec.auth.private_key=key.pem$' "$d/dds-security.properties" || fail "$name: properties"
done
[ "$(stat -c %a "$out/ca/ca.key")" = 600 ] || fail "ca.key mode"
for name in r1 r2 mapper inventory operator; do
  openssl verify -CAfile "$ids/$name/identity_ca.pem" "$ids/$name/cert.pem" >/dev/null ||
    fail "$name: certificate does not verify"
done
verdict=$(openssl verify -CAfile "$ids/old/identity_ca.pem" "$ids/old/cert.pem" 2>&1 || true)
[[ "$verdict" == *"certificate has expired"* ]] || fail "the expired identity's certificate: $verdict"
for k in allow_unauthenticated_participants\>false enable_join_access_control\>true \
  data_protection_kind\>ENCRYPT discovery_protection_kind\>ENCRYPT; do
  grep -q "<$k<" "$work/g.xml" || fail "governance lacks $k"
done

# Roles: "publish|subscribe" topic sets of a permissions document, each topic with the
# partitions it is granted in when they are not "*" (topic@partition).
grants() {
  python3 - "$1" <<'PY'
import sys, xml.etree.ElementTree as ET
rule = ET.parse(sys.argv[1]).find("permissions/grant/allow_rule")
for kind in ("publish", "subscribe"):
    topics = []
    for criterion in rule.findall(kind):
        parts = sorted(p.text for p in criterion.iter("partition"))
        suffix = "" if parts == ["*"] else "@" + ",".join(parts)
        topics += [t.text + suffix for t in criterion.iter("topic")]
    print(kind, " ".join(sorted(topics)))
PY
}
expect_grants() {  # expect_grants NAME "PUBLISH..." "SUBSCRIBE..."
  local want
  want=$(printf 'publish %s\nsubscribe %s' "$2" "$3")
  [ "$(grants "$ids/$1/permissions.xml")" = "$want" ] ||
    fail "$1 grants $(grants "$ids/$1/permissions.xml"), want $want"
}
# A robot writes its data and its agent's heartbeats only in its own partition
# (transport/robot_partition.h), and no topic anywhere else.
expect_grants r1 "tagfleet/inquiry@*/robot/r1 tagfleet/odometry@*/robot/r1 tagfleet/status@*/robot/r1" \
  "tagfleet/ack tagfleet/trajectory"
expect_grants mapper \
  "tagfleet/ack tagfleet/status tagfleet/tag_change tagfleet/tag_map tagfleet/trajectory" \
  "tagfleet/inquiry tagfleet/odometry"
expect_grants inventory "tagfleet/inventory/reply tagfleet/status" \
  "tagfleet/inventory/request tagfleet/tag_change tagfleet/tag_map"
expect_grants operator "tagfleet/inventory/request" \
  "tagfleet/inventory/reply tagfleet/status tagfleet/tag_change"

# Revocation: the list in every identity directory names the revoked certificate, and is in the
# properties.
grep -q '^org.eclipse.cyclonedds.sec.auth.crl=crl.pem$' "$ids/r1/dds-security.properties" || fail "no CRL property"
serial=$(openssl x509 -in "$ids/r2/cert.pem" -noout -serial | cut -d= -f2)
bash "$script" --out "$out" --robots "" --services "" --revoke r2 --quiet
for name in r1 mapper old; do
  openssl crl -in "$ids/$name/crl.pem" -noout -text | grep -q "Serial Number: $serial" ||
    fail "$name's crl.pem does not revoke r2 ($serial)"
done
verdict=$(openssl verify -crl_check -CRLfile "$ids/r1/crl.pem" -CAfile "$ids/r1/identity_ca.pem" "$ids/r2/cert.pem" 2>&1 || true)
[[ "$verdict" == *"certificate revoked"* ]] || fail "r2 after revocation: $verdict"

# Running again reuses the CA: an identity issued later still verifies against old copies.
cp "$ids/r1/identity_ca.pem" "$work/ca-before.pem"
bash "$script" --out "$out" --robots r9 --services "" --quiet
openssl verify -CAfile "$work/ca-before.pem" "$ids/r9/cert.pem" >/dev/null || fail "CA not reused"
echo "[security_credentials] PASS"
