# The body of the batch script that scripts/slurm/submit-islands.sh writes; it follows the variables that
# script sets (CGPIP, DOMAIN, WORKDIR, THREADS, CACHE_MB, SERVER_DB, EXTRA_PEERS). It runs on the
# allocation's first node.
#
# Multicast is usually off on HPC networks, so Cyclone DDS is told every node of the allocation (and the
# server's host, when the server runs elsewhere) as a unicast peer, at the address Slurm itself uses for
# that node (NodeAddr), with fixed ports per process (ParticipantIndex auto; see docs/cluster.md).
set -euo pipefail

# The address Slurm reaches a node at, which is the node's name unless slurm.conf gives NodeAddr.
node_addr() {
  local addr
  addr=$(scontrol show node -o "$1" 2> /dev/null | tr ' ' '\n' | sed -n 's/^NodeAddr=//p')
  echo "${addr:-$1}"
}
# An IPv4 address for a name or address, for Cyclone's interface selection.
ipv4_of() {
  if [[ $1 =~ ^[0-9]+(\.[0-9]+){3}$ ]]; then echo "$1"; else getent ahostsv4 "$1" | awk 'NR == 1 { print $1 }'; fi
}

peers=()
for node in $(scontrol show hostnames "$SLURM_JOB_NODELIST"); do peers+=("$(node_addr "$node")"); done
for peer in ${EXTRA_PEERS//,/ }; do peers+=("$peer"); done
mapfile -t peers < <(printf '%s\n' "${peers[@]}" | awk '!seen[$0]++')
peer_xml=""
for peer in "${peers[@]}"; do peer_xml+="<Peer address=\"$peer\"/>"; done

# One Cyclone DDS configuration per node: the peers are the same, the interface is the node's own.
export CGPIP_PEER_XML=$peer_xml
write_dds_config() {  # node name, output file
  local ip interface=""
  ip=$(ipv4_of "$(node_addr "$1")")
  [[ -n $ip ]] && interface="<Interfaces><NetworkInterface address=\"$ip\"/></Interfaces>"
  cat > "$2" << XML
<?xml version="1.0" encoding="UTF-8"?>
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>$interface<AllowMulticast>false</AllowMulticast></General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers>$CGPIP_PEER_XML</Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
XML
}
export -f node_addr ipv4_of write_dds_config

restart=${SLURM_RESTART_COUNT:-0}
echo "cgpip-slurm: job $SLURM_JOB_ID (start $((restart + 1))) on $SLURM_JOB_NUM_NODES node(s): ${peers[*]}"

server_pid=""
step_pid=""
# scancel sends SIGTERM to every process of the job; the trap passes it on in case only this shell got it
# (scancel --batch, or a preemption that signals the batch step), and waits until the islands have left.
leave() {
  echo "cgpip-slurm: stopping"
  [[ -n $step_pid ]] && kill -TERM "$step_pid" 2> /dev/null
  wait "$step_pid" 2> /dev/null
  [[ -n $server_pid ]] && kill -TERM "$server_pid" 2> /dev/null
  wait "$server_pid" 2> /dev/null
  exit 0
}
trap leave TERM INT

if [[ -n $SERVER_DB ]]; then
  write_dds_config "$SLURMD_NODENAME" "$WORKDIR/cyclonedds-server-$SLURM_JOB_ID.xml"
  echo "cgpip-slurm: server on $SLURMD_NODENAME with $SERVER_DB; clients use" \
    "CYCLONEDDS_URI=file://$WORKDIR/cyclonedds-server-$SLURM_JOB_ID.xml"
  CYCLONEDDS_URI="file://$WORKDIR/cyclonedds-server-$SLURM_JOB_ID.xml" \
    "$CGPIP" server --db "$SERVER_DB" --domain "$DOMAIN" &
  server_pid=$!
fi

# One island process per node, as many islands as the task has CPUs. The ids name the Slurm job, the start
# (a requeued job starts again and rejoins under new ids) and the node.
export CGPIP DOMAIN WORKDIR CACHE_MB restart
srun --ntasks-per-node=1 --cpus-per-task="${THREADS}" --kill-on-bad-exit=0 bash -c '
  config="$WORKDIR/cyclonedds-$SLURM_JOB_ID-$SLURMD_NODENAME.xml"
  write_dds_config "$SLURMD_NODENAME" "$config"
  export CYCLONEDDS_URI="file://$config"
  exec "$CGPIP" island --threads "$SLURM_CPUS_PER_TASK" --cache-mb "$CACHE_MB" --domain "$DOMAIN" \
    --name "slurm$SLURM_JOB_ID.$restart-$SLURMD_NODENAME-"' &
step_pid=$!
wait "$step_pid" || true
step_pid=""
[[ -n $server_pid ]] && { kill -TERM "$server_pid" 2> /dev/null; wait "$server_pid" 2> /dev/null; }
exit 0
