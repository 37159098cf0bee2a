#!/usr/bin/env bash
# The DDS Security keystore of a formation (docs/security.md), made with
# openssl only: one certificate authority, one identity per participant
# (the ground station and uav<k> for every UAV id given), the governance
# document and every participant's permissions, both signed by the CA.
#
#   deploy/keystore.sh create DIR ID...   a new keystore in DIR (must not exist): the
#                                         ground station, discovery servers 0 and 1, uav<ID>
#   deploy/keystore.sh issue DIR NAME     (re)issues one identity and its permissions:
#                                         NAME is ground_station, discovery<k>, uav<k> or observer
#   options (create and issue):
#     --days N             identities and permissions valid N days from now (default 365)
#     --not-before UTC --not-after UTC    explicit validity, YYYYMMDDHHMMSSZ (tests)
#
# Layout (what `--security DIR` of every program reads):
#   DIR/ca.pem                          the CA's certificate (identity and permissions CA)
#   DIR/governance.xml, governance.p7s  the governance document, and it signed
#   DIR/<name>/cert.pem, key.pem        the participant's identity
#   DIR/<name>/permissions.xml, .p7s    what it may publish and read, and it signed
#   DIR/private/ca.key                  the CA's key: keep it off the vehicles (copy
#                                       DIR without private/ to them)
#
# Permissions: uav<k> publishes the UAVs' streams (uav/state, uav/round) only
# in its partition uav<k>, reads every UAV's states and rounds (plans and
# prices), and formation/*; only the ground
# station publishes formation/*; a discovery server (discovery<k>) neither;
# an observer (issue DIR observer: a recorder, a viewer) reads every topic
# and writes none.
# Each topic is granted under its ROS 2 name (rt/...) too.
# Exit code 2 on bad arguments.
# Usage: deploy/keystore.sh create DIR ID... | issue DIR NAME [--days N | --not-before UTC --not-after UTC]
set -euo pipefail
# --help: this header, and nothing else is done.
case "${1:-}" in -h|--help) sed -n '2,/^set -/{/^#/s/^# \{0,1\}//p}' "$0"; exit 0 ;; esac

