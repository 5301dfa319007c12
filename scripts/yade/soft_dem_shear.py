"""The simple-shear test of simple_shear.py with YADE's own soft-contact
cohesive DEM instead of contact dynamics, on the same sample (packing.json of
packing.py): CohFrictMat, Ip2_CohFrictMat_CohFrictMat_CohFrictPhys (cohesion
set on the pairs within delta_c at the test start, setCohesionNow; none on
new contacts), Law2_ScGeom6D_CohFrictPhys_CohesionMoment(useIncrementalForm=
True), NewtonIntegrator(damping=0.2), periodic cell in x, Box walls. The
paper's thresholds are mapped onto YADE's parameters as documented in
scripts/yade/cemcd_softdem.py (and yade_plugin/README.md).

    scripts/yade/run_yade.sh --python scripts/yade/soft_dem_shear.py --json packing.json --out DIR \
        [--cohesionless] [--sigma-star 0.02] [--gamma-max 0.3] [--rate 0.01] [--kn N/m] [--damping 0.2]

Protocol as the core's stages: confine (top wall under sigma* h sigma_a with
the wall's mass rho*width*<d>, until the disks' rms speed and the wall's speed
are below 1e-3 v_ref and its force within 1 % of sigma_wall*width), then shear
(disks touching a wall move with it; v_wall = rate sqrt(max(|sigma|, 0.02 h
sigma_a)/rho)) to gamma_max. Writes DIR/series.csv (the standalone columns;
iterations empty; + mean_overlap_d, max_overlap_d) and DIR/summary.json, and
prints the mean overlap / diameter (target < 1e-3).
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
import cemcd_softdem as sd
from series_csv import SeriesWriter


def steps(n):
    # O.step() in a loop: O.run(n, True) costs about 40 ms per call here (it
    # starts the simulation thread and polls for its end), O.step() 3 us.
    for _ in range(n):
        O.step()


def run(packing, out, cohesionless=False, sigma_star=0.02, gamma_max=0.3, rate=0.01, kn=None, damping=0.2,
        max_time=200.0, speed_tol=1e-3, force_tol=1e-2, window=5, check_every=20, gamma_from=None,
        progress=True, bonds='omega', row_gamma=0.005):
    data = json.load(open(packing))
    scale = data['stress_scale']
    rho = data['density']
    law = sd.Law(**(sd.COHESIONLESS if cohesionless else sd.CEMENTED), delta_c=data['delta_c'])
    os.makedirs(out, exist_ok=True)
    S = sd.Scene(data['disks'], data['width'], data['bottom'], data['top'], law, density=rho,
                 d_mean=data['d_mean'], kn=kn, damping=damping, bonds=bonds, stress_scale=scale)
    rows = SeriesWriter(os.path.join(out, 'series.csv'), sd.EXTRA_COLUMNS)  # + the overlaps
    t0 = time.time()
    nb = S.bond_pairs()
    # --- confine
    sigma = sigma_star * scale
    S.sigma_wall = sigma
    b, t = S.wall_y()
    y0 = t - b
    sigma_ref = max(abs(sigma), 0.01 * scale)
    v_ref = math.sqrt(sigma_ref / rho)
    calm = 0
    step0 = O.iter
    while True:
        steps(check_every)
        top = O.bodies[S.top_id]
        fy = O.forces.f(S.top_id)[1]
        ok = (S.rms_speed() <= speed_tol * v_ref and abs(top.state.vel[1]) <= speed_tol * v_ref
              and abs(fy - sigma * S.width) <= force_tol * sigma_ref * S.width)
        calm = calm + 1 if ok else 0
        if (O.iter - step0) % 100 == 0:
            rows.add(S.observe('confine', y0, scale))
        if calm >= window or O.time >= max_time:
            break
    conf = S.observe('confine', y0, scale)
    rows.add(conf)
    t1 = time.time()
    if progress:
        print(f'[soft-dem] {len(S.disk_ids)} disks, {nb} bonds, kn = {S.kn:.3g} N/m, dt = {S.dt:.3g} s; confine '
              f'(sigma* = {sigma_star}): {O.iter - step0} steps, p* = {conf["p_star"]:.4g}, e = {conf["void_ratio"]:.4g}, '
              f'mean overlap/d = {conf["mean_overlap_d"]:.2e} (max {conf["max_overlap_d"]:.2e}), {t1 - t0:.1f} s',
              flush=True)
    # --- shear
    att = S.attach_touching()
    b, t = S.wall_y()
    y0 = t - b
    S.x_wall = 0.0
    S.v_wall = rate * math.sqrt(max(abs(sigma), 0.02 * scale) / rho)
    steps_per_row = max(1, int(row_gamma * y0 / (S.v_wall * O.dt)))
    step0 = O.iter
    mean_ov = []
    while S.x_wall / (S.wall_y()[1] - S.wall_y()[0]) < gamma_max:
        steps(steps_per_row)
        o = S.observe('shear', y0, scale)
        rows.add(o)
        mean_ov.append(o['mean_overlap_d'])
        if progress and len(rows.rows) % 20 == 0:
            print(f'  [soft-dem shear] gamma = {o["gamma"]:.4f}, q* = {o["q_star"]:.4g}, p* = {o["p_star"]:.4g}, '
                  f'kappa = {o["kappa"]:.3g}, {time.time() - t1:.0f} s', flush=True)
    t2 = time.time()
    rows.close()
    shear = [r for r in rows.rows if r['stage'] == 'shear']
    gf = 0.5 * gamma_max if gamma_from is None else gamma_from
    late = [r for r in shear if r['gamma'] >= gf]
    peak = max(shear, key=lambda r: r['q_star'])
    mq = sum(r['q_star'] for r in late) / len(late)
    mp = sum(r['p_star'] for r in late) / len(late)
    s = dict(method='soft DEM (YADE CohFrictMat)', n_disks=len(S.disk_ids), sigma_star=sigma_star,
             gamma_max=gamma_max, peak_q_star=peak['q_star'], p_star_at_peak=peak['p_star'],
             gamma_at_peak=peak['gamma'], eps_q_at_peak=peak['eps_q'], steady_from_gamma=gf, steady_q_star=mq,
             steady_p_star=mp, steady_q_over_p=mq / mp,
             steady_solid_fraction=sum(1.0 / (1.0 + r['void_ratio']) for r in late) / len(late),
             final_kappa=shear[-1]['kappa'], rows=len(shear), bonds_at_start=nb, attached=att, kn=S.kn,
             dt_shear=O.dt, confine_steps=int(conf['step']), shear_steps=O.iter - step0,
             mean_overlap_d=sum(mean_ov) / len(mean_ov), max_overlap_d=max(r['max_overlap_d'] for r in shear),
             wall_time_confine_s=t1 - t0, wall_time_shear_s=t2 - t1, damping=damping, bond_model=bonds)
    json.dump(s, open(os.path.join(out, 'summary.json'), 'w'), indent=1)
    if progress:
        print(f'[soft-dem] shear to gamma = {gamma_max}: {s["shear_steps"]} steps, peak q* = {s["peak_q_star"]:.4g}, '
              f'steady q*/p* = {s["steady_q_over_p"]:.4g}, solid fraction = {s["steady_solid_fraction"]:.4g}, '
              f'kappa = {s["final_kappa"]:.3g}, mean overlap/d = {s["mean_overlap_d"]:.2e} '
              f'(max {s["max_overlap_d"]:.2e}), {t2 - t1:.1f} s', flush=True)
    return s


if __name__ == '__main__':
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--json', required=True, help='packing.json written by packing.py')
    ap.add_argument('--out', required=True)
    ap.add_argument('--cohesionless', action='store_true')
    ap.add_argument('--sigma-star', type=float, default=0.02)
    ap.add_argument('--gamma-max', type=float, default=0.3)
    ap.add_argument('--rate', type=float, default=0.01)
    ap.add_argument('--kn', type=float, default=None, help='normal stiffness at <d>/2, N/m (default f_a(<d>)/(1e-3 <d>))')
    ap.add_argument('--damping', type=float, default=0.2)
    ap.add_argument('--gamma-from', type=float, default=None)
    ap.add_argument('--row-gamma', type=float, default=0.005, help='a series row every this much gamma while shearing')
    ap.add_argument('--max-time', type=float, default=200.0, help='confinement: s of simulated time at most')
    ap.add_argument('--bonds', choices=('omega', 'fragile'), default='omega',
                    help="omega: plastic bonds breaking after Omega l of relative displacement (the paper's rule, "
                         "checked every 100 steps); fragile: YADE's brittle bonds")
    a = ap.parse_args()
    run(a.json, a.out, a.cohesionless, a.sigma_star, a.gamma_max, a.rate, a.kn, a.damping, gamma_from=a.gamma_from,
        bonds=a.bonds, row_gamma=a.row_gamma, max_time=a.max_time)
