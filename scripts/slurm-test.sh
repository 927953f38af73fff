#!/usr/bin/env bash
# Islands on a real Slurm: munged, slurmctld and slurmd from Debian's packages run on this machine, inside a
# network namespace of their own (one veth address, 10.78.0.1), with a slurm.conf written here for one node
# of 2 CPUs. The islands go through scripts/slurm/submit-islands.sh, the server runs beside Slurm as it would
# on a login node, and the test then:
#   1. waits until both islands of the Slurm job have joined the server;
#   2. submits a job and waits until it is done, with syncs from the Slurm islands in the SQLite file;
#   3. requeues the Slurm job (as a preemption does) and waits until the islands rejoin under new ids, and
#      a second job is done by them;
#   4. cancels the Slurm job with scancel and checks that the islands stopped on SIGTERM and left the server;
#   5. submits islands with the server inside the allocation (--server DB) and has them do a job.
#
# Usage: scripts/slurm-test.sh path/to/cgpip
# Exits 0 on success, 1 on failure, 77 (skipped, with the reason) where Slurm cannot start here: not root,
# Slurm or munge not installed (scripts/install-deps.sh installs them), or no network namespaces.
set -u -o pipefail

CGPIP=$(readlink -f "${1:?usage: $0 path/to/cgpip}")
[[ -x $CGPIP ]] || { echo "FAIL: $CGPIP is not an executable" >&2; exit 1; }
HERE=$(cd "$(dirname "$0")" && pwd)
DOMAIN=${CGPIP_SLURM_DOMAIN:-55}
ADDR=10.78.0.1
NODE=cgpipnode1
NS="cgpip-slurm-$$"

skip() { echo "SKIP: Slurm cannot start here: $1"; exit 77; }
fail() { echo "FAIL: $*" >&2; exit 1; }
[[ $(id -u) == 0 ]] || skip "not root (slurmd runs jobs as their users)"
for tool in munged slurmctld slurmd sbatch scontrol squeue scancel sinfo sqlite3 ip; do
  command -v "$tool" > /dev/null || skip "no $tool (scripts/install-deps.sh installs slurm-wlm, munge and sqlite3)"
done

