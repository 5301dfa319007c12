"""Compare the summary.json of a contact dynamics and a soft-DEM simple-shear
test (scripts/yade/simple_shear.py, soft_dem_shear.py) against the targets of
cross-check (c): steady-state q*/p* within 5 %, solid fraction within 2 %, peak
q* within 10 % (relative to contact dynamics). Prints a markdown table.
    python3 tests/yade/shear_compare.py NAME CD_DIR DEM_DIR   -> exit 0 (all met) / 1
"""
import json
import sys

name, cd_dir, dem_dir = sys.argv[1:4]
cd = json.load(open(f'{cd_dir}/summary.json'))
dm = json.load(open(f'{dem_dir}/summary.json'))
checks = [('steady q*/p*', 'steady_q_over_p', 0.05), ('solid fraction', 'steady_solid_fraction', 0.02),
          ('peak q*', 'peak_q_star', 0.10)]
ok = True
print(f'{name}: {cd["n_disks"]} disks, sigma* = {cd["sigma_star"]}, gamma_max = {cd["gamma_max"]} (steady state over '
      f'gamma >= {cd["steady_from_gamma"]}); soft DEM mean overlap / l = {dm["mean_overlap_d"]:.2e} '
      f'(max {dm["max_overlap_d"]:.2e})')
print('| quantity | contact dynamics | soft DEM | difference | target |')
print('|---|---|---|---|---|')
for label, key, tol in checks:
    a, b = cd[key], dm[key]
    d = abs(b - a) / abs(a)
    met = d <= tol
    ok &= met
    print(f'| {label} | {a:.4g} | {b:.4g} | {100 * d:.1f} % | {100 * tol:g} % {"met" if met else "NOT met"} |')
ov = dm['mean_overlap_d'] < 1e-3
ok &= ov
print(f'| mean overlap / l (soft DEM) | - | {dm["mean_overlap_d"]:.2e} | - | < 1e-3 {"met" if ov else "NOT met"} |')
print(f'| kappa at the end | {cd["final_kappa"]:.3g} | {dm["final_kappa"]:.3g} | | |')
print(f'| steps (confine + shear) | {cd["confine_steps"] + cd["shear_steps"]} | {dm["confine_steps"] + dm["shear_steps"]} | | |')
print(f'| wall time shear | {cd["wall_time_shear_s"]:.1f} s | {dm["wall_time_shear_s"]:.1f} s | | |')
print(('PASS' if ok else 'FAIL') + f': shear_compare {name}')
sys.exit(0 if ok else 1)
