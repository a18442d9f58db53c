#!/usr/bin/env bash
# Makes a fleet's DDS Security credentials (docs/security.md). See --help.
set -euo pipefail

usage() {
  cat <<'EOF'
Usage: make-credentials.sh --out DIR [options]

Makes the DDS Security credentials of one fleet with openssl: a fleet CA (identity CA and
permissions CA in one), one identity (certificate, private key, signed permissions) per robot and
per service, and the signed governance document. Every identity directory is self-contained: copy
DIR/identities/NAME to the machine that runs NAME and point TAGFLEET_DDS_IDENTITY at it.

Options:
  --out DIR              where to write (created mode 0700; an existing CA in it is reused, so
                         running again adds identities and re-issues the ones named)
  --robots LIST          comma-separated robot ids, role "robot" (default: r1,r2,r3)
  --services LIST        comma-separated NAME:ROLE service identities
                         (default: mapper:mapper,inventory:inventory,operator:operator)
  --identity NAME:ROLE   one more identity (repeatable)
  --expired NAME:ROLE    test mode: an identity whose certificate expired yesterday
  --revoke NAME          revoke the certificate of identity NAME (its directory stays); every
                         identity directory gets the new revocation list (crl.pem), which a
                         participant reads when it is created (docs/security.md, "Revocation")
  --rtps-protection K    governance: protection of whole RTPS messages, NONE|SIGN|ENCRYPT
                         (default: SIGN)
  --metadata-protection K  governance: per-submessage protection (default: SIGN)
  --data-protection K    governance: payload protection (default: ENCRYPT)
  --days N               validity of certificates and permissions (default: 365)
  --topics FILE          the topic names (default: transport/topics.h next to this script)
  --list-topics          print "CONSTANT NAME" for every topic of --topics and exit
  --quiet                no progress lines
  -h, --help             this text

Roles (publish / subscribe; anything else is denied):
  robot      inquiry, odometry, status           / ack, trajectory
             (all three only in the robot's own partition, <partition>/robot/NAME: NAME is
             the identity's name and its robot id)
  mapper     ack, trajectory, tag map, status    / inquiry, odometry
  inventory  inventory reply, status             / inventory request, tag map
  operator   inventory request                   / inventory reply, status
             (tagfleet query, tagfleet status, test probes)

Layout:
  DIR/ca/                       fleet CA: ca.key (0600), ca.pem, openssl state
  DIR/governance.xml            the governance document (signed copy in each identity)
  DIR/identities/NAME/          0700, one per identity:
    identity_ca.pem permissions_ca.pem governance.p7s cert.pem key.pem (0600)
    permissions.xml permissions.p7s crl.pem (the fleet's revocation list)
    dds-security.properties     the participant's dds.sec.* properties, file names relative
                                to this directory (read by transport/participant.cc)

Exit status: 0 done, 1 openssl or file failure, 2 bad usage.
EOF
}

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
out=""
robots="r1,r2,r3"
services="mapper:mapper,inventory:inventory,operator:operator"
extra=()
expired=()
revoke=()
days=365
rtps_protection=SIGN
metadata_protection=SIGN
data_protection=ENCRYPT
topics_file="$here/../../transport/topics.h"
list_topics=0
quiet=0
while [ $# -gt 0 ]; do
  case $1 in
    --out) out=${2:?--out needs a value}; shift 2 ;;
    --robots) robots=${2?--robots needs a value}; shift 2 ;;
    --services) services=${2?--services needs a value}; shift 2 ;;
    --identity) extra+=("${2:?--identity needs NAME:ROLE}"); shift 2 ;;
    --expired) expired+=("${2:?--expired needs NAME:ROLE}"); shift 2 ;;
    --revoke) revoke+=("${2:?--revoke needs a NAME}"); shift 2 ;;
    --days) days=${2:?--days needs a value}; shift 2 ;;
    --rtps-protection) rtps_protection=${2:?--rtps-protection needs a kind}; shift 2 ;;
    --metadata-protection) metadata_protection=${2:?--metadata-protection needs a kind}; shift 2 ;;
    --data-protection) data_protection=${2:?--data-protection needs a kind}; shift 2 ;;
    --topics) topics_file=${2:?--topics needs a file}; shift 2 ;;
    --list-topics) list_topics=1; shift ;;
    --quiet) quiet=1; shift ;;
    -h | --help) usage; exit 0 ;;
    *) echo "make-credentials.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done

