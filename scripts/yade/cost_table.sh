#!/usr/bin/env bash
# Wall time of the same simple-shear test (same sample, same strain) with
#  1. the standalone contact dynamics program on the host (cemcd run),
#  2. the same core in YADE (the plugin, scripts/yade/simple_shear.py --json),
#  3. YADE's soft-contact DEM (scripts/yade/soft_dem_shear.py),
# run one after the other (not concurrently), and a markdown table of the
# results (wall times of the confine + shear stages, steps, results).
#   scripts/yade/cost_table.sh PACKING.json OUTDIR [--sigma-star S] [--gamma-max G] [--cohesionless]
#                              [--confine-time T] [--tol T]
# The confinement stops at its equilibrium criterion or after T s of simulated
# time (default 10), the same for the three. CEMCD_BIN: the host binary
# (default: build-yade/host/standalone/cemcd, built from this checkout as
# tests/yade/test_cross_standalone.sh does); the plugin is (re)built first.
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd -P)"
REPO="$(cd "$HERE/../.." && pwd -P)"
[ $# -ge 2 ] || { echo "usage: $0 PACKING.json OUTDIR [--sigma-star S] [--gamma-max G] [--cohesionless]" >&2; exit 2; }
PACK="$(realpath "$1")"; OUT="$(realpath -m "$2")"; shift 2
SIG=0.02; GAM=0.3; COH=(); CT=10; TOL=()
while [ $# -gt 0 ]; do
    case "$1" in
        --sigma-star) SIG="$2"; shift 2 ;;
        --gamma-max) GAM="$2"; shift 2 ;;
        --cohesionless) COH=(--cohesionless); shift ;;
        --confine-time) CT="$2"; shift 2 ;;
        --tol) TOL=(--tol "$2"); shift 2 ;;
        *) echo "unknown option $1" >&2; exit 2 ;;
    esac
done
BIN="${CEMCD_BIN:-}"
if [ -z "$BIN" ]; then
    BIN="$REPO/build-yade/host/standalone/cemcd"
    { cmake -S "$REPO" -B "$REPO/build-yade/host" -DCEMCD_BUILD_TESTS=OFF -DCEMCD_BUILD_BENCH=OFF -DCMAKE_BUILD_TYPE=Release \
        && cmake --build "$REPO/build-yade/host" --target cemcd -j "$(nproc)"; } >/dev/null
fi
[ -x "$BIN" ] || { echo "no $BIN" >&2; exit 1; }
"$HERE/build_plugin.sh" yade_plugin >/dev/null
mkdir -p "$OUT"
rel() { realpath -m --relative-to="$REPO" "$1"; }
cd "$REPO"
/usr/bin/python3 scripts/yade/case_from_packing.py "$PACK" "$OUT/case.toml" --sigma-star "$SIG" --gamma-max "$GAM" \
    --confine-time "$CT" "${COH[@]}" "${TOL[@]}"
t0=$(date +%s.%N)
"$BIN" run "$OUT/case.toml" --out "$OUT/standalone" >"$OUT/standalone.log" 2>&1
t1=$(date +%s.%N)
scripts/yade/run_yade.sh --python scripts/yade/simple_shear.py --json "$(rel "$PACK")" --out "$(rel "$OUT/plugin")" \
    --sigma-star "$SIG" --gamma-max "$GAM" --d-mean disks --max-time "$CT" "${COH[@]}" "${TOL[@]}" >"$OUT/plugin.log" 2>&1
t2=$(date +%s.%N)
scripts/yade/run_yade.sh --python scripts/yade/soft_dem_shear.py --json "$(rel "$PACK")" --out "$(rel "$OUT/softdem")" \
    --sigma-star "$SIG" --gamma-max "$GAM" --max-time "$CT" "${COH[@]}" >"$OUT/softdem.log" 2>&1
t3=$(date +%s.%N)
/usr/bin/python3 - "$OUT" "$t0" "$t1" "$t2" "$t3" "$(nproc)" "$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2)" <<'PY'
import csv, json, sys
out, t0, t1, t2, t3, ncpu, cpu = sys.argv[1], *map(float, sys.argv[2:6]), sys.argv[6], sys.argv[7].strip()
def rows(p):
    return [r for r in csv.DictReader(open(p)) if r['stage'] == 'shear']
sa = json.load(open(f'{out}/standalone/summary.json'))
shear = [s for s in sa['stages'] if s.get('kind') == 'shear'][0]
pl = json.load(open(f'{out}/plugin/summary.json'))
dm = json.load(open(f'{out}/softdem/summary.json'))
rs, rp = rows(f'{out}/standalone/series.csv'), rows(f'{out}/plugin/series.csv')
cols = ['step', 'gamma', 'p_star', 'q_star', 'void_ratio', 'n_contacts', 'n_bonded']
same = len(rs) == len(rp) and all(a[c] == b[c] for a, b in zip(rs, rp) for c in cols)
def v(x):
    return x['value'] if isinstance(x, dict) else x
sa_steps = sum(v(s['steps']) for s in sa['stages'])
print(f'Sample: {pl["n_disks"]} disks, sigma* = {pl["sigma_star"]}, confine + shear to gamma = {pl["gamma_max"]}; '
      f'{ncpu} cores ({cpu}), one thread each, runs one after the other.')
print()
print('| method | steps: confine + shear | wall time (total) | shear: steps, wall time, per step | NLGS sweeps / step | peak q* |')
print('|---|---|---|---|---|---|')
pq = max(float(r['q_star']) for r in rs)
sweeps = v(sa.get('mean_iterations', float('nan')))
print(f'| contact dynamics, standalone `cemcd run` (host, gcc 12) | {sa_steps} | {t1 - t0:.1f} s | '
      f'{v(shear["steps"])} steps, - | {sweeps:.0f} (mean) | {pq:.4g} |')
pst = pl['confine_steps'] + pl['shear_steps']
print(f'| contact dynamics, YADE + libcemcd_yade.so (chroot, gcc 14) | {pst} | {t2 - t1:.1f} s | '
      f'{pl["shear_steps"]}, {pl["wall_time_shear_s"]:.1f} s, {1e3 * pl["wall_time_shear_s"] / pl["shear_steps"]:.2f} ms | '
      f'as standalone | {pl["peak_q_star"]:.4g} |')
dst = dm['confine_steps'] + dm['shear_steps']
print(f'| soft DEM, YADE CohFrictMat (dt = {dm["dt_shear"]:.3g} s, kn = {dm["kn"]:.3g} N/m) | {dst} | {t3 - t2:.1f} s | '
      f'{dm["shear_steps"]}, {dm["wall_time_shear_s"]:.1f} s, {1e3 * dm["wall_time_shear_s"] / dm["shear_steps"]:.3f} ms | - | '
      f'{dm["peak_q_star"]:.4g} |')
print()
print(f'(wall times include start-up: YADE import about 2-3 s; plugin vs standalone series: '
      f'{"identical" if same else "DIFFERENT"} in {len(rs)} shear rows)')
PY
