"""Simple-shear test with the cemcd plugin in YADE (paper Sec. III A 2; docs/model.md, "The protocol"):
the core's stages "confine" (every contact within delta_c gets the initial
law, the top wall under sigma*, until equilibrium) and "shear" (the top wall
moves at v_wall = rate sqrt(sigma_ref/rho) under sigma*, disks touching a wall
move with it, up to gamma_max).

    scripts/yade/run_yade.sh --python scripts/yade/simple_shear.py --out DIR \
        (--load DIR/packing.xml.bz2 | --json packing.json [--cohesionless]) \
        [--sigma-star 0.02] [--gamma-max 0.3] [--rate 0.01] [--max-iter N] [--tol T] \
        [--rupture displacement|plastic]

--load continues a scene saved by packing.py (O.load: the World's state,
bonds and all); --json builds a fresh scene from packing.py's packing.json
(positions and radii; bonds are made by the confine stage, as at the start of
any test). Writes DIR/series.csv with the standalone program's columns
(step,time,stage,gamma,p_star,q_star,sxx,syy,sxy,eps_p,eps_q,void_ratio,
y_wall,x_wall,n_contacts,n_bonded,kappa,iterations; compression positive,
strains from the stage start; rows every 100 steps while confining, every
0.005 of gamma while shearing) and DIR/summary.json (peak q*, steady state).
"""
import argparse
import json
import math
import os
import sys
import time

import yade
from yade import O

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import cemcd_yade as cy
from yade import CemcdEngine, CemcdMat


def scene_from_json(path, material, label='cd', d_mean=None, **engine_kw):
    data = json.load(open(path))
    O.reset()
    mat = O.materials.append(CemcdMat(density=data['density'], label='cemcdMat', **material))
    cy.add_disks(data['disks'], mat)
    ib, it = cy.walls_and_cell(data['width'], data['bottom'], data['top'])
    if d_mean == 'disks':  # as the standalone program does for explicit disks: their mean diameter
        total = 0.0
        for d in data['disks']:  # a plain loop as in C++: Python >= 3.12's sum() is compensated
            total += 2.0 * d[2]
        d_mean = total / len(data['disks'])
    # The walls' y and the width given exactly (a Box face, centre +- half
    # thickness, and O.cell's size, a column norm, may differ from them by a
    # rounding); the boxes still receive the reactions, the engine moves the top one.
    eng = CemcdEngine(label=label, dMean=d_mean or data['d_mean'], stressScale=data['stress_scale'],
                      bottomWall=data['bottom'], topWall=data['top'], bottomWallId=ib, topWallId=it,
                      periodicWidth=data['width'], **engine_kw)
    O.engines = [eng]
    O.dt = 1e-4
    eng.build()
    return eng


def summarize(rows, gamma_max, gamma_from=None):
    """Peak q*, steady-state mean q* / mean p* and solid fraction over gamma >= gamma_from."""
    shear = [r for r in rows if r['stage'] == 'shear']
    gf = 0.5 * gamma_max if gamma_from is None else gamma_from
    late = [r for r in shear if r['gamma'] >= gf]
    peak = max(shear, key=lambda r: r['q_star'])
    mean = lambda key: sum(r[key] for r in late) / len(late)
    return dict(peak_q_star=peak['q_star'], p_star_at_peak=peak['p_star'], gamma_at_peak=peak['gamma'],
                eps_q_at_peak=peak['eps_q'], steady_from_gamma=gf, steady_q_star=mean('q_star'),
                steady_p_star=mean('p_star'), steady_q_over_p=mean('q_star') / mean('p_star'),
                steady_solid_fraction=sum(1.0 / (1.0 + r['void_ratio']) for r in late) / len(late),
                final_kappa=shear[-1]['kappa'], rows=len(shear))