WORK=$(mktemp -d "${TMPDIR:-/tmp}/cgpip-slurm.XXXXXX")
chmod 755 "$WORK"
PIDS=()
NS_MADE=0
cleanup() {
  local rc=$?
  trap - INT TERM
  for pid in "${PIDS[@]}"; do kill -TERM "$pid" 2> /dev/null; done
  for f in slurmd.pid slurmctld.pid munge/munged.pid; do
    [[ -f $WORK/$f ]] && kill -TERM "$(cat "$WORK/$f")" 2> /dev/null
  done
  if ((NS_MADE)); then
    sleep 1
    # Whatever still runs in the namespace was started by this script: slurmstepd, islands.
    for pid in $(ip netns pids "$NS" 2> /dev/null); do kill -KILL "$pid" 2> /dev/null; done
    ip netns del "$NS" 2> /dev/null
  fi
  if [[ $rc != 0 && $rc != 77 ]]; then
    for f in "$WORK"/*.log "$WORK"/slurm/*.out; do
      [[ -f $f ]] && { echo "----- $(basename "$f") -----"; tail -n 30 "$f"; }
    done >&2
  fi
  rm -rf "$WORK"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# Slurm's own name lookups need an address other than loopback (getaddrinfo with AI_ADDRCONFIG), hence the
# veth pair, both ends inside the namespace.
if ! err=$(ip netns add "$NS" 2>&1); then skip "ip netns add: ${err//$'\n'/ }"; fi
NS_MADE=1
ip -n "$NS" link set lo up
ip -n "$NS" link add cgpip0 type veth peer name cgpip1 2> "$WORK/ip.err" || skip "no veth pairs: $(head -n1 "$WORK/ip.err")"
ip -n "$NS" addr add "$ADDR/24" dev cgpip0
ip -n "$NS" link set cgpip0 up
ip -n "$NS" link set cgpip1 up
in_ns() { ip netns exec "$NS" "$@"; }

# munge: a key of our own and a socket of our own, so a munged already on the machine is not touched.
mkdir -p "$WORK/munge" "$WORK/state" "$WORK/spool" "$WORK/slurm"
chmod 700 "$WORK/munge"
head -c 1024 /dev/urandom > "$WORK/munge/munge.key"
chmod 600 "$WORK/munge/munge.key"
in_ns munged --force --socket="$WORK/munge/socket" --key-file="$WORK/munge/munge.key" \
  --pid-file="$WORK/munge/munged.pid" --log-file="$WORK/munge.log" --seed-file="$WORK/munge/seed" ||
  skip "munged did not start: $(tail -n1 "$WORK/munge.log" 2> /dev/null)"

# slurmd needs a cgroup plugin even when, as here, neither process tracking nor tasks use cgroups.
case $(stat -fc %T /sys/fs/cgroup 2> /dev/null) in
  cgroup2fs) echo "CgroupPlugin=cgroup/v2" > "$WORK/cgroup.conf" ;;
  *) printf 'CgroupPlugin=cgroup/v1\nCgroupAutomount=no\n' > "$WORK/cgroup.conf" ;;
esac
cat > "$WORK/slurm.conf" << CONF
ClusterName=cgpiptest
SlurmctldHost=$(hostname -s)($ADDR)
SlurmctldPort=16817
SlurmdPort=16818
AuthType=auth/munge
AuthInfo=socket=$WORK/munge/socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$WORK/state
SlurmdSpoolDir=$WORK/spool
SlurmctldPidFile=$WORK/slurmctld.pid
SlurmdPidFile=$WORK/slurmd.pid
SlurmctldLogFile=$WORK/slurmctld.log
SlurmdLogFile=$WORK/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
KillWait=15
NodeName=$NODE NodeAddr=$ADDR CPUs=2 RealMemory=1000 State=UNKNOWN
PartitionName=cgpip Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$WORK/slurm.conf"
in_ns slurmctld -f "$SLURM_CONF" -i || skip "slurmctld did not start: $(tail -n1 "$WORK/slurmctld.log" 2> /dev/null)"
in_ns slurmd -f "$SLURM_CONF" -N "$NODE" || skip "slurmd did not start: $(grep error "$WORK/slurmd.log" | tail -n1)"
state=""
for _ in $(seq 60); do
  state=$(in_ns sinfo -h -n "$NODE" -o %T 2> /dev/null)
  [[ $state == idle ]] && break
  sleep 0.5
done
[[ $state == idle ]] || skip "node $NODE is '${state:-unknown}', not idle: $(tail -n1 "$WORK/slurmd.log")"
echo "slurm: partition $(in_ns sinfo -h -o '%P: %D node(s), %c CPUs, %T: %N')"

# The server, on this "login node": its DDS peers are the allocation's node.
cat > "$WORK/cyclonedds.xml" << XML
<?xml version="1.0" encoding="UTF-8"?>
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General><Interfaces><NetworkInterface address="$ADDR"/></Interfaces><AllowMulticast>false</AllowMulticast></General>
    <Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers><Peer address="$ADDR"/></Peers></Discovery>
  </Domain>
</CycloneDDS>
XML
client() { in_ns env CYCLONEDDS_URI="file://$WORK/cyclonedds.xml" "$@"; }
"$CGPIP" demo-scenes --out "$WORK/scenes" --train 6 --validation 4 > "$WORK/demo.log" 2>&1 || fail "cgpip demo-scenes"
client "$CGPIP" server --db "$WORK/jobs.db" --domain "$DOMAIN" > "$WORK/server.log" 2>&1 &
PIDS+=($!)

t0=$SECONDS
sjob=$(in_ns bash "$HERE/slurm/submit-islands.sh" --nodes 1 --cpus-per-task 2 --cache-mb 64 --domain "$DOMAIN" \
  --server-host "$ADDR" --cgpip "$CGPIP" --workdir "$WORK/slurm" 2> "$WORK/submit-islands.log") ||
  fail "submit-islands.sh: $(cat "$WORK/submit-islands.log")"
echo "slurm: submitted the islands as Slurm job $sjob"
SOUT="$WORK/slurm/slurm-$sjob.out"

# Waits up to $1 seconds for the extended regular expression $2 in file $3.
wait_for() {
  local until=$((SECONDS + $1))
  while ((SECONDS < until)); do
    grep -Eq "$2" "$3" 2> /dev/null && return 0
    sleep 0.5
  done
  return 1
}
islands_of_start() {  # waits until both islands of start $1 of the Slurm job have joined the server
  for k in 0 1; do
    wait_for 90 "island slurm$sjob\.$1-$NODE-$k joined" "$WORK/server.log" ||
      fail "island slurm$sjob.$1-$NODE-$k (start $1) never joined; squeue: $(in_ns squeue -h -j "$sjob" -o '%T %r')"
  done
  echo "slurm: start $1 of Slurm job $sjob: islands slurm$sjob.$1-$NODE-0 and -1 joined the server ($((SECONDS - t0)) s)"
}
run_job() {  # submits a small job named $1, waits until it is done and prints its id
  local out job
  out=$(client timeout 90 "$CGPIP" submit "$WORK/scenes" --name "$1" --max-evals 6000 --graph-length 30 \
    --resize 160x120 --domain "$DOMAIN" --timeout 60 2>> "$WORK/client.log") || fail "cgpip submit $1 (exit $?)"
  job=$(grep -E '^[0-9]+$' <<< "$out" | tail -n1)
  [[ -n $job ]] || fail "cgpip submit printed no job id"
  client timeout 240 "$CGPIP" wait "$job" --domain "$DOMAIN" >> "$WORK/client.log" 2>&1 || fail "cgpip wait $job (exit $?)"
  client timeout 60 "$CGPIP" status "$job" --json --domain "$DOMAIN" > "$WORK/status.json" 2>> "$WORK/client.log" ||
    fail "cgpip status $job"
  grep -Eq '"state" *: *"done"' "$WORK/status.json" || fail "job $job is not done: $(cat "$WORK/status.json")"
  echo "$job"
}
synced_islands() {  # the islands that synced with job $1, as the SQLite file keeps them
  sqlite3 "$WORK/jobs.db" "SELECT DISTINCT island FROM syncs WHERE job_id = $1 ORDER BY island" | tr '\n' ' '
}

islands_of_start 0
job1=$(run_job slurm-first) || exit 1
echo "slurm: job $job1 done; it synced with: $(synced_islands "$job1")"
[[ $(synced_islands "$job1") == *"slurm$sjob.0-$NODE-"* ]] || fail "job $job1 has no syncs from the Slurm islands"

# A requeue is what preemption with PreemptMode=REQUEUE does: the job is stopped and started again.
# Slurm holds a requeued job back for a while (reason BeginTime); an operator may release it at once.
in_ns scontrol requeue "$sjob" || fail "scontrol requeue $sjob"
echo "slurm: scontrol requeue $sjob"
wait_for 60 "island slurm$sjob\.0-$NODE-0 lost" "$WORK/server.log" || fail "the islands of start 0 did not leave on requeue"
# The release only takes once the job is pending again and its node has finished killing the old start: a
# job started while slurmd still cleans up after it is killed at once ("Job credential revoked") and not
# requeued. The node is then idle, no longer completing.
for _ in $(seq 60); do
  state=$(in_ns squeue -h -j "$sjob" -o %T:%r 2> /dev/null)
  [[ $state == RUNNING:* ]] && break
  node_state=$(in_ns sinfo -h -n "$NODE" -o %T 2> /dev/null)
  [[ $state == PENDING:BeginTime && $node_state == idle ]] && in_ns scontrol update JobId="$sjob" StartTime=now
  sleep 1
done
islands_of_start 1
job2=$(run_job slurm-after-requeue) || exit 1
echo "slurm: job $job2 done; it synced with: $(synced_islands "$job2")"
[[ $(synced_islands "$job2") == *"slurm$sjob.1-$NODE-"* ]] || fail "job $job2 has no syncs from the requeued islands"

in_ns scancel "$sjob" || fail "scancel $sjob"
echo "slurm: scancel $sjob"
for k in 0 1; do
  wait_for 60 "island slurm$sjob\.1-$NODE-$k lost" "$WORK/server.log" || fail "island slurm$sjob.1-$NODE-$k did not leave"
done
for _ in $(seq 60); do
  [[ -z $(in_ns squeue -h -j "$sjob" 2> /dev/null) ]] && break
  sleep 0.5
done
[[ -z $(in_ns squeue -h -j "$sjob" 2> /dev/null) ]] || fail "Slurm job $sjob still queued: $(in_ns squeue -h -j "$sjob")"
left=0
for pid in $(ip netns pids "$NS"); do
  [[ $(tr '\0' ' ' < "/proc/$pid/cmdline" 2> /dev/null) == *"cgpip island"* ]] && left=$((left + 1))
done
((left == 0)) || fail "$left island processes still run after scancel"
grep -q "stopping after" "$SOUT" || fail "the island process did not stop cleanly on SIGTERM"
echo "slurm: the islands left the server after scancel; the island log says: $(grep -o 'stopping after.*' "$SOUT" | tail -n1)"

# The server inside the allocation (--server DB), on a domain of its own: islands and server in one Slurm job,
# the client outside it using the configuration the job wrote.
domain2=$((DOMAIN + 1))
sjob2=$(in_ns bash "$HERE/slurm/submit-islands.sh" --nodes 1 --cpus-per-task 2 --cache-mb 64 --domain "$domain2" \
  --server "$WORK/slurm/jobs.db" --cgpip "$CGPIP" --workdir "$WORK/slurm" 2>> "$WORK/submit-islands.log") ||
  fail "submit-islands.sh --server: $(cat "$WORK/submit-islands.log")"
SOUT2="$WORK/slurm/slurm-$sjob2.out"
wait_for 60 "island slurm$sjob2\.0-$NODE-1 joined" "$SOUT2" || fail "the islands never joined the server of Slurm job $sjob2"
config2="$WORK/slurm/cyclonedds-server-$sjob2.xml"
[[ -f $config2 ]] || fail "Slurm job $sjob2 wrote no $config2"
out=$(in_ns env CYCLONEDDS_URI="file://$config2" timeout 90 "$CGPIP" submit "$WORK/scenes" --name in-allocation \
  --max-evals 6000 --graph-length 30 --resize 160x120 --domain "$domain2" --timeout 60 2>> "$WORK/client.log") ||
  fail "cgpip submit to the server in Slurm job $sjob2"
job3=$(grep -E '^[0-9]+$' <<< "$out" | tail -n1)
in_ns env CYCLONEDDS_URI="file://$config2" timeout 240 "$CGPIP" wait "$job3" --domain "$domain2" >> "$WORK/client.log" 2>&1 ||
  fail "cgpip wait $job3 on the server in Slurm job $sjob2"
in_ns scancel "$sjob2" || fail "scancel $sjob2"
wait_for 60 "cgpip server: stopping" "$SOUT2" || fail "the server in Slurm job $sjob2 did not stop cleanly on scancel"
[[ $(sqlite3 "$WORK/slurm/jobs.db" "SELECT state FROM jobs WHERE id = $job3") == done ]] ||
  fail "job $job3 is not done in $WORK/slurm/jobs.db"
echo "slurm: Slurm job $sjob2 ran the server and the islands on its node: job $job3 done, in its database after scancel"
echo "OK: islands on Slurm joined, did 3 jobs, rejoined after a requeue and left on scancel ($((SECONDS - t0)) s)"
