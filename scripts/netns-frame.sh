# Sourced by the tests that run cgpip on "machines" made of network namespaces (netns-hosts.sh makes them):
# skip and fail, the work folder WORK, and a cleanup on exit that stops what `start` ran, kills whatever else
# runs in the namespaces (CREATED), deletes them and shows the logs of a failed run. Call netns_frame NAME
# first (NAME: the work folder's prefix); `start MACHINE LOG CMD...` runs CMD there in the background with
# the machine's Cyclone DDS configuration, $WORK/cyclonedds-MACHINE.xml (write_cyclone_configs), and `run` does
# so in the foreground.
skip() { echo "SKIP: network namespaces are not permitted here ($1)"; exit 77; }
fail() { echo "FAIL: $*" >&2; exit 1; }

netns_cleanup() {
  local rc=$?
  trap - INT TERM
  for pid in "${PIDS[@]}"; do kill -TERM "$pid" 2> /dev/null; done
  for pid in "${PIDS[@]}"; do
    for _ in $(seq 100); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2> /dev/null
    wait "$pid" 2> /dev/null
  done
  # Whatever still runs in our namespaces was started by this script.
  for ns in "${CREATED[@]}"; do
    for pid in $(ip netns pids "$ns" 2> /dev/null); do kill -KILL "$pid" 2> /dev/null; done
  done
  for ns in "${CREATED[@]}"; do ip netns del "$ns" 2> /dev/null; done
  if [[ $rc != 0 && $rc != 77 ]]; then
    for f in "$WORK"/*.log; do [[ -f $f ]] && { echo "----- $(basename "$f") -----"; tail -n 40 "$f"; }; done >&2
  fi
  rm -rf "$WORK"
  exit "$rc"
}

netns_frame() {
  command -v ip > /dev/null || skip "no ip command (iproute2)"
  [[ $(id -u) == 0 ]] || skip "not root"
  WORK=$(mktemp -d "${TMPDIR:-/tmp}/$1.XXXXXX")
  PIDS=()
  CREATED=()
  trap netns_cleanup EXIT
  trap 'exit 130' INT TERM
}

# The pid is the command's own (ip netns exec and env exec it), so the cleanup can stop it.
start() {
  local name=$1 log=$2
  shift 2
  ip netns exec "${NS[$name]}" env CYCLONEDDS_URI="file://$WORK/cyclonedds-$name.xml" "$@" > "$log" 2>&1 &
  PIDS+=($!)
}
# The same in the foreground, returning its exit status; `wait` lets a signal to this script through at once.
run() {
  start "$@"
  wait "${PIDS[-1]}"
}

# $WORK/cyclonedds-NAME.xml for every machine of NAMES: its own address only, no multicast, every machine listed
# as a unicast peer (without a port a peer is tried at the unicast discovery ports of participant indices
# 0..MaxAutoParticipantIndex). Arguments: MaxAutoParticipantIndex, then extra XML for <Discovery>.
write_cyclone_configs() {
  local max_index=$1 extra=${2:-} peers="" name
  for name in "${NAMES[@]}"; do peers+="<Peer address=\"${ADDR[$name]}\"/>"; done
  for name in "${NAMES[@]}"; do
    cat > "$WORK/cyclonedds-$name.xml" << EOF
<?xml version="1.0" encoding="UTF-8"?>
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface address="${ADDR[$name]}"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>$max_index</MaxAutoParticipantIndex>$extra
      <Peers>$peers</Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
EOF
  done
}
