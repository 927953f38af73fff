#!/usr/bin/env bash
# The Cyclone DDS configuration of deploy/k8s/cyclonedds.yaml, verbatim, on a network like a pod network: no
# multicast, one address per "pod" (a network namespace on a bridge), and the server's StatefulSet name
# cgpip-server-0.cgpip-server resolved through each namespace's own /etc/hosts (ip netns exec mounts
# /etc/netns/NS/hosts), as cluster DNS would. The islands know only the server's name, the server knows no
# island, and the test checks:
#   1. a job submitted from the server's pod (as `kubectl exec`) is done by both islands;
#   2. the server pod is "rescheduled": killed, and started in another namespace at another address on the
#      same SQLite file (the volume follows it), with the name pointing there. The islands, started with
#      --exit-without-server as in islands.yaml, exit with status 3; started again (as the Deployment's
#      restart does) they find the new server, and a second job is done by them.
#
# Usage: scripts/k8s-dds-test.sh path/to/cgpip
# Exits 0 on success, 1 on failure, 77 (skipped) where network namespaces are not permitted.
set -u -o pipefail

CGPIP=$(readlink -f "${1:?usage: $0 path/to/cgpip}")
[[ -x $CGPIP ]] || { echo "FAIL: $CGPIP is not an executable" >&2; exit 1; }
HERE=$(cd "$(dirname "$0")" && pwd)
MANIFEST="$HERE/../deploy/k8s/cyclonedds.yaml"
DOMAIN=${CGPIP_K8S_DOMAIN:-58}
SERVER_NAME=cgpip-server-0.cgpip-server
SUFFIX="$$"
NAMES=(srv1 srv2 isl1 isl2)
declare -A NS ADDR
for k in 0 1 2 3; do
  NS[${NAMES[k]}]="cgpip-k8s-${NAMES[k]}-$SUFFIX"
  ADDR[${NAMES[k]}]="10.79.0.$((k + 1))"
done
BR_NS="cgpip-k8s-br-$SUFFIX"

skip() { echo "SKIP: network namespaces are not permitted here ($1)"; exit 77; }
fail() { echo "FAIL: $*" >&2; exit 1; }
command -v ip > /dev/null || skip "no ip command (iproute2)"
[[ $(id -u) == 0 ]] || skip "not root"

