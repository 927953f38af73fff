#!/usr/bin/env bash
# Two cgpip servers on one DDS domain that cannot see each other at start, as across a network partition:
# "machines" a and b (network namespaces, 10.78.0.1-2/24 on a bridge in a third namespace), b's link down.
# Server A starts on a, server B (the newer) on b; each serves alone. Then b's link comes up, the partition
# heals, and the servers find each other: B must step down (exit with an error naming the older server) while
# A serves on. The case of two servers started together is a unit test (tests/transport/test_dds_cluster.cpp).
#
# Usage: scripts/netns-partition-test.sh path/to/cgpip
# Exits 0 when B stepped down and A served on, 1 on failure, 77 (skipped) where network namespaces are not
# permitted (not root, or a container without CAP_SYS_ADMIN).
set -u -o pipefail

CGPIP=${1:?usage: $0 path/to/cgpip}
CGPIP=$(readlink -f "$CGPIP")
[[ -x $CGPIP ]] || { echo "FAIL: $CGPIP is not an executable" >&2; exit 1; }
DOMAIN=${CGPIP_NETNS_DOMAIN:-59}
SUFFIX="$$-$RANDOM"
BR_NS="cgpip-pbr-$SUFFIX"
NAMES=(a b)
declare -A NS ADDR
for k in 0 1; do
  NS[${NAMES[k]}]="cgpip-p${NAMES[k]}-$SUFFIX"
  ADDR[${NAMES[k]}]="10.78.0.$((k + 1))"
done

# shellcheck source=scripts/netns-frame.sh
source "$(dirname "$0")/netns-frame.sh"
netns_frame cgpip-partition

# shellcheck source=scripts/netns-hosts.sh
source "$(dirname "$0")/netns-hosts.sh"
make_hosts

# Unicast discovery between the two, as docs/cluster.md sets it up without multicast. Cyclone repeats its
# participant announcements every SPDPInterval (30 s by default); 1 s here, so that the healed partition is
# found within the test's time.
write_cyclone_configs 10 "<SPDPInterval>1s</SPDPInterval>"

alive() { kill -0 "$1" 2> /dev/null; }

# The partition: b's side of the bridge is down.
ip -n "$BR_NS" link set v-b down || fail "cannot take b's link down"

start a "$WORK/server-a.log" "$CGPIP" server --db "$WORK/a.db" --domain "$DOMAIN"
pid_a=${PIDS[-1]}
sleep 2
start b "$WORK/server-b.log" "$CGPIP" server --db "$WORK/b.db" --domain "$DOMAIN"
pid_b=${PIDS[-1]}
# Both serve alone for a while: neither can see the other.
sleep 6
alive "$pid_a" || fail "server A ended while partitioned"
alive "$pid_b" || fail "server B ended while partitioned"
grep -q "stepped down" "$WORK/server-a.log" "$WORK/server-b.log" && fail "a server stepped down before the partition healed"
echo "partitioned: both servers serve alone (A on ${ADDR[a]} since 8 s, B on ${ADDR[b]} since 6 s)"

ip -n "$BR_NS" link set v-b up || fail "cannot bring b's link up"
t_heal=$SECONDS
while alive "$pid_b" && ((SECONDS - t_heal < 90)); do sleep 0.5; done
alive "$pid_b" && fail "server B still serves $((SECONDS - t_heal)) s after the partition healed"
wait "$pid_b"
rc_b=$?
[[ $rc_b != 0 ]] || fail "server B stepped down with exit status 0, not an error"
grep -q "an older cgpip server serves this DDS domain" "$WORK/server-b.log" ||
  fail "server B ended without saying that an older server serves the domain"
grep -q "$WORK/a.db" "$WORK/server-b.log" || fail "server B's message does not name the older server's database"
sleep 2
alive "$pid_a" || fail "server A ended after the partition healed; the older server must serve on"
grep -q "stepped down" "$WORK/server-a.log" && fail "server A stepped down, though it is the older"
echo "OK: $((SECONDS - t_heal)) s after the partition healed, the newer server stepped down (exit $rc_b) and the older serves on"