die() { echo "keystore: $*" >&2; exit 2; }
usage() { die "usage: $0 create DIR ID... | issue DIR NAME  [--days N | --not-before UTC --not-after UTC]"; }
command -v openssl > /dev/null || die "openssl not found (apt install openssl)"
[ $# -ge 2 ] || usage
verb="$1"; dir="$2"; shift 2
days=365; not_before=""; not_after=""; args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --days) [[ $# -ge 2 && "$2" =~ ^[1-9][0-9]{0,4}$ ]] || die "--days needs a whole number of days (1 to 99999)"
      days="$2"; shift 2 ;;
    --not-before) [[ $# -ge 2 && "$2" =~ ^[0-9]{14}Z$ ]] || die "--not-before needs YYYYMMDDHHMMSSZ"
      not_before="$2"; shift 2 ;;
    --not-after) [[ $# -ge 2 && "$2" =~ ^[0-9]{14}Z$ ]] || die "--not-after needs YYYYMMDDHHMMSSZ"
      not_after="$2"; shift 2 ;;
    -*) die "unknown option $1" ;;
    *) args+=("$1"); shift ;;
  esac
done
if [ -n "$not_before$not_after" ] && { [ -z "$not_before" ] || [ -z "$not_after" ]; }; then
  die "--not-before and --not-after go together"
fi
if [ -z "$not_before" ]; then
  not_before=$(date -u +%Y%m%d%H%M%SZ)
  not_after=$(date -u -d "+$days days" +%Y%m%d%H%M%SZ)
fi
# The XML documents' form of the two dates (UTC).
xml_date() { echo "${1:0:4}-${1:4:2}-${1:6:2}T${1:8:2}:${1:10:2}:${1:12:2}"; }

readonly org="uav-formation"
# The certificate's subject in its RFC 2253 form (openssl x509 -nameopt
# RFC2253), which Fast DDS compares with the grant's, part by part in order.
subject() { echo "O=$org,CN=$1"; }

# Governance: every participant authenticated (no unauthenticated one is
# matched), join access controlled, discovery and liveliness encrypted,
# every topic's data encrypted, and read and write access checked against
# the permissions. Whole RTPS messages are not encrypted again on top. The
# topics' writer liveliness (every 250 ms per writer) goes over the plain
# liveliness channel, which only authenticated participants are matched
# on: with it protected too, the 6-UAV lockstep mission ran at 13x to 35x
# real time against 33x to 37x without (docs/security.md).
write_governance() {
  cat > "$dir/governance.xml" << 'EOF'
<?xml version="1.0" encoding="utf-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>232</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>false</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>NONE</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
  sign "$dir/governance.xml" "$dir/governance.p7s"
}

# Every <topic>NAME</topic> of $1, and after it <topic>rt/NAME</topic>.
ros2_too() { sed 's#<topic>\([^<]*\)</topic>#<topic>\1</topic><topic>rt/\1</topic>#g' <<< "$1"; }

# What participant $1 may do. The UAVs' streams (uav/state, uav/round) are
# one topic each for all UAVs; a UAV's writers of them sit in the partition
# uav<k>, which only uav<k> may publish in, and every reader takes a sample
# only from a writer whose partition names the sample's UAV (docs/security.md).
# Readers of the streams sit in "uav*": subscribing is granted in any
# partition ("*", which covers the station's default one too).
write_permissions() {
  local name="$1" out="$dir/$1/permissions.xml" rules
  # <publish> or <subscribe> of topics $2 in partitions $3 (none: the default partition only).
  rule() {
    local parts=""
    [ -z "${3:-}" ] || parts="<partitions><partition>$3</partition></partitions>"
    # The same topics under their ROS 2 names (rt/..., --ros2-names,
    # docs/ros2.md): one keystore serves either naming.
    echo "        <$1><topics>$(ros2_too "$2")</topics>$parts</$1>"
  }
  if [[ "$name" =~ ^discovery[0-9]+$ ]]; then
    # A discovery server relays discovery data only; it writes and reads no topic.
    rules="$(rule publish "<topic>formation-discovery-server-writes-nothing</topic>")
$(rule subscribe "<topic>formation-discovery-server-reads-nothing</topic>")"
  elif [ "$name" = observer ]; then
    # A recorder or a viewer (docs/security.md): reads every topic, writes none.
    rules="$(rule publish "<topic>formation-observer-writes-nothing</topic>")
$(rule subscribe "<topic>*</topic>" "*")"
  elif [ "$name" = ground_station ]; then
    rules="$(rule publish "<topic>formation/*</topic>")
$(rule subscribe "<topic>uav/state</topic><topic>formation/*</topic>" "*")"
  else
    # Its own state and rounds; the other UAVs' states (the radio picture)
    # and rounds (plans and prices: each sample names its receivers, and the
    # writer sends a reader only what names its UAV; permissions cannot see
    # inside a sample, docs/security.md), and the ground station's topics.
    rules="$(rule publish "<topic>uav/state</topic><topic>uav/round</topic>" "$name")
$(rule subscribe "<topic>uav/state</topic><topic>uav/round</topic><topic>formation/*</topic>" "*")"
  fi
  cat > "$out" << EOF
<?xml version="1.0" encoding="utf-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>$(subject "$name")</subject_name>
      <validity><not_before>$(xml_date "$not_before")</not_before><not_after>$(xml_date "$not_after")</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
$rules
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  sign "$out" "$dir/$name/permissions.p7s"
}

sign() { openssl smime -sign -in "$1" -text -out "$2" -signer "$dir/ca.pem" -inkey "$dir/private/ca.key" 2> /dev/null ||
  die "cannot sign $1"; }

# An ECDSA P-256 identity for $1, issued by the CA for the validity above.
issue_identity() {
  local name="$1" d="$dir/$1" work
  mkdir -p "$d"
  openssl ecparam -name prime256v1 -genkey -noout -out "$d/key.pem" 2> /dev/null
  chmod 600 "$d/key.pem"
  openssl req -new -key "$d/key.pem" -subj "/O=$org/CN=$name" -out "$d/cert.csr" 2> /dev/null
  # openssl ca takes explicit start and end dates; its database lives in a
  # scratch directory (the keystore keeps only the certificates).
  work=$(mktemp -d)
  touch "$work/index.txt"
  openssl rand -hex 16 > "$work/serial"
  cat > "$work/ca.cnf" << EOF
[ca]
default_ca = ks
[ks]
database = $work/index.txt
serial = $work/serial
new_certs_dir = $work
certificate = $dir/ca.pem
private_key = $dir/private/ca.key
default_md = sha256
policy = any
unique_subject = no
copy_extensions = none
[any]
commonName = supplied
organizationName = supplied
EOF
  openssl ca -batch -config "$work/ca.cnf" -notext -startdate "${not_before:2}" -enddate "${not_after:2}" \
    -in "$d/cert.csr" -out "$d/cert.pem" 2> "$work/log" || { cat "$work/log" >&2; rm -rf "$work"; die "cannot issue $name"; }
  rm -rf "$work" "$d/cert.csr"
  write_permissions "$name"
}

valid_name() { [[ "$1" = ground_station || "$1" = observer || "$1" =~ ^(uav|discovery)[0-9]+$ ]] ||
  die "participant names are ground_station, uav<k>, discovery<k> or observer, got '$1'"; }

case "$verb" in
  create)
    [ ${#args[@]} -ge 1 ] || die "create DIR ID...: at least one UAV id"
    [ -e "$dir" ] && die "$dir exists: a keystore is never overwritten (issue to reissue one identity)"
    declare -A seen=()
    for id in "${args[@]}"; do
      [[ "$id" =~ ^[0-9]+$ ]] || die "UAV ids are decimal integers, got '$id'"
      id=$((10#$id))
      [ -z "${seen[$id]:-}" ] || die "UAV $id named twice"
      seen[$id]=1
    done
    # A keystore is made whole or not at all.
    trap 'rm -rf "$dir"' EXIT
    mkdir -p "$dir/private"
    chmod 700 "$dir/private"
    openssl ecparam -name prime256v1 -genkey -noout -out "$dir/private/ca.key" 2> /dev/null
    chmod 600 "$dir/private/ca.key"
    openssl req -x509 -new -key "$dir/private/ca.key" -sha256 -days 3650 -subj "/O=$org/CN=$org CA" \
      -out "$dir/ca.pem" 2> /dev/null
    write_governance
    issue_identity ground_station
    issue_identity discovery0
    issue_identity discovery1
    for id in "${!seen[@]}"; do issue_identity "uav$id"; done
    trap - EXIT
    echo "keystore: $dir: a CA, the ground station and ${#seen[@]} UAVs (valid $(xml_date "$not_before") to $(xml_date "$not_after") UTC)"
    ;;
  issue)
    [ ${#args[@]} -eq 1 ] || die "issue DIR NAME"
    valid_name "${args[0]}"
    [ -f "$dir/ca.pem" ] && [ -f "$dir/private/ca.key" ] || die "$dir: no CA (ca.pem and private/ca.key); create the keystore first"
    issue_identity "${args[0]}"
    echo "keystore: $dir: ${args[0]} issued (valid $(xml_date "$not_before") to $(xml_date "$not_after") UTC)"
    ;;
  *) usage ;;
esac
