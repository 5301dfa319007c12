#!/usr/bin/env bash
# Every YADE test of cemcd: set-up (idempotent), builds, and
#   layout guard, hello plugin, plugin checks, (a) plugin vs standalone,
#   (b) analytic checks (CD and soft DEM), (c) simple shear CD vs soft DEM.
# Exit status non-zero if any fails; a summary with the times at the end.
#   tests/yade/run_all.sh     (root)
# Environment passed to the tests: CEMCD_BIN (host cemcd for (a)),
# CEMCD_LAYOUT_SKIP_SELFTEST=1, CEMCD_YADE_SHEAR_GAMMA / _SIGMA / _CASES ((c)),
# CEMCD_YADE_SKIP="name ..." (skip tests by name: layout_guard hello plugin
# cross_standalone analytic shear_compare).
set -uo pipefail
REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd -P)"
cd "$REPO"
T0=$(date +%s)
fail=0
summary=()
step() { # step NAME CMD...
    local name="$1"; shift
    case " ${CEMCD_YADE_SKIP:-} " in *" $name "*) summary+=("SKIP  $name"); return 0 ;; esac
    local t=$(date +%s)
    echo "=== $name: $*"
    if "$@"; then summary+=("PASS  $name ($(( $(date +%s) - t )) s)")
    else summary+=("FAIL  $name ($(( $(date +%s) - t )) s)"); fail=1; fi
}
step setup scripts/yade/setup_env.sh
step layout_guard tests/yade/test_layout_guard.sh
step hello tests/yade/test_hello_plugin.sh
step plugin tests/yade/test_plugin.sh
step cross_standalone env CEMCD_YADE_NO_BUILD=1 tests/yade/test_cross_standalone.sh
step analytic tests/yade/test_analytic.sh
step shear_compare tests/yade/test_shear_compare.sh
echo "=== summary (total $(( $(date +%s) - T0 )) s)"
printf '  %s\n' "${summary[@]}"
[ $fail = 0 ] && echo "PASS: run_all" || echo "FAIL: run_all"
exit $fail
