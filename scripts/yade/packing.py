"""Sample construction with the cemcd plugin in YADE (paper Sec. III A 1; docs/model.md, "The protocol"):
the standalone program's generated sample (same n, seed: same disks), then the
core's stages "aggregate" (no gravity, construction law, bonds form, until the
kinetic energy has vanished) and "densify" (top wall under sigma* h sigma_a,
until equilibrium).

    scripts/yade/run_yade.sh --python scripts/yade/packing.py --out DIR \
        [--n 400] [--seed 1] [--sigma-star 0.01] [--cohesionless] [--max-iter 2000] \
        [--max-time 200]

Writes DIR/series.csv (the standalone program's columns), DIR/packing.xml.bz2
(O.save: the whole scene with the engine and the World's state; O.load it and
go on, e.g. with simple_shear.py --load) and DIR/packing.json (disks, walls and
the pairs within delta_c: the neutral input of simple_shear.py --json and
soft_dem_shear.py).
"""
import argparse
import os
import sys
import time

import yade
from yade import O

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import cemcd_yade as cy

ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
ap.add_argument('--out', required=True)
ap.add_argument('--n', type=int, default=400)
ap.add_argument('--seed', type=int, default=1)
ap.add_argument('--d-mean', type=float, default=0.01)
ap.add_argument('--sigma-star', type=float, default=0.01, help='densification stress / (h sigma_a)')
ap.add_argument('--cohesionless', action='store_true', help='the reference material: h = sigma_a = mu_r = 0')
ap.add_argument('--max-iter', type=int, default=None, help='NLGS sweeps per step at most (default: the core\'s)')
ap.add_argument('--max-time', type=float, default=200.0, help='s of simulated time per stage at most')
ap.add_argument('--ke-ratio', type=float, default=1e-3)
ap.add_argument('--load', help='start from a scene saved by packing.py (O.save) and only densify it again')
ap.add_argument('--json', help='start from the disks of a packing.json (bonds within delta_c) and only densify them')
args = ap.parse_args()

os.makedirs(args.out, exist_ok=True)
material = cy.COHESIONLESS if args.cohesionless else cy.CEMENTED
kw = {} if args.max_iter is None else dict(maxIter=args.max_iter)
series = cy.Series(os.path.join(args.out, 'series.csv'))
t0 = time.time()
if args.load:
    from yade import CemcdEngine
    O.load(args.load)
    eng = [e for e in O.engines if isinstance(e, CemcdEngine)][0]
    for k, v in kw.items():
        setattr(eng, k, v)
elif args.json:
    from simple_shear import scene_from_json
    eng = scene_from_json(args.json, material, **kw)
else:
    eng = cy.sample_scene(n=args.n, seed=args.seed, d_mean=args.d_mean, material=material, **kw)
    agg = cy.run_stage(eng, 'aggregate', series, keRatio=args.ke_ratio, maxTime=args.max_time, progress_every=2000)
    print(f'[packing] aggregate: {eng.stageSteps} steps, timed out: {agg["timed_out"]}, e = {agg["void_ratio"]:.4g}, '
          f'{agg["n_bonded"]} bonds, {time.time() - t0:.1f} s', flush=True)
den = cy.run_stage(eng, 'densify', series, sigmaStar=args.sigma_star, maxTime=args.max_time, progress_every=2000)
print(f'[packing] densify (sigma* = {args.sigma_star}): {eng.stageSteps} steps, timed out: {den["timed_out"]}, '
      f'e = {den["void_ratio"]:.4g}, p* = {den["p_star"]:.4g}, {time.time() - t0:.1f} s', flush=True)
series.close()
eng.endStage()
O.save(os.path.join(args.out, 'packing.xml.bz2'))
data = cy.export_packing(eng, os.path.join(args.out, 'packing.json'))
print(f'[packing] wrote {args.out}/packing.xml.bz2 and packing.json ({len(data["disks"])} disks, '
      f'{sum(1 for c in data["contacts"] if c[4])} bonds, e = {data["void_ratio"]:.4g}); wall time {time.time() - t0:.1f} s')
