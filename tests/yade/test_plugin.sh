#!/usr/bin/env bash
# Test: yade_plugin (libcemcd_yade.so) builds in the chroot, loads into YADE and
# passes tests/yade/plugin_checks.py (O.forces = the velocity changes, the
# interactions and utils.getStress, O.save/O.load bit-exact mid-stage, stages).
#   tests/yade/test_plugin.sh        (root; CEMCD_YADE_NO_BUILD=1: skip the build)
set -euo pipefail
REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd -P)"
NAME=test_plugin
LOG="$(mktemp /tmp/cemcd-$NAME.XXXXXX.log)"
result() { echo "$1: $NAME: $2"; [ "$1" = PASS ] && { rm -f "$LOG"; exit 0; }; echo "(log: $LOG)"; exit 1; }
trap 'rc=$?; [ $rc = 0 ] || echo "FAIL: $NAME: aborted (rc=$rc, log: $LOG)"' EXIT
Y="$REPO/scripts/yade"
if [ -z "${CEMCD_YADE_NO_BUILD:-}" ]; then
    "$Y/setup_env.sh" >/dev/null || result FAIL "setup_env.sh failed"
    "$Y/build_plugin.sh" yade_plugin || result FAIL "plugin build failed"
fi
"$Y/run_yade.sh" --python tests/yade/plugin_checks.py build-yade/tests/plugin_checks >"$LOG" 2>&1 || { cat "$LOG"; trap - EXIT; result FAIL "plugin_checks.py failed"; }
grep -v '^Using python' "$LOG"
trap - EXIT
result PASS "$(grep '^PASS' "$LOG" | sed 's/^PASS: plugin_checks: //')"
