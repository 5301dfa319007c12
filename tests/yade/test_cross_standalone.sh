#!/usr/bin/env bash
# Cross-check (a): the plugin against the standalone program on one small
# deterministic case (tests/yade/cross_case.py: 36 disks, bonds, gravity,
# periodic, walls, a fixed disk, a loaded disk; 300 steps): same positions,
# velocities, contact forces to 1e-9 relative. The standalone side is the host's
# `cemcd` (gcc of the host), the plugin side is compiled in the chroot (gcc 14).
#   tests/yade/test_cross_standalone.sh   (root)
# CEMCD_BIN: the host binary to use. Default: build one from this checkout in
# build-yade/host (cmake, the standalone CLI only), so that it is never older
# than the core sources the plugin was compiled from.
set -euo pipefail
REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd -P)"
NAME=test_cross_standalone
LOG="$(mktemp /tmp/cemcd-$NAME.XXXXXX.log)"
result() { echo "$1: $NAME: $2"; [ "$1" = PASS ] && { rm -f "$LOG"; exit 0; }; echo "(log: $LOG)"; exit 1; }
trap 'rc=$?; [ $rc = 0 ] || echo "FAIL: $NAME: aborted (rc=$rc, log: $LOG)"' EXIT
cd "$REPO"
BIN="${CEMCD_BIN:-}"
if [ -z "$BIN" ]; then
    BIN="$REPO/build-yade/host/standalone/cemcd"
    { cmake -S "$REPO" -B "$REPO/build-yade/host" -DCEMCD_BUILD_TESTS=OFF -DCEMCD_BUILD_BENCH=OFF -DCMAKE_BUILD_TYPE=Release \
        && cmake --build "$REPO/build-yade/host" --target cemcd -j "$(nproc)"; } >"$LOG" 2>&1 \
        || { tail -n 30 "$LOG"; trap - EXIT; result FAIL "could not build the host cemcd in build-yade/host"; }
fi
[ -x "$BIN" ] || { trap - EXIT; result FAIL "no standalone binary $BIN"; }
newest="$(ls -t standalone/src/*.cpp standalone/src/*.hpp standalone/include/cemcd/*.hpp | head -n 1)"
if [ "$newest" -nt "$BIN" ]; then
    trap - EXIT; result FAIL "$BIN is older than $newest: rebuild it (results would differ)"
fi
# The plugin must be compiled from the same core sources (make is incremental).
if [ -z "${CEMCD_YADE_NO_BUILD:-}" ]; then
    scripts/yade/build_plugin.sh yade_plugin >"$LOG" 2>&1 || { cat "$LOG"; trap - EXIT; result FAIL "plugin build failed"; }
fi
SO=build-yade/yade-prefix/lib/x86_64-linux-gnu/yade-double/cemcd/libcemcd_yade.so
[ -e "$SO" ] && ! [ "$newest" -nt "$SO" ] || { trap - EXIT; result FAIL "$SO is missing or older than $newest"; }
echo "[test] standalone: $BIN ($(g++ --version | head -n 1))"
# Both rupture measures (contact.rupture; the plugin's bondRupture).
for RUPTURE in displacement plastic; do
    D=build-yade/tests/cross-$RUPTURE
    rm -rf "$D"; mkdir -p "$D"
    /usr/bin/python3 tests/yade/cross_case.py "$D/case.toml" 300 "$RUPTURE"
    "$BIN" run "$D/case.toml" --out "$D/standalone" >"$LOG" 2>&1 || { cat "$LOG"; trap - EXIT; result FAIL "cemcd run failed ($RUPTURE)"; }
    scripts/yade/run_yade.sh --python tests/yade/cross_standalone.py "$D" >"$LOG" 2>&1 || { cat "$LOG"; trap - EXIT; result FAIL "plugin differs from the standalone ($RUPTURE; see above)"; }
    grep '^\[cross\]' "$LOG"
    passed="$(grep '^PASS' "$LOG" | sed 's/^PASS: cross_standalone: //')"
done
trap - EXIT
result PASS "$passed, both rupture measures (host $(g++ -dumpfullversion) vs chroot gcc 14)"
