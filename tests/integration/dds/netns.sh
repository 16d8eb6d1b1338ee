# Sourced by the multi-workstation tests: two "workstations" on one machine.
#   netns_begin TAG        sets nsa, nsb, work (a temporary folder) and pids
#                          (append the background processes to stop), and
#                          stops, removes and cleans all of it on exit
#   netns_link SUBNET      creates namespaces A and B joined by a veth pair:
#                          A is SUBNET.1, B is SUBNET.2 (e.g. 10.213.0); fails
#                          the test (never skips) when the kernel refuses
netns_begin() {
  tag="$1$$"
  nsa="${tag}a"; nsb="${tag}b"
  work=$(mktemp -d)
  pids=()
  trap netns_cleanup EXIT
}
netns_cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  sleep 0.5
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done
  ip netns del "$nsa" 2>/dev/null
  ip netns del "$nsb" 2>/dev/null
  rm -rf "$work"
}
netns_link() {
  local subnet=$1
  if ! ip netns add "$nsa" 2>"$work/netns.err"; then
    echo "FAIL: the kernel refused a network namespace (run as root; deploy/test does): $(cat "$work/netns.err")"; exit 1
  fi
  ip netns add "$nsb" || { echo "FAIL: second namespace refused"; exit 1; }
  ip link add "${tag}va" type veth peer name "${tag}vb" || { echo "FAIL: veth refused"; exit 1; }
  ip link set "${tag}va" netns "$nsa"
  ip link set "${tag}vb" netns "$nsb"
  ip -n "$nsa" addr add "$subnet.1/24" dev "${tag}va"
  ip -n "$nsb" addr add "$subnet.2/24" dev "${tag}vb"
  for ns in "$nsa" "$nsb"; do ip -n "$ns" link set lo up; done
  ip -n "$nsa" link set "${tag}va" up
  ip -n "$nsb" link set "${tag}vb" up
}
