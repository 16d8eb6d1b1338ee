#!/usr/bin/env bash
# Fast DDS (flexmdo) <-> Cyclone DDS on loopback:
#  1. flexmdo-echo publishes an 8 MB MatrixSnapshot (TRANSIENT_LOCAL); the
#     Cyclone peer joins later and must receive it with the same checksum;
#  2. the Cyclone peer calls flexmdo-echo serve and must get the right reply.
set -u
peer=${1:?path of cyclone_peer}
BIN=${FLEXMDO_BIN_DIR:?}
pids=()
trap 'for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done; wait' EXIT
log=$(mktemp -d)

"$BIN/flexmdo-echo" publish-matrices --dofs 724 --id interop --hold-s 60 >"$log/pub.txt" 2>&1 &
pids+=($!)
for _ in $(seq 100); do grep -q published "$log/pub.txt" && break; sleep 0.1; done
sleep 1
timeout 60 "$peer" snapshot 30 >"$log/snap.txt" 2>&1; rc=$?
cat "$log/pub.txt" "$log/snap.txt"
[ $rc -eq 0 ] || { echo "FAIL: Cyclone did not receive the Fast DDS snapshot intact (rc $rc)"; exit 1; }
want=$(grep -o 'checksum [0-9]*' "$log/pub.txt" | head -1 | awk '{print $2}')
got=$(grep -o 'checksum [0-9]*' "$log/snap.txt" | head -1 | awk '{print $2}')
[ "$want" = "$got" ] || { echo "FAIL: checksum $got, published $want"; exit 1; }

"$BIN/flexmdo-echo" serve >"$log/serve.txt" 2>&1 &
pids+=($!)
timeout 60 "$peer" echo 30 >"$log/echo.txt" 2>&1; rc=$?
cat "$log/echo.txt"
[ $rc -eq 0 ] || { echo "FAIL: Cyclone client got no correct reply from flexmdo-echo (rc $rc)"; cat "$log/serve.txt"; exit 1; }
echo "PASS: Cyclone DDS read an 8 MB Fast DDS state sample as a late joiner and called a flexmdo service"
