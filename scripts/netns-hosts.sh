# Sourced by the tests that build "machines" out of network namespaces: make_hosts joins one namespace per
# name in NAMES, each with the address ADDR[name]/24 on "eth0", through veth pairs on a bridge that lives in
# namespace BR_NS, so nothing touches the host's network. It expects NAMES, NS and ADDR (associative),
# CREATED (what cleanup deletes), WORK, and the caller's skip and fail functions.
make_hosts() {
  local err name ns
  if ! err=$(ip netns add "$BR_NS" 2>&1); then skip "ip netns add: ${err//$'\n'/ }"; fi
  CREATED+=("$BR_NS")
  ip -n "$BR_NS" link add br0 type bridge 2> "$WORK/ip.err" || skip "cannot create a bridge: $(head -n1 "$WORK/ip.err")"
  ip -n "$BR_NS" link set br0 up
  ip -n "$BR_NS" link set lo up
  for name in "${NAMES[@]}"; do
    ns=${NS[$name]}
    ip netns add "$ns" || fail "ip netns add $ns"
    CREATED+=("$ns")
    # One veth pair per machine: "eth0" inside it, "v-NAME" on the bridge.
    ip -n "$BR_NS" link add "v-$name" type veth peer name eth0 netns "$ns" 2> "$WORK/ip.err" ||
      skip "cannot create veth pairs: $(head -n1 "$WORK/ip.err")"
    ip -n "$BR_NS" link set "v-$name" master br0 up
    ip -n "$ns" link set lo up
    ip -n "$ns" addr add "${ADDR[$name]}/24" dev eth0
    ip -n "$ns" link set eth0 up
  done
}
