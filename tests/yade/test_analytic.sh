#!/usr/bin/env bash
# Cross-check (b): contact dynamics (plugin) and YADE's soft DEM against
# analytic values within 1 %: bond rupture load, rolling threshold of a bonded
# disk, a disk rolling on a wall (tests/yade/analytic_checks.py).
#   tests/yade/test_analytic.sh   (root; the plugin must be built: test_plugin.sh)
set -euo pipefail
REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd -P)"
NAME=test_analytic
LOG="$(mktemp /tmp/cemcd-$NAME.XXXXXX.log)"
result() { echo "$1: $NAME: $2"; [ "$1" = PASS ] && { rm -f "$LOG"; exit 0; }; echo "(log: $LOG)"; exit 1; }
cd "$REPO"
if ! scripts/yade/run_yade.sh --python tests/yade/analytic_checks.py >"$LOG" 2>&1; then
    grep -v '^Using python' "$LOG"; result FAIL "analytic checks failed (see above)"
fi
grep -v '^Using python' "$LOG"
result PASS "$(grep '^PASS' "$LOG" | sed 's/^PASS: analytic_checks: //')"
