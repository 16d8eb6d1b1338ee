#!/usr/bin/env bash
# DDS Security (deploy/security init) on this host, then across two network
# namespaces that discover each other by unicast peers:
#  1. certified services work: a secure echo round trip, a secure loads
#     analysis whose load set a monitor identity reads;
#  2. a participant without a certificate neither discovers (monitor lists
#     nothing), nor reads (no load set, no request reaches a forger), nor
#     writes (its ping gets no answer);
#  3. a monitor identity cannot serve loads (it may not read requests or
#     write replies); a certified loads worker cannot serve panel requests;
#  4. two "workstations" (namespaces A and B, veth, UDP only): B's secure
#     ping is answered by A's secure echo through the unicast peer list; an
#     open participant in B reaches nothing.
set -u
BIN=${FLEXMDO_BIN_DIR:?FLEXMDO_BIN_DIR must point at build/bin}
SRC=${FLEXMDO_SOURCE_DIR:?FLEXMDO_SOURCE_DIR must point at the source tree}
command -v openssl >/dev/null || { echo "FAIL: openssl not found (deploy/setup installs it)"; exit 1; }
command -v ip >/dev/null || { echo "FAIL: ip not found (iproute2; deploy/setup installs it)"; exit 1; }

. "$(dirname "$0")/netns.sh"
netns_begin fs
fail() { echo "FAIL: $*"; for f in "$work"/*.log; do echo "--- $f"; tail -20 "$f"; done; exit 1; }

"$SRC/deploy/security" init "$work/sec" --peers 10.214.0.1,10.214.0.2 --days 2 >"$work/init.log" 2>&1 ||
  fail "deploy/security init failed: $(cat "$work/init.log")"
"$SRC/deploy/security" check "$work/sec" >"$work/check.log" 2>&1 || fail "deploy/security check failed"
# A tampered permissions document must not verify.
cp -r "$work/sec/permissions" "$work/tampered"
sed -i 's/flexmdo\/status/flexmdo\/statuz/' "$work/sec/permissions/monitor.p7s"
"$SRC/deploy/security" check "$work/sec" >"$work/tamper.log" 2>&1 && fail "a tampered permissions file verified"
cp "$work/tampered/monitor.p7s" "$work/sec/permissions/monitor.p7s"

export FLEXMDO_DDS_PROFILES="$SRC/deploy/profiles/qos.xml:$SRC/deploy/profiles/loopback.xml:$work/sec/profiles.xml"

# 1. Certified services.
env FLEXMDO_DDS_PROFILE=flexmdo_secure_echo "$BIN/flexmdo-echo" serve >"$work/echo.log" 2>&1 &
pids+=($!)
env FLEXMDO_DDS_PROFILE=flexmdo_secure_loads "$BIN/flexmdo-loads" serve >"$work/loads.log" 2>&1 &
pids+=($!)
env FLEXMDO_DDS_PROFILE=flexmdo_loopback "$BIN/flexmdo-echo" fault forge >"$work/forger.log" 2>&1 &
forger=$!; pids+=($forger)
timeout 40 env FLEXMDO_DDS_PROFILE=flexmdo_secure_echo "$BIN/flexmdo-echo" ping --count 3 --timeout-s 20 \
  >"$work/ping.log" 2>&1 || fail "the secure echo ping failed"
[ "$(grep -c ': ok$' "$work/ping.log")" -eq 3 ] || fail "secure ping: not 3 of 3 replies ok"
grep -q ' 0 rejected replies' "$work/ping.log" || fail "secure ping: a forged reply reached the client"
timeout 120 env FLEXMDO_DDS_PROFILE=flexmdo_secure_orchestrator "$BIN/flexmdo-loads" request \
  "$SRC/examples/bizjet.yaml" --out "$work/loads-out" --timeout-s 100 >"$work/request.log" 2>&1 ||
  fail "a secure loads request (orchestrator identity) failed"
timeout 30 env FLEXMDO_DDS_PROFILE=flexmdo_secure_monitor "$BIN/flexmdo-monitor" loads --count 1 --timeout-s 20 \
  >"$work/monitor_loads.log" 2>&1
grep -q 'aft_fuselage' "$work/monitor_loads.log" || fail "the monitor identity did not read the load set"
echo "ok: secure echo 3/3, secure loads request, monitor identity reads the load set"

# 2. No certificate: no discovery, no reading, no writing.
timeout 30 env FLEXMDO_DDS_PROFILE=flexmdo_loopback "$BIN/flexmdo-monitor" services --wait-s 3 >"$work/open_services.log" 2>&1
grep -q '^0 live services' "$work/open_services.log" || fail "an open participant discovered the secure services"
timeout 30 env FLEXMDO_DDS_PROFILE=flexmdo_loopback "$BIN/flexmdo-monitor" loads --count 1 --timeout-s 4 >"$work/open_loads.log" 2>&1
grep -q 'aft_fuselage' "$work/open_loads.log" && fail "an open participant read the load set"
timeout 30 env FLEXMDO_DDS_PROFILE=flexmdo_loopback "$BIN/flexmdo-echo" ping --count 1 --timeout-s 3 >"$work/open_ping.log" 2>&1 &&
  fail "an open participant's request was answered"
kill -TERM "$forger"; wait "$forger" 2>/dev/null
grep -q 'answered 0$' "$work/forger.log" || fail "the open forger read secure requests: $(tail -1 "$work/forger.log")"
echo "ok: without a certificate nothing is discovered, read or written (forger saw 0 requests)"

# 3. Identities are held to their permissions.
timeout 20 env FLEXMDO_DDS_PROFILE=flexmdo_secure_monitor "$BIN/flexmdo-loads" serve >"$work/monitor_serves.log" 2>&1 &&
  fail "a monitor identity could serve loads"
grep -q "could not create a \(reader\|writer\) on topic 'flexmdo/loads/" "$work/monitor_serves.log" ||
  grep -q "could not create a writer on topic 'flexmdo/status'" "$work/monitor_serves.log" ||
  fail "the monitor identity's refusal does not name the topic: $(tail -2 "$work/monitor_serves.log")"
timeout 20 env FLEXMDO_DDS_PROFILE=flexmdo_secure_loads "$BIN/flexmdo-panel-sizer" serve >"$work/loads_panels.log" 2>&1 &&
  fail "a loads identity could serve panel requests"
grep -q "could not create a \(reader\|writer\) on topic 'flexmdo/panel-sizer/" "$work/loads_panels.log" ||
  fail "the loads identity's refusal does not name the panel topic: $(tail -2 "$work/loads_panels.log")"
echo "ok: monitor identity cannot serve loads; loads identity cannot serve panels"

# 4. Two workstations, unicast peers.
for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
netns_link 10.214.0
ip netns exec "$nsa" env FLEXMDO_DDS_PROFILE=flexmdo_secure_net_echo "$BIN/flexmdo-echo" serve >"$work/net_echo.log" 2>&1 &
pids+=($!)
ip netns exec "$nsb" timeout 60 env FLEXMDO_DDS_PROFILE=flexmdo_secure_net_echo "$BIN/flexmdo-echo" ping --count 3 \
  --timeout-s 30 >"$work/net_ping.log" 2>&1 || fail "secure ping from namespace B to A failed"
[ "$(grep -c ': ok$' "$work/net_ping.log")" -eq 3 ] || fail "secure ping B -> A: not 3 of 3 ok"
ip netns exec "$nsb" timeout 30 env FLEXMDO_DDS_PROFILE=flexmdo_secure_net_monitor "$BIN/flexmdo-monitor" services \
  --wait-s 4 >"$work/net_monitor.log" 2>&1
grep -q '^echo .*flexmdo-echo' "$work/net_monitor.log" || fail "the secure monitor in B does not list A's echo"
ip netns exec "$nsb" timeout 30 env FLEXMDO_DDS_PROFILE=flexmdo_network_udp \
  FLEXMDO_DDS_PROFILES="$SRC/deploy/profiles/qos.xml:$SRC/deploy/profiles/network.xml" FLEXMDO_DISCOVERY_SERVER= \
  "$BIN/flexmdo-monitor" services --wait-s 3 >"$work/net_open.log" 2>&1
grep -q '^0 live services' "$work/net_open.log" || fail "an open participant in B discovered A's secure echo"
echo "ok: namespace B reaches A's secure echo through unicast peers (3/3); an open participant in B sees nothing"
echo "PASS"
