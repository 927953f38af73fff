#!/usr/bin/env bash
# The cluster across four "machines": network namespaces cgpip-srv, cgpip-isl1, cgpip-isl2 and cgpip-cli
# (each with a unique suffix), one address each (10.77.0.1-4/24) on a bridge that lives in a fifth namespace,
# so nothing touches the host's network. `cgpip server` runs in the first, one `cgpip island` in each of
# the next two, and `cgpip submit` + `cgpip wait` in the last, with a small job that must end "done".
#
# DDS runs without multicast: each namespace gets a Cyclone DDS config (CYCLONEDDS_URI) that binds its one
# address, lists the four addresses as unicast peers and uses automatic participant indices, i.e. the
# setup of docs/cluster.md for networks where multicast does not work.
#
# Usage: scripts/netns-cluster-test.sh path/to/cgpip
# Exits 0 when the job finished, 1 on failure, and 77 (skipped) where network namespaces are not
# permitted (not root, or a container without CAP_SYS_ADMIN).
set -u -o pipefail

CGPIP=${1:?usage: $0 path/to/cgpip}
CGPIP=$(readlink -f "$CGPIP")
[[ -x $CGPIP ]] || { echo "FAIL: $CGPIP is not an executable" >&2; exit 1; }
DOMAIN=${CGPIP_NETNS_DOMAIN:-47}
SUFFIX="$$-$RANDOM"
BR_NS="cgpip-br-$SUFFIX"
NAMES=(srv isl1 isl2 cli)
declare -A NS ADDR
for k in 0 1 2 3; do
  NS[${NAMES[k]}]="cgpip-${NAMES[k]}-$SUFFIX"
  ADDR[${NAMES[k]}]="10.77.0.$((k + 1))"
done

# shellcheck source=scripts/netns-frame.sh
source "$(dirname "$0")/netns-frame.sh"
netns_frame cgpip-netns

# The namespaces; the first `ip netns add` tells whether we may.
# shellcheck source=scripts/netns-hosts.sh
source "$(dirname "$0")/netns-hosts.sh"
make_hosts

# Cyclone DDS: this machine's address only, no multicast, every machine listed as a unicast peer.
write_cyclone_configs 20

"$CGPIP" demo-scenes --out "$WORK/scenes" --train 6 --validation 4 > "$WORK/demo.log" 2>&1 || fail "cgpip demo-scenes"

t0=$SECONDS
start srv "$WORK/server.log" "$CGPIP" server --db "$WORK/jobs.db" --domain "$DOMAIN"
start isl1 "$WORK/island1.log" "$CGPIP" island --threads 1 --cache-mb 64 --domain "$DOMAIN" --name isl1-
start isl2 "$WORK/island2.log" "$CGPIP" island --threads 1 --cache-mb 64 --domain "$DOMAIN" --name isl2-

# A job of a fixed time, not of a budget, since both islands must sync with it: one island alone spends 20,000
# evaluations of these small images in a few seconds, sooner than the other may have found the server.
run cli "$WORK/submit.log" timeout 90 "$CGPIP" submit "$WORK/scenes" --name netns --max-evals 0 --time-limit 10 --graph-length 30 \
  --resize 160x120 --domain "$DOMAIN" --timeout 60 || fail "cgpip submit (exit $?)"
job=$(grep -E '^[0-9]+$' "$WORK/submit.log" | tail -n1)
[[ -n $job ]] || fail "cgpip submit printed no job id"
echo "submitted job $job from ${ADDR[cli]} to the server on ${ADDR[srv]}"

run cli "$WORK/wait.log" timeout 240 "$CGPIP" wait "$job" --domain "$DOMAIN"
rc=$?
[[ $rc == 0 ]] || fail "cgpip wait $job exited with $rc"
run cli "$WORK/status.json" timeout 60 "$CGPIP" status "$job" --json --domain "$DOMAIN" || fail "cgpip status (exit $?)"
status=$(< "$WORK/status.json")
grep -Eq '"state" *: *"done"' <<< "$status" || fail "job $job is not done: $status"
# Both islands, each in its own namespace, joined the server and synced with the job.
for k in 1 2; do
  grep -q "island isl$k-0 joined" "$WORK/server.log" || fail "the server never heard of the island in ${NS[isl$k]}"
done
if command -v sqlite3 > /dev/null; then
  islands=$(sqlite3 "$WORK/jobs.db" "SELECT COUNT(DISTINCT island) FROM syncs WHERE job_id = $job") || fail "sqlite3 $WORK/jobs.db"
  [[ $islands == 2 ]] || fail "job $job synced with $islands islands, not 2"
fi
evals=$(grep -Eo '"evaluations" *: *[0-9]+' <<< "$status" | grep -Eo '[0-9]+$' | head -n1)
echo "OK: job $job done over unicast DDS between 4 namespaces in $((SECONDS - t0)) s ($evals evaluations)"
