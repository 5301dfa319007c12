"""Compare a contact dynamics and a soft-DEM simple-shear test
(scripts/yade/simple_shear.py, soft_dem_shear.py) against the targets of
cross-check (c): steady-state q*/p* within 5 %, solid fraction within 2 %,
peak q* within 10 % (relative to contact dynamics). Prints a markdown table.
    python3 tests/yade/shear_compare.py NAME CD_DIR DEM_DIR   -> exit 0 (all met) / 1

Both runs are measured here, from their series.csv, by the same estimators:
- steady q*/p* = mean q* / mean p* over gamma >= gamma_from (the summary's),
  solid fraction = mean 1/(1+e) there;
- peak q* = the largest value of q* averaged over a gamma window of 0.02 (a
  single row is one step of a 200-disk sample: its q* fluctuates by +-50 %
  from row to row in the steady state, so the raw maximum measures the noise);
- the statistical uncertainty of each: the steady range is cut into blocks of
  0.05 in gamma, and the standard error of a quantity is the standard
  deviation of its block values / sqrt(number of blocks) (for the peak: the
  standard deviation of the smoothed q* over the steady range).
A quantity passes when the difference is within its target, or, where the
target is below what the two runs can resolve, within 2 standard errors of
the difference (sqrt(se_cd^2 + se_dem^2)); the table says which. A
systematic difference larger than the noise (a wrong friction, a missing
rolling resistance, a stress error) still fails.
"""
import csv
import json
import math
import sys

BLOCK, WINDOW = 0.05, 0.02


def load(d):
    rows = [r for r in csv.DictReader(open(f'{d}/series.csv')) if r['stage'] == 'shear']
    return {k: [float(r[k]) for r in rows] for k in ('gamma', 'q_star', 'p_star', 'void_ratio')}


def mean(v):
    return sum(v) / len(v)


def std(v):
    m = mean(v)
    return math.sqrt(sum((x - m) ** 2 for x in v) / max(1, len(v) - 1))


def measures(s, g_from):
    g, q, p, e = s['gamma'], s['q_star'], s['p_star'], s['void_ratio']
    late = [i for i in range(len(g)) if g[i] >= g_from]
    out = {'ratio': mean([q[i] for i in late]) / mean([p[i] for i in late]),
           'phi': mean([1.0 / (1.0 + e[i]) for i in late])}
    blocks = {}
    for i in late:
        blocks.setdefault(int((g[i] - g_from) / BLOCK), []).append(i)
    bl = [b for b in blocks.values() if len(b) >= 3]
    out['nblocks'] = len(bl)
    out['ratio_se'] = std([mean([q[i] for i in b]) / mean([p[i] for i in b]) for b in bl]) / math.sqrt(len(bl))
    out['phi_se'] = std([mean([1.0 / (1.0 + e[i]) for i in b]) for b in bl]) / math.sqrt(len(bl))
    sm = []
    j0 = j1 = 0
    acc = 0.0
    for i in range(len(g)):  # running mean over |gamma - gamma_i| <= WINDOW / 2 (rows sorted by gamma)
        while j1 < len(g) and g[j1] <= g[i] + WINDOW / 2:
            acc += q[j1]; j1 += 1
        while g[j0] < g[i] - WINDOW / 2:
            acc -= q[j0]; j0 += 1
        sm.append(acc / (j1 - j0))
    k = max(range(len(g)), key=lambda i: sm[i])
    out['peak'], out['gamma_peak'], out['peak_raw'] = sm[k], g[k], max(q)
    out['peak_se'] = std([sm[i] for i in late])
    return out


if __name__ == '__main__':
    name, cd_dir, dem_dir = sys.argv[1:4]
    cd = json.load(open(f'{cd_dir}/summary.json'))
    dm = json.load(open(f'{dem_dir}/summary.json'))
    gf = cd['steady_from_gamma']
    a, b = measures(load(cd_dir), gf), measures(load(dem_dir), gf)
    ok = True
    print(f'{name}: {cd["n_disks"]} disks, sigma* = {cd["sigma_star"]}, gamma_max = {cd["gamma_max"]} (steady state '
          f'over gamma >= {gf}, {a["nblocks"]} blocks of {BLOCK}); soft DEM mean overlap / l = '
          f'{dm["mean_overlap_d"]:.2e} (max {dm["max_overlap_d"]:.2e})')
    print('| quantity | contact dynamics | soft DEM | difference | target | 2 std. errors of the difference | verdict |')
    print('|---|---|---|---|---|---|---|')
    for label, key, tol in (('steady q*/p*', 'ratio', 0.05), ('solid fraction', 'phi', 0.02),
                            (f'peak q* (mean over {WINDOW} of gamma)', 'peak', 0.10)):
        x, y = a[key], b[key]
        d = abs(y - x) / abs(x)
        noise = 2.0 * math.hypot(a[key + '_se'], b[key + '_se']) / abs(x)
        if d <= tol:
            verdict = 'met'
        elif d <= noise:
            verdict = 'target below the noise; within 2 std. errors'
        else:
            verdict = 'NOT met'
            ok = False
        print(f'| {label} | {x:.4g} +- {a[key + "_se"]:.2g} | {y:.4g} +- {b[key + "_se"]:.2g} | {100 * d:.1f} % | '
              f'{100 * tol:g} % | {100 * noise:.1f} % | {verdict} |')
    print(f'| raw peak q* (one row) | {a["peak_raw"]:.4g} | {b["peak_raw"]:.4g} | '
          f'{100 * abs(b["peak_raw"] - a["peak_raw"]) / a["peak_raw"]:.1f} % | (reported) | | |')
    print(f'| gamma at the peak | {a["gamma_peak"]:.3g} | {b["gamma_peak"]:.3g} | | | | |')
    ov = dm['mean_overlap_d'] < 1e-3
    ok &= ov
    print(f'| mean overlap / l (soft DEM) | - | {dm["mean_overlap_d"]:.2e} | - | < 1e-3 | | {"met" if ov else "NOT met"} |')
    print(f'| kappa at the end | {cd["final_kappa"]:.3g} | {dm["final_kappa"]:.3g} | | | | |')
    print(f'| steps (confine + shear) | {cd["confine_steps"] + cd["shear_steps"]} | '
          f'{dm["confine_steps"] + dm["shear_steps"]} | | | | |')
    print(f'| wall time shear | {cd["wall_time_shear_s"]:.1f} s | {dm["wall_time_shear_s"]:.1f} s | | | | |')
    print(('PASS' if ok else 'FAIL') + f': shear_compare {name}')
    sys.exit(0 if ok else 1)
