#!/usr/bin/env bash
# `cmake --install` puts the services in PREFIX/bin and the DDS profiles in
# PREFIX/share/flexmdo/profiles; the installed tree, moved elsewhere, still
# finds its profiles with the source and build trees hidden (a private
# mount namespace mounts an empty tmpfs over the source tree): an echo
# round trip and a loads analysis of a copied case run from there.
set -u
BIN=${FLEXMDO_BIN_DIR:?FLEXMDO_BIN_DIR must point at build/bin}
SRC=${FLEXMDO_SOURCE_DIR:?FLEXMDO_SOURCE_DIR must point at the source tree}
BUILD=$(cd "$BIN/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$BUILD" --prefix "$work/first" >"$work/install.log" 2>&1 ||
  { echo "FAIL: cmake --install failed"; cat "$work/install.log"; exit 1; }
for exe in flexmdo-echo flexmdo-loads flexmdo-panel-sizer flexmdo-section-sizer flexmdo-condensation \
           flexmdo-condensation-beam flexmdo-orchestrator flexmdo-monitor; do
  [ -x "$work/first/bin/$exe" ] || { echo "FAIL: $exe not installed"; exit 1; }
done
[ -f "$work/first/share/flexmdo/profiles/qos.xml" ] || { echo "FAIL: profiles not installed"; exit 1; }
ls "$work/first/bin" | grep -q bench && { echo "FAIL: a benchmark was installed"; exit 1; }
mv "$work/first" "$work/moved"
cp "$SRC/examples/bizjet.yaml" "$work/case.yaml"
command -v unshare >/dev/null || { echo "FAIL: unshare not found (util-linux; deploy/setup installs it)"; exit 1; }
unshare -m bash -c "
  set -u
  mount -t tmpfs none '$SRC' || { echo 'FAIL: could not hide the source tree'; exit 1; }
  [ -e '$SRC/deploy' ] && { echo 'FAIL: source tree still visible'; exit 1; }
  unset FLEXMDO_DDS_PROFILES FLEXMDO_DDS_PROFILE
  '$work/moved/bin/flexmdo-echo' serve >'$work/serve.log' 2>&1 &
  server=\$!
  '$work/moved/bin/flexmdo-echo' ping --count 3 --timeout-s 20 >'$work/ping.log' 2>&1
  rc=\$?
  kill -TERM \$server; wait \$server
  cat '$work/ping.log'
  [ \$rc -eq 0 ] || { echo 'FAIL: ping from the moved tree failed'; cat '$work/serve.log'; exit 1; }
  '$work/moved/bin/flexmdo-orchestrator' check '$work/case.yaml' || { echo 'FAIL: check from the moved tree'; exit 1; }
"
rc=$?
[ $rc -eq 0 ] || exit 1
echo "PASS: installed, moved, source tree hidden: echo 3/3 and a case check from the moved tree"
