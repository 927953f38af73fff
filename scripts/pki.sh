#!/usr/bin/env bash
# Makes the keys, certificates and signed documents of a DDS Security cluster with Debian's openssl
# (docs/cluster.md, "An authenticated, encrypted cluster"). Each principal gets one folder holding all that
# its participant needs, which the cluster commands take as `--security DIR/NAME`.
#
#   bash scripts/pki.sh OUT [--server NAME]... [--island NAME]... [--user NAME]... [--reader NAME]...
#                           [--bench NAME]... [--days N] [--domains MIN-MAX]
#
# Run again on the same OUT to add principals: the two CAs and the governance are made once and kept.
set -euo pipefail

usage() {
  sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'
  cat <<'EOF'

Roles (what the permissions document lets each publish; everything else is denied):
  --server NAME   jobs, shards, assignments, sync and control replies, its presence
  --island NAME   heartbeats and sync requests
  --user NAME     control requests (submit, cancel) and queries (status, wait, results)
  --reader NAME   queries only: status, wait and results, never submit or cancel
  --bench NAME    every cluster topic, both ways: for a benchmark whose server and islands share one
                  process (Cyclone checks them all against one participant's permissions); not for people
Options:
  --days N           validity of certificates and grants (default 365)
  --domains MIN-MAX  DDS domain ids the governance and grants cover (default 0-230)
EOF
}

die() {
  echo "pki.sh: $*" >&2
  exit 2
}

[[ $# -ge 1 ]] || {
  usage >&2
  exit 2
}
case "$1" in -h | --help)
  usage
  exit 0
  ;;
esac
OUT=$1
shift
DAYS=365
DOMAIN_MIN=0
DOMAIN_MAX=230
declare -a PRINCIPALS=()  # "role name"
while [[ $# -gt 0 ]]; do
  case "$1" in
  --server | --island | --user | --reader | --bench)
    [[ $# -ge 2 ]] || die "$1 needs a name"
    [[ $2 =~ ^[A-Za-z0-9][A-Za-z0-9._-]{0,62}$ ]] ||
      die "'$2' is not a principal name: letters, digits, '.', '_' and '-', at most 63"
    [[ $2 != ca ]] || die "'ca' is the folder of the authorities; choose another name"
    PRINCIPALS+=("${1#--} $2")
    shift 2
    ;;
  --days)
    [[ $# -ge 2 && $2 =~ ^[1-9][0-9]{0,4}$ ]] || die "--days needs a whole number of days"
    DAYS=$2
    shift 2
    ;;
  --domains)
    [[ $# -ge 2 && $2 =~ ^([0-9]+)-([0-9]+)$ ]] || die "--domains needs MIN-MAX, e.g. 0-230"
    DOMAIN_MIN=${BASH_REMATCH[1]}
    DOMAIN_MAX=${BASH_REMATCH[2]}
    ((DOMAIN_MIN <= DOMAIN_MAX && DOMAIN_MAX <= 230)) || die "--domains: need MIN <= MAX <= 230, the highest id the plugins accept"
    shift 2
    ;;
  -h | --help)
    usage
    exit 0
    ;;
  *) die "unknown argument '$1' (see --help)" ;;
  esac
done
command -v openssl > /dev/null || die "openssl is not installed (apt-get install openssl)"

mkdir -p "$OUT/ca"
CA=$OUT/ca
umask 077

# ECDSA on P-256, which Cyclone's authentication plugin accepts, and whose handshake is cheaper than RSA's.
new_key() { openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$1" 2> /dev/null; }

make_ca() { # name subject
  [[ -f $CA/$1.pem ]] && return
  new_key "$CA/$1.key"
  openssl req -new -x509 -key "$CA/$1.key" -subj "$2" -days $((DAYS * 10)) -sha256 -out "$CA/$1.pem" \
    -addext basicConstraints=critical,CA:TRUE -addext keyUsage=critical,keyCertSign,cRLSign,digitalSignature
}
make_ca identity_ca "/O=cgpip/CN=cgpip identity CA"
# The permissions CA signs the documents itself (S/MIME), so its key usage includes digitalSignature.
make_ca permissions_ca "/O=cgpip/CN=cgpip permissions CA"

sign() { # in.xml out.p7s: an S/MIME document signed by the permissions CA, as the access control plugin reads
  openssl smime -sign -in "$1" -text -out "$2" -signer "$CA/permissions_ca.pem" -inkey "$CA/permissions_ca.key"
}

domains_xml() { echo "<domains><id_range><min>$DOMAIN_MIN</min><max>$DOMAIN_MAX</max></id_range></domains>"; }

# Who may join: only participants with a certificate of the identity CA. Discovery, liveliness and every
# topic's data are encrypted; every topic's readers and writers are checked against the permissions.
if [[ ! -f $CA/governance.p7s ]]; then
  cat > "$CA/governance.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_domain_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      $(domains_xml)
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
  sign "$CA/governance.xml" "$CA/governance.p7s"
fi

# The topics of transport/ (cluster_messages.hpp, dds_sync.hpp, server_presence.cpp), by role.
publishes() {
  case $1 in
  server) echo cgpip_job cgpip_shard cgpip_assignment cgpip_control_reply cgpip_sync_reply cgpip_server ;;
  island) echo cgpip_island cgpip_sync_request ;;
  user) echo cgpip_control_request cgpip_query_request ;;
  reader) echo cgpip_query_request ;;
  bench) echo "$(publishes server) $(publishes island) $(publishes user)" ;;
  esac
}
subscribes() {
  case $1 in
  server) echo cgpip_island cgpip_control_request cgpip_query_request cgpip_sync_request cgpip_server ;;
  island) echo cgpip_job cgpip_shard cgpip_assignment cgpip_sync_reply ;;
  user | reader) echo cgpip_control_reply ;;
  bench) echo "$(subscribes server) $(subscribes island) $(subscribes user)" ;;
  esac
}
topics_xml() {
  local t
  echo -n "<topics>"
  for t in $(printf "%s\n" "$@" | sort -u); do echo -n "<topic>$t</topic>"; done
  echo -n "</topics>"
}

