#!/usr/bin/env bash
# Cross-check (c): a small cohesionless and a small cemented simple-shear test
# (196 disks, tests/yade/data/) with contact dynamics (the plugin,
# scripts/yade/simple_shear.py) and YADE's soft DEM (soft_dem_shear.py), the
# two methods run side by side (2 processes). Targets (tests/yade/shear_compare.py):
# steady-state q*/p* within 5 %, solid fraction within 2 %, peak q* within 10 %, or, where a
# target is below the statistical noise of a 196-disk test, within 2 standard errors (see shear_compare.py).
#   tests/yade/test_shear_compare.sh      (root; the plugin must be built)
# CEMCD_YADE_SHEAR_GAMMA (default 0.8), _GAMMA_FROM (steady state from, 0.3), _CD_TOL (NLGS tol, 1e-5),
# CEMCD_YADE_SHEAR_SIGMA (sigma*, 0.1),
# CEMCD_YADE_SHEAR_CASES ("cohesionless cemented"), CEMCD_YADE_SHEAR_CONFINE_TIME (s, 10).
# CEMCD_YADE_SHEAR_REPORT_ONLY=1: print the tables, exit 0 unless a run failed
# (the targets are then reported, not enforced; the default enforces them).
set -uo pipefail
REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd -P)"
NAME=test_shear_compare
cd "$REPO"
G="${CEMCD_YADE_SHEAR_GAMMA:-0.8}"
GF="${CEMCD_YADE_SHEAR_GAMMA_FROM:-0.3}"
# Contact dynamics converged to tol 1e-5 (tol_max 1e-3): at the studies' 1e-4 the steady q*/p* of this
# cohesionless test is 0.33 against 0.25 at 1e-5 and 0.26 for the soft DEM (gamma 0.3-1.2; see yade_plugin/README.md).
CDTOL="${CEMCD_YADE_SHEAR_CD_TOL:-1e-5}"
S="${CEMCD_YADE_SHEAR_SIGMA:-0.1}"
CASES="${CEMCD_YADE_SHEAR_CASES:-cohesionless cemented}"
# Confinement: to the equilibrium criterion of the stage, or this much simulated time.
MT="${CEMCD_YADE_SHEAR_CONFINE_TIME:-10}"
OUT=build-yade/tests/shear_compare
rm -rf "$OUT"; mkdir -p "$OUT"
fail=0; report=()
for c in $CASES; do
    P=tests/yade/data/packing_${c}_196.json
    flag=(); [ "$c" = cohesionless ] && flag=(--cohesionless)
    echo "[test] $c: contact dynamics and soft DEM, sigma* = $S, gamma up to $G (side by side)"
    scripts/yade/run_yade.sh --python scripts/yade/simple_shear.py --json "$P" --out "$OUT/$c/cd" --sigma-star "$S" \
        --gamma-max "$G" --gamma-from "$GF" --row-gamma 0.001 --max-time "$MT" --tol "$CDTOL" --max-iter 5000 "${flag[@]}" \
        >"$OUT/$c.cd.log" 2>&1 &
    p1=$!
    scripts/yade/run_yade.sh --python scripts/yade/soft_dem_shear.py --json "$P" --out "$OUT/$c/dem" --sigma-star "$S" \
        --gamma-max "$G" --gamma-from "$GF" --row-gamma 0.001 --max-time "$MT" "${flag[@]}" >"$OUT/$c.dem.log" 2>&1 &
    p2=$!
    wait $p1; r1=$?
    wait $p2; r2=$?
    if [ $r1 != 0 ] || [ $r2 != 0 ]; then
        tail -n 20 "$OUT/$c.cd.log" "$OUT/$c.dem.log"
        echo "FAIL: $NAME: $c: a run failed (cd rc=$r1, dem rc=$r2)"; fail=1; runfail=1; continue
    fi
    grep -h '^\[' "$OUT/$c.cd.log" "$OUT/$c.dem.log"
    /usr/bin/python3 tests/yade/shear_compare.py "$c" "$OUT/$c/cd" "$OUT/$c/dem" | tee "$OUT/$c.compare.md"
    [ "${PIPESTATUS[0]}" = 0 ] || fail=1
done
if [ $fail = 0 ]; then echo "PASS: $NAME: every quantity within its target or, where the target is below the noise, within 2 standard errors ($CASES; tables above)"; exit 0; fi
if [ -n "${CEMCD_YADE_SHEAR_REPORT_ONLY:-}" ] && [ "${runfail:-0}" = 0 ]; then
    echo "REPORT: $NAME: targets not all met (tables above; $OUT); CEMCD_YADE_SHEAR_REPORT_ONLY=1: not a failure"
    exit 0
fi
echo "FAIL: $NAME: targets not met or runs failed (tables above; $OUT)"
exit 1