die() { echo "make-credentials.sh: $*" >&2; exit 1; }
usage_error() { echo "make-credentials.sh: $*" >&2; exit 2; }
say() { [ "$quiet" -eq 1 ] || echo "$*"; }

# The topic names are defined once, in transport/topics.h: read them from there.
[ -r "$topics_file" ] || die "cannot read the topic list $topics_file"
declare -A topic=()
while read -r constant name; do
  topic[$constant]=$name
done < <(sed -n 's/^inline constexpr std::string_view \(k[A-Za-z]*Topic\) = "\([^"]*\)";$/\1 \2/p' \
  "$topics_file")
[ ${#topic[@]} -gt 0 ] || die "no topic names (inline constexpr std::string_view kXTopic = \"...\";) in $topics_file"
# The infix of a robot's own partition (transport/robot_partition.h), from the same file.
robot_infix=$(sed -n 's/^inline constexpr std::string_view kRobotPartitionInfix = "\([^"]*\)";$/\1/p' \
  "$topics_file")
[ -n "$robot_infix" ] || die "no kRobotPartitionInfix in $topics_file"
if [ "$list_topics" -eq 1 ]; then
  for c in "${!topic[@]}"; do echo "$c ${topic[$c]}"; done | sort
  exit 0
fi

# Role templates, by the topic constants of transport/topics.h.
declare -A publishes=(
  [robot]="kInquiryTopic kOdometryTopic kStatusTopic"
  [mapper]="kAckTopic kTrajectoryTopic kTagMapTopic kTagChangeTopic kStatusTopic"
  [inventory]="kInventoryReplyTopic kStatusTopic"
  [operator]="kInventoryRequestTopic"
)
# Topics a role writes only in its own robot partition (the identity's name is the robot id).
declare -A bound=(
  [robot]="kInquiryTopic kOdometryTopic kStatusTopic"
)
declare -A subscribes=(
  [robot]="kAckTopic kTrajectoryTopic"
  [mapper]="kInquiryTopic kOdometryTopic"
  [inventory]="kInventoryRequestTopic kTagMapTopic kTagChangeTopic"
  [operator]="kInventoryReplyTopic kStatusTopic kTagChangeTopic"
)
# Every topic has a role that writes it and one that reads it, and every role names real topics:
# a topic added to topics.h without a role here, or renamed there, stops this script.
for c in "${!topic[@]}"; do
  [[ " ${publishes[*]} " == *" $c "* ]] || die "topic $c (${topic[$c]}) has no publishing role; add it to the role table"
  [[ " ${subscribes[*]} " == *" $c "* ]] || die "topic $c (${topic[$c]}) has no subscribing role; add it to the role table"
done
for role in "${!publishes[@]}"; do
  for c in ${publishes[$role]} ${subscribes[$role]}; do
    [ -n "${topic[$c]:-}" ] || die "role $role names $c, which $topics_file does not define"
  done
done

[ -n "$out" ] || usage_error "--out is required (see --help)"
[[ "$days" =~ ^[1-9][0-9]*$ ]] || usage_error "--days must be a positive integer"
for kind in "$rtps_protection" "$metadata_protection" "$data_protection"; do
  [[ "$kind" =~ ^(NONE|SIGN|ENCRYPT)$ ]] || usage_error "protection kind '$kind' is not NONE, SIGN or ENCRYPT"
done
command -v openssl >/dev/null || die "openssl is not installed"

# NAME:ROLE entries of every identity to make, and which are expired.
entries=()
IFS=, read -r -a list <<<"$robots"
for r in "${list[@]}"; do [ -z "$r" ] || entries+=("$r:robot"); done
IFS=, read -r -a list <<<"$services"
for s in "${list[@]}"; do [ -z "$s" ] || entries+=("$s"); done
entries+=("${extra[@]}")
declare -A is_expired=()
for e in "${expired[@]}"; do
  entries+=("$e")
  is_expired[${e%%:*}]=1
done
declare -A seen=()
for e in "${entries[@]}"; do
  name=${e%%:*}
  role=${e#*:}
  [ "$name" != "$e" ] || usage_error "identity '$e' is not NAME:ROLE"
  [[ "$name" =~ ^[A-Za-z0-9_.-]{1,64}$ ]] || usage_error "identity name '$name' is not an id ([A-Za-z0-9_.-]{1,64})"
  [ -n "${publishes[$role]:-}" ] || usage_error "identity '$name': unknown role '$role' (robot, mapper, inventory, operator)"
  [ -z "${seen[$name]:-}" ] || usage_error "identity '$name' is named twice"
  seen[$name]=1
done

umask 077
mkdir -p "$out/ca" "$out/identities"
chmod 0700 "$out" "$out/ca" "$out/identities"
ca=$out/ca
log=$ca/openssl.log
: >"$log"
ossl() { openssl "$@" >>"$log" 2>&1 || die "openssl $1 failed: $(tail -n 3 "$log")"; }

# `openssl ca` rather than `x509 -req`: it sets an explicit start date, which the expired test
# identity needs.
cat >"$ca/openssl.cnf" <<EOF
[ ca ]
default_ca = fleet
[ fleet ]
dir = $ca
database = \$dir/index.txt
serial = \$dir/serial
new_certs_dir = \$dir/issued
certificate = \$dir/ca.pem
private_key = \$dir/ca.key
default_md = sha256
policy = anything
unique_subject = no
copy_extensions = none
x509_extensions = identity
crlnumber = \$dir/crlnumber
default_crl_days = $days
[ anything ]
commonName = supplied
organizationName = optional
[ identity ]
basicConstraints = critical, CA:FALSE
keyUsage = critical, digitalSignature, keyAgreement
subjectKeyIdentifier = hash
authorityKeyIdentifier = keyid
[ req ]
distinguished_name = dn
[ dn ]
[ fleet_ca ]
basicConstraints = critical, CA:TRUE
keyUsage = critical, keyCertSign, cRLSign, digitalSignature
subjectKeyIdentifier = hash
EOF
mkdir -p "$ca/issued"
[ -f "$ca/index.txt" ] || : >"$ca/index.txt"
[ -f "$ca/serial" ] || echo 1000 >"$ca/serial"
[ -f "$ca/crlnumber" ] || echo 1000 >"$ca/crlnumber"
if [ ! -s "$ca/ca.key" ] || [ ! -s "$ca/ca.pem" ]; then
  ossl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 -out "$ca/ca.key"
  ossl req -new -x509 -config "$ca/openssl.cnf" -extensions fleet_ca -key "$ca/ca.key" \
    -out "$ca/ca.pem" -days $((days * 4)) -subj "/O=tagfleet/CN=tagfleet fleet CA"
  say "fleet CA: $ca/ca.pem"
else
  say "fleet CA: $ca/ca.pem (reused)"
fi
chmod 0600 "$ca/ca.key"

now=$(date -u +%s)
utc() { date -u -d "@$1" +%Y-%m-%dT%H:%M:%S; }
asn1() { date -u -d "@$1" +%Y%m%d%H%M%SZ; }

# Cyclone's access control parser accepts domain ids up to 230 (DDS allows 232).
domains='<domains><id_range><min>0</min><max>230</max></id_range></domains>'
# By default payloads encrypted, every RTPS message and submessage signed, discovery and
# liveliness encrypted; nobody without a certificate of the fleet CA joins (docs/security.md).
cat >"$out/governance.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      $domains
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>$rtps_protection</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>$metadata_protection</metadata_protection_kind>
          <data_protection_kind>$data_protection</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
ossl smime -sign -in "$out/governance.xml" -text -out "$ca/governance.p7s" \
  -signer "$ca/ca.pem" -inkey "$ca/ca.key"

unbound_topics() {  # unbound_topics ROLE : what ROLE publishes in any partition
  local c
  for c in ${publishes[$1]}; do
    [[ " ${bound[$1]:-} " == *" $c "* ]] || printf '%s ' "$c"
  done
}
any_partition_rule() {  # any_partition_rule ROLE : the publish rule for ROLE's other topics
  local unbound
  unbound=$(unbound_topics "$1")
  [ -n "$unbound" ] || return 0
  # shellcheck disable=SC2086
  printf '\n        <publish>\n          <topics>%s</topics>\n' "$(topic_list $unbound)"
  printf '          <partitions><partition>*</partition></partitions>\n        </publish>'
}
own_partition_rule() {  # own_partition_rule NAME ROLE : the publish rule for ROLE's bound topics
  [ -n "${bound[$2]:-}" ] || return 0
  printf '\n        <publish>\n          <topics>%s</topics>\n' "$(topic_list ${bound[$2]})"
  printf '          <partitions><partition>*%s%s</partition></partitions>\n        </publish>' \
    "$robot_infix" "$1"
}

topic_list() {  # topic_list CONSTANTS...
  local c
  for c in "$@"; do printf '<topic>%s</topic>' "${topic[$c]}"; done
}

for e in "${entries[@]}"; do
  name=${e%%:*}
  role=${e#*:}
  dir=$out/identities/$name
  mkdir -p "$dir"
  chmod 0700 "$dir"
  subject="/O=tagfleet/CN=$name"
  # An hour back: the fleet's clocks are not exactly in step.
  perm_from=$((now - 3600))
  perm_to=$((now + days * 86400))
  if [ -n "${is_expired[$name]:-}" ]; then  # only the certificate is out of date
    from=$((now - 3 * 86400))
    to=$((now - 86400))
  else
    from=$perm_from
    to=$perm_to
  fi
  ossl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 -out "$dir/key.pem"
  chmod 0600 "$dir/key.pem"
  ossl req -new -config "$ca/openssl.cnf" -key "$dir/key.pem" -out "$ca/issued/$name.csr" \
    -subj "$subject"
  ossl ca -batch -config "$ca/openssl.cnf" -notext -in "$ca/issued/$name.csr" \
    -out "$dir/cert.pem" -startdate "$(asn1 $from)" -enddate "$(asn1 $to)"
  cp "$ca/ca.pem" "$dir/identity_ca.pem"
  cp "$ca/ca.pem" "$dir/permissions_ca.pem"
  cp "$ca/governance.p7s" "$dir/governance.p7s"
  # shellcheck disable=SC2086
  cat >"$dir/permissions.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>CN=$name,O=tagfleet</subject_name>
      <validity>
        <not_before>$(utc $perm_from)</not_before>
        <not_after>$(utc $perm_to)</not_after>
      </validity>
      <allow_rule>
        $domains$(own_partition_rule "$name" "$role")$(any_partition_rule "$role")
        <subscribe>
          <topics>$(topic_list ${subscribes[$role]})</topics>
          <partitions><partition>*</partition></partitions>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  ossl smime -sign -in "$dir/permissions.xml" -text -out "$dir/permissions.p7s" \
    -signer "$ca/ca.pem" -inkey "$ca/ca.key"
  cat >"$dir/dds-security.properties" <<EOF
# DDS Security properties of identity $name (role $role); file names relative to this directory.
dds.sec.auth.identity_ca=identity_ca.pem
dds.sec.auth.identity_certificate=cert.pem
dds.sec.auth.private_key=key.pem
dds.sec.access.permissions_ca=permissions_ca.pem
dds.sec.access.governance=governance.p7s
dds.sec.access.permissions=permissions.p7s
org.eclipse.cyclonedds.sec.auth.crl=crl.pem
EOF
  chmod 0644 "$dir"/*.pem "$dir"/*.p7s "$dir"/*.xml "$dir"/*.properties
  chmod 0600 "$dir/key.pem"
  say "identity $name ($role): $dir, valid $(utc $from) .. $(utc $to) UTC"
done

for name in "${revoke[@]}"; do
  cert=$out/identities/$name/cert.pem
  [ -s "$cert" ] || die "--revoke $name: no $cert"
  ossl ca -config "$ca/openssl.cnf" -revoke "$cert"
  say "revoked $name ($(openssl x509 -in "$cert" -noout -serial))"
done
# The revocation list, in every identity directory (also those this run did not issue).
ossl ca -config "$ca/openssl.cnf" -gencrl -out "$ca/crl.pem"
for dir in "$out"/identities/*/; do
  cp "$ca/crl.pem" "$dir/crl.pem"
  chmod 0644 "$dir/crl.pem"
done