iso_date() { date -u -d "$1" +%Y-%m-%dT%H:%M:%S; }

for entry in "${PRINCIPALS[@]}"; do
  role=${entry%% *}
  name=${entry#* }
  dir=$OUT/$name
  mkdir -p "$dir"
  subject="/O=cgpip/CN=$name"
  new_key "$dir/key.pem"
  openssl req -new -key "$dir/key.pem" -subj "$subject" -sha256 -out "$dir/cert.csr"
  openssl x509 -req -in "$dir/cert.csr" -CA "$CA/identity_ca.pem" -CAkey "$CA/identity_ca.key" -CAcreateserial \
    -days "$DAYS" -sha256 -out "$dir/cert.pem" 2> /dev/null
  rm -f "$dir/cert.csr"
  # shellcheck disable=SC2046 # the topic lists are words on purpose
  cat > "$dir/permissions.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$role-$name">
      <subject_name>CN=$name,O=cgpip</subject_name>
      <validity><not_before>$(iso_date "-1 day")</not_before><not_after>$(iso_date "+$DAYS days")</not_after></validity>
      <allow_rule>
        $(domains_xml)
        <publish>$(topics_xml $(publishes "$role"))</publish>
        <subscribe>$(topics_xml $(subscribes "$role"))</subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  sign "$dir/permissions.xml" "$dir/permissions.p7s"
  cp "$CA/identity_ca.pem" "$CA/permissions_ca.pem" "$CA/governance.p7s" "$dir/"
  echo "$role" > "$dir/role"
  echo "pki.sh: $role '$name' in $dir (use --security $dir)"
done
