#!/usr/bin/env bash
# Test: a cemcd-built YADE plugin (yade_plugin/hello) builds in the chroot and
# is loaded by Debian's packaged YADE through the shadow plugin root, both by
# headless `yade -n -x` and by `python3` + `import yade`; without the shadow
# root it must not be visible (proves which mechanism loads it).
#   tests/yade/test_hello_plugin.sh     (root; sets up the chroot if needed)
set -euo pipefail
REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd -P)"
NAME=test_hello_plugin
LOG="$(mktemp /tmp/cemcd-$NAME.XXXXXX.log)"
result() {
    echo "$1: $NAME: $2"
    [ "$1" = PASS ] && { rm -f "$LOG"; exit 0; }
    echo "(log: $LOG)"; exit 1
}
trap 'rc=$?; [ $rc = 0 ] || echo "FAIL: $NAME: aborted (rc=$rc, log: $LOG)"' EXIT
Y="$REPO/scripts/yade"

"$Y/setup_env.sh" || result FAIL "setup_env.sh failed"
"$Y/build_plugin.sh" yade_plugin/hello || result FAIL "plugin build failed"

# 1. yade -n -x with the shadow root.
"$Y/run_yade.sh" yade_plugin/hello/hello_check.py >"$LOG" 2>&1 || { cat "$LOG"; result FAIL "yade -x run failed"; }
grep -q '^CEMCD_HELLO OK' "$LOG" || { cat "$LOG"; result FAIL "yade -x: no OK line"; }
line1="$(grep '^CEMCD_HELLO OK' "$LOG")"; echo "[test] $line1"

# 2. plain python3 + import yade with the shadow root.
"$Y/run_yade.sh" --python yade_plugin/hello/hello_check.py >"$LOG" 2>&1 || { cat "$LOG"; result FAIL "python3 import run failed"; }
grep -q '^CEMCD_HELLO OK' "$LOG" || { cat "$LOG"; result FAIL "python3 import: no OK line"; }
echo "[test] $(grep '^CEMCD_HELLO OK' "$LOG")"

# 3. Control: the packaged YADE alone does not know the class.
"$Y/in_chroot.sh" env -u YADE_PREFIX OMP_NUM_THREADS=1 PYTHONPATH=/usr/lib/x86_64-linux-gnu/yade-double/py \
    python3 -c 'import yade.system; print("HAS_HELLO", "CemcdHelloEngine" in yade.system.childClasses("GlobalEngine"))' \
    >"$LOG" 2>&1 || { cat "$LOG"; result FAIL "control run failed"; }
grep -q '^HAS_HELLO False' "$LOG" || { cat "$LOG"; result FAIL "control: class visible without the shadow root?"; }
echo "[test] control ok: without YADE_PREFIX the class is absent"

trap - EXIT
result PASS "plugin built, loaded and run 5 steps via yade -x and python3 (shadow root)"