if __name__ == '__main__':
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--out', required=True)
    src = ap.add_mutually_exclusive_group(required=True)
    src.add_argument('--load', help='a scene saved by packing.py (O.save)')
    src.add_argument('--json', help='packing.json written by packing.py')
    ap.add_argument('--cohesionless', action='store_true', help='with --json: the reference material')
    ap.add_argument('--sigma-star', type=float, default=0.02)
    ap.add_argument('--gamma-max', type=float, default=0.3)
    ap.add_argument('--rate', type=float, default=0.01, help='v_wall = rate sqrt(sigma_ref / rho)')
    ap.add_argument('--max-iter', type=int, default=None)
    ap.add_argument('--max-time', type=float, default=200.0, help='confinement: s of simulated time at most')
    ap.add_argument('--tol', type=float, default=None,
                    help='NLGS tolerance (tolMax = 100 tol, as in the studies); default: the engine\'s (1e-6)')
    ap.add_argument('--rupture', choices=['displacement', 'plastic'], default=None,
                    help="the engine's bondRupture (the standalone contact.rupture): 'plastic' counts only the motion "
                         "at a threshold towards Omega, as the studies' cemented steady shears; default: the engine's "
                         "('displacement', or the loaded scene's)")
    ap.add_argument('--gamma-from', type=float, default=None, help='steady state from this gamma (default gamma_max/2)')
    ap.add_argument('--row-gamma', type=float, default=cy.SHEAR_ROW_GAMMA,
                    help='a series row every this much gamma while shearing (the standalone program: 0.005)')
    ap.add_argument('--d-mean', default=None, help="with --json: <d> in m, or 'disks' (their mean diameter, as the "
                                                    "standalone program takes for explicit disks); default: the packing's")
    args = ap.parse_args()

    os.makedirs(args.out, exist_ok=True)
    kw = {} if args.max_iter is None else dict(maxIter=args.max_iter)
    if args.tol is not None:  # as the studies do: tol_max = 100 tol
        kw.update(tol=args.tol, tolMax=100.0 * args.tol)
    if args.rupture is not None:
        kw.update(bondRupture=args.rupture)
    if args.load:
        O.load(args.load)
        eng = [e for e in O.engines if isinstance(e, CemcdEngine)][0]
        for k, v in kw.items():
            setattr(eng, k, v)
    else:
        dm = args.d_mean if args.d_mean in (None, 'disks') else float(args.d_mean)
        eng = scene_from_json(args.json, cy.COHESIONLESS if args.cohesionless else cy.CEMENTED, d_mean=dm, **kw)
    series = cy.Series(os.path.join(args.out, 'series.csv'))
    t0 = time.time()
    conf = cy.run_stage(eng, 'confine', series, sigmaStar=args.sigma_star, maxTime=args.max_time, progress_every=5000)
    t1 = time.time()
    print(f'[shear] confine (sigma* = {args.sigma_star}): {eng.stageSteps} steps, timed out: {conf["timed_out"]}, '
          f'p* = {conf["p_star"]:.4g}, q* = {conf["q_star"]:.4g}, e = {conf["void_ratio"]:.4g}, {t1 - t0:.1f} s',
          flush=True)
    sh = cy.run_stage(eng, 'shear', series, sigmaStar=args.sigma_star, gammaMax=args.gamma_max, rate=args.rate,
                      progress_every=2000, row_gamma=args.row_gamma)
    t2 = time.time()
    series.close()
    s = summarize(series.rows, args.gamma_max, args.gamma_from)
    s.update(method='contact dynamics (cemcd plugin)', n_disks=len(eng.diskBodies), sigma_star=args.sigma_star,
             gamma_max=args.gamma_max, confine_steps=int(conf['step']), shear_steps=eng.stageSteps, dt_shear=sh['dt'],
             wall_time_confine_s=t1 - t0, wall_time_shear_s=t2 - t1)
    json.dump(s, open(os.path.join(args.out, 'summary.json'), 'w'), indent=1)
    print(f'[shear] shear to gamma = {args.gamma_max}: {eng.stageSteps} steps (dt = {sh["dt"]:.4g} s), '
          f'peak q* = {s["peak_q_star"]:.4g}, steady q*/p* = {s["steady_q_over_p"]:.4g}, '
          f'solid fraction = {s["steady_solid_fraction"]:.4g}, kappa = {s["final_kappa"]:.3g}, {t2 - t1:.1f} s')
