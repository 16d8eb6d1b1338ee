#!/usr/bin/env bash
# Two "workstations" on one machine: network namespaces A and B joined by a
# veth pair (10.213.0.1 and 10.213.0.2, addresses that exist only inside the
# two namespaces). A runs the Fast DDS discovery server and flexmdo-echo
# serve; B runs flexmdo-echo ping. Discovery goes only through the server
# (no multicast), data over UDP (no SHM, which namespaces share).
# A kernel that refuses namespaces fails the test (it is never skipped).
set -u
BIN=${FLEXMDO_BIN_DIR:?FLEXMDO_BIN_DIR must point at build/bin}
SRC=${FLEXMDO_SOURCE_DIR:?FLEXMDO_SOURCE_DIR must point at the source tree}
command -v fast-discovery-server >/dev/null ||
  { echo "FAIL: fast-discovery-server not found (Debian package fastdds-tools; deploy/setup installs it)"; exit 1; }

. "$(dirname "$0")/netns.sh"
netns_begin fx
netns_link 10.213.0

export FLEXMDO_DDS_PROFILES="$SRC/deploy/profiles/qos.xml:$SRC/deploy/profiles/network.xml"
export FLEXMDO_DDS_PROFILE=flexmdo_network_udp
export FLEXMDO_DISCOVERY_SERVER=10.213.0.1:11811

ip netns exec "$nsa" "$BIN/flexmdo-echo" serve >"$work/serve.log" 2>&1 &
pids+=($!)
# Without the server nothing may be found: proves there is no multicast fallback.
if ip netns exec "$nsb" timeout 30 "$BIN/flexmdo-echo" ping --count 1 --timeout-s 3 >"$work/ping0.log" 2>&1; then
  echo "FAIL: B reached A before the discovery server ran (multicast discovery leaked?)"
  cat "$work/ping0.log"; exit 1
fi
grep -q "no service 'echo'" "$work/ping0.log" ||
  { echo "FAIL: unexpected message without a server:"; cat "$work/ping0.log"; exit 1; }
ip netns exec "$nsa" fast-discovery-server -i 0 -l 10.213.0.1 -p 11811 >"$work/ds.log" 2>&1 &
pids+=($!)
ip netns exec "$nsb" timeout 60 "$BIN/flexmdo-echo" ping --count 3 --timeout-s 20 >"$work/ping.log" 2>&1
rc=$?
echo "--- ping (namespace B, 10.213.0.2)"; cat "$work/ping.log"
echo "--- serve (namespace A, 10.213.0.1)"; cat "$work/serve.log"
if [ $rc -ne 0 ]; then echo "FAIL: ping exited $rc"; echo "--- discovery server"; cat "$work/ds.log"; exit 1; fi
n=$(grep -c ': ok$' "$work/ping.log")
[ "$n" -eq 3 ] || { echo "FAIL: $n of 3 replies ok"; exit 1; }
# A monitor on "workstation" B sees the service on A through the server.
ip netns exec "$nsb" timeout 30 "$BIN/flexmdo-monitor" services --wait-s 4 >"$work/monitor.log" 2>&1
echo "--- monitor (namespace B)"; cat "$work/monitor.log"
grep -q "^echo .*flexmdo-echo" "$work/monitor.log" ||
  { echo "FAIL: the monitor in namespace B does not list flexmdo-echo of namespace A"; exit 1; }
echo "PASS: 3 requests from namespace B answered by the service in namespace A through the discovery server; a monitor in B lists it"
