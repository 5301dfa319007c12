#!/usr/bin/env bash
# Test: our YADE headers + yade_flags.cmake reproduce the installed YADE's
# class layouts (yade_plugin/layout_guard), and the guard itself detects a
# wrong flag set (self-test: the probe built with -UYADE_MPI must FAIL).
#   tests/yade/test_layout_guard.sh     (root; sets up the chroot if needed)
# CEMCD_LAYOUT_SKIP_SELFTEST=1 skips the self-test (saves one ~1.5 min compile).
set -euo pipefail
REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd -P)"
NAME=test_layout_guard
LOG="$(mktemp /tmp/cemcd-$NAME.XXXXXX.log)"
result() { # result PASS|FAIL message
    echo "$1: $NAME: $2"
    [ "$1" = PASS ] && { rm -f "$LOG"; exit 0; }
    echo "(log: $LOG)"; exit 1
}
trap 'rc=$?; [ $rc = 0 ] || echo "FAIL: $NAME: aborted (rc=$rc, log: $LOG)"' EXIT

"$REPO/scripts/yade/setup_env.sh" || result FAIL "setup_env.sh failed"

# 1. The real check: must pass.
if ! "$REPO/scripts/yade/in_chroot.sh" yade_plugin/layout_guard/check_layout.sh 2>&1 | tee "$LOG"; then
    result FAIL "layout guard reports a problem (see table above)"
fi
summary="$(grep '^LAYOUT GUARD: OK' "$LOG" || true)"
[ -n "$summary" ] || result FAIL "no OK line from check_layout.sh"

# 2. Self-test: a probe without YADE_MPI must be caught (Scene/BodyContainer grow with MPI).
if [ -z "${CEMCD_LAYOUT_SKIP_SELFTEST:-}" ]; then
    echo "[test] self-test: the guard must reject a probe built with -UYADE_MPI"
    if CEMCD_LAYOUT_BUILD=/src/cemcd/build-yade/layout_guard_selftest CEMCD_LAYOUT_EXTRA_CXXFLAGS=-UYADE_MPI \
            "$REPO/scripts/yade/in_chroot.sh" yade_plugin/layout_guard/check_layout.sh >"$LOG.self" 2>&1; then
        cat "$LOG.self"; result FAIL "self-test: a wrong flag set was NOT detected"
    fi
    grep -q 'MISMATCH' "$LOG.self" || { cat "$LOG.self"; result FAIL "self-test failed for another reason than a mismatch"; }
    echo "[test] self-test ok: $(grep -c MISMATCH "$LOG.self") mismatching classes detected: $(awk '/MISMATCH/ {printf "%s ", $1}' "$LOG.self")"
    rm -f "$LOG.self"
fi
trap - EXIT
result PASS "${summary#LAYOUT GUARD: OK: }"