WORK=$(mktemp -d "${TMPDIR:-/tmp}/cgpip-k8s.XXXXXX")
PIDS=()
CREATED=()
cleanup() {
  local rc=$?
  trap - INT TERM
  for pid in "${PIDS[@]}"; do kill -KILL "$pid" 2> /dev/null; done
  for pid in "${PIDS[@]}"; do wait "$pid" 2> /dev/null; done
  for ns in "${CREATED[@]}"; do
    for pid in $(ip netns pids "$ns" 2> /dev/null); do kill -KILL "$pid" 2> /dev/null; done
    ip netns del "$ns" 2> /dev/null
    rm -rf "/etc/netns/$ns"
  done
  if [[ $rc != 0 && $rc != 77 ]]; then
    for f in "$WORK"/*.log; do [[ -f $f ]] && { echo "----- $(basename "$f") -----"; tail -n 30 "$f"; }; done >&2
  fi
  rm -rf "$WORK"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# The two files of the ConfigMap, as a pod sees them mounted: each block scalar under data:, unindented.
config_of() {
  awk -v key="  $1: |" '
    $0 == key { inside = 1; next }
    inside && /^    / { sub(/^    /, ""); print; next }
    inside && !/^[[:space:]]*$/ { exit }' "$MANIFEST"
}
config_of island.xml > "$WORK/island.xml"
config_of server.xml > "$WORK/server.xml"
grep -q "<Peer address=\"$SERVER_NAME\"/>" "$WORK/island.xml" || fail "island.xml of $MANIFEST does not peer $SERVER_NAME"
grep -q "<Peers>" "$WORK/server.xml" || fail "no server.xml in $MANIFEST"

# shellcheck source=scripts/netns-hosts.sh
source "$(dirname "$0")/netns-hosts.sh"
make_hosts
for ns in "${NS[@]}"; do mkdir -p "/etc/netns/$ns"; done
# Cluster DNS: the server's stable name, wherever its pod runs now.
point_name_at() {
  for name in "${NAMES[@]}"; do
    printf '127.0.0.1 localhost\n%s %s\n' "${ADDR[$1]}" "$SERVER_NAME" > "/etc/netns/${NS[$name]}/hosts"
  done
}

start() {  # pod, config, log, command...: in the background, its pid in PIDS and LAST
  local pod=$1 config=$2 log=$3
  shift 3
  ip netns exec "${NS[$pod]}" env CYCLONEDDS_URI="file://$WORK/$config" "$@" > "$WORK/$log" 2>&1 &
  LAST=$!
  PIDS+=("$LAST")
}
in_pod() {  # pod, command...: `kubectl exec` into the server's pod
  local pod=$1
  shift
  ip netns exec "${NS[$pod]}" env CYCLONEDDS_URI="file://$WORK/server.xml" "$@"
}
start_islands() {  # the islands of islands.yaml's container, once per island pod
  for k in 1 2; do
    start "isl$k" island.xml "island$k-$1.log" "$CGPIP" island --threads 1 --cache-mb 64 --domain "$DOMAIN" \
      --exit-without-server 12 --name "pod$k.$1-"
    ISLAND[k]=$LAST
  done
}
# A job of a fixed time, not of a budget: both islands must join it, and one island alone spends 6,000
# evaluations of these small images in about a second, sooner than the other may have found the server.
run_job() {  # from pod $1, a job named $2: waits until it is done, and prints its id
  local out job
  out=$(in_pod "$1" timeout 90 "$CGPIP" submit "$WORK/scenes" --name "$2" --max-evals 0 --time-limit 10 --graph-length 30 \
    --resize 160x120 --domain "$DOMAIN" --timeout 60 2>> "$WORK/client.log") || fail "cgpip submit $2 (exit $?)"
  job=$(grep -E '^[0-9]+$' <<< "$out" | tail -n1)
  [[ -n $job ]] || fail "cgpip submit printed no job id"
  in_pod "$1" timeout 240 "$CGPIP" wait "$job" --domain "$DOMAIN" >> "$WORK/client.log" 2>&1 ||
    fail "cgpip wait $job (exit $?)"
  echo "$job"
}

"$CGPIP" demo-scenes --out "$WORK/scenes" --train 6 --validation 4 > "$WORK/demo.log" 2>&1 || fail "cgpip demo-scenes"
t0=$SECONDS
point_name_at srv1
mkdir -p "$WORK/volume"
start srv1 server.xml server1.log "$CGPIP" server --db "$WORK/volume/jobs.db" --domain "$DOMAIN"
SERVER=$LAST
declare -a ISLAND
start_islands 0
job1=$(run_job srv1 k8s-first) || exit 1
for k in 1 2; do
  grep -q "island pod$k.0-0 joined" "$WORK/server1.log" || fail "island pod$k.0-0 (knowing only $SERVER_NAME) never joined"
done
echo "k8s: job $job1 done by islands that know only $SERVER_NAME, on a server that knows no island ($((SECONDS - t0)) s)"

# The server's pod is rescheduled: gone here, back at ${ADDR[srv2]} on the same volume.
kill -KILL "$SERVER"
wait "$SERVER" 2> /dev/null
t_move=$SECONDS
point_name_at srv2
start srv2 server.xml server2.log "$CGPIP" server --db "$WORK/volume/jobs.db" --domain "$DOMAIN"
echo "k8s: server pod moved from ${ADDR[srv1]} to ${ADDR[srv2]}; $SERVER_NAME now resolves there"
for k in 1 2; do
  for _ in $(seq 600); do kill -0 "${ISLAND[k]}" 2> /dev/null || break; sleep 0.1; done
  kill -0 "${ISLAND[k]}" 2> /dev/null && fail "island pod $k still runs $((SECONDS - t_move)) s after its server went"
  wait "${ISLAND[k]}"
  rc=$?
  [[ $rc == 3 ]] || fail "island pod $k exited with $rc, not 3"
done
grep -q "no server for" "$WORK/island1-0.log" || fail "the island did not say why it exited"
echo "k8s: both islands exited with status 3 ($((SECONDS - t_move)) s after the move): $(grep -o 'no server for [0-9]* s' "$WORK/island1-0.log")"
start_islands 1
job2=$(run_job srv2 k8s-after-move) || exit 1
for k in 1 2; do
  grep -q "island pod$k.1-0 joined" "$WORK/server2.log" || fail "restarted island pod$k.1-0 never joined the moved server"
done
in_pod srv2 timeout 60 "$CGPIP" status --json --domain "$DOMAIN" > "$WORK/status.json" 2>> "$WORK/client.log" ||
  fail "cgpip status"
grep -Eq "\"id\" *: *$job1\b" "$WORK/status.json" || fail "job $job1 is not in the moved server's database"
echo "k8s: the restarted islands did job $job2 on the moved server, which still holds job $job1 ($((SECONDS - t0)) s)"
echo "OK: deploy/k8s/cyclonedds.yaml works without multicast, and islands recover from a moved server pod"
