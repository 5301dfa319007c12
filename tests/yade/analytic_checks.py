"""Cross-check (b): contact dynamics (cemcd plugin) and YADE's soft DEM
(CohFrictMat, mapped as in scripts/yade/cemcd_softdem.py) against analytic
values, each within 1 %:
  1. bond rupture load of a bonded pair pulled apart: f_a = h l sigma_a
  2. rolling threshold of a disk bonded to a wall, pushed tangentially at its
     centre (no normal load): F r = mu_r l f_a  ->  F_roll = mu_r l f_a / r
  3. a disk rolling along a wall under gravity, pushed by F < 3 mu_s m g:
     rolls without slipping, v(T) = 2 F T / (3 m)
Contact dynamics is rigid: a constant load 0.5 % below a threshold must hold,
0.5 % above it must fail (the threshold is bracketed to 0.5 %). The soft DEM
is loaded by a slow ramp; its rupture / rolling load is the load when the bond
breaks (YADE's fragile bonds, bonds='fragile', break at the first threshold
exceedance: the load at which the threshold is reached).
    scripts/yade/run_yade.sh --python tests/yade/analytic_checks.py
Prints PASS/FAIL; exit status 0/1.
"""
import math
import os
import sys

import yade
from yade import *
from yade import utils

sys.path.insert(0, os.path.join(os.getcwd(), 'scripts', 'yade'))
import cemcd_softdem as sd

TOL = 0.01
RHO = 2600.0
R = 0.005
H, SIGMA_A, MU_S, MU_R = 0.1, 30e3, 0.3, 0.0167
failures = []
table = []


def report(name, method, value, expected):
    err = abs(value - expected) / abs(expected)
    ok = err <= TOL
    table.append((name, method, value, expected, err))
    print(f'  {"ok  " if ok else "FAIL"} {name:16s} {method:18s} {value:.6g} (analytic {expected:.6g}, '
          f'{100 * err:.3f} %)', flush=True)
    if not ok:
        failures.append(f'{name} {method}')


def steps(n):
    # O.step() in a loop: O.run(n, True) costs ~40 ms per call (thread start, polling).
    for _ in range(n):
        O.step()


def cd_scene(disks, material, **engine_kw):
    O.reset()
    mat = O.materials.append(CemcdMat(density=RHO, **material))
    ids = []
    for (x, y, r) in disks:
        b = utils.sphere((x, y, 0.0), r, material=mat)
        b.state.blockedDOFs = 'zXY'
        ids.append(O.bodies.append(b))
    eng = CemcdEngine(label='cd', **engine_kw)
    O.engines = [eng]
    return eng, ids


mass = RHO * math.pi * R * R
l_pair = 2 * R            # mean diameter of two equal disks
f_a_pair = H * l_pair * SIGMA_A
l_wall = 2 * R            # disk-wall: the disk's diameter
f_a_wall = H * l_wall * SIGMA_A
F_roll = MU_R * l_wall * f_a_wall / R
BONDED = dict(h=H, sigma_a=SIGMA_A, mu_s=MU_S, mu_r=MU_R)

# ---------------------------------------------------------------- 1. rupture
print('1. bond rupture of a pair pulled apart: f_a = h l sigma_a =', f_a_pair, 'N/m')


def cd_pull(F):
    eng, ids = cd_scene([(0.0, 0.0, R), (2 * R, 0.0, R)], BONDED, bondCreation='touching')
    O.bodies[ids[0]].dynamic = False
    O.forces.setPermF(ids[1], (F, 0.0, 0.0))
    O.dt = 1e-4
    O.run(600, True)
    c = cd.contactList()
    return bool(c and c[0][7]), O.bodies[ids[1]].state.pos[0] - 2 * R


held, d_hold = cd_pull(0.995 * f_a_pair)
broke = not cd_pull(1.005 * f_a_pair)[0]
print(f'  CD: 0.995 f_a: bond {"holds" if held else "BROKE"} (displacement {d_hold:.2e} m); '
      f'1.005 f_a: bond {"breaks" if broke else "HOLDS"}')
report('rupture', 'contact dynamics', f_a_pair if (held and broke) else float('nan'), f_a_pair)


def dem_ramp(law, disks, walls, fixed, loaded, direction, expected, what, damping=0.2, ramp_time=2.0):
    # bonds='fragile': YADE's bond breaks when the threshold is reached, so the
    # load at rupture is the threshold itself (with the default 'omega' bonds
    # it would be the load after a further plastic displacement Omega l).
    S = sd.Scene(disks, 1.0, 0.0, 1.0, law, density=RHO, d_mean=2 * R, walls=walls, periodic=False, damping=damping,
                 bonds='fragile')
    for i in fixed:
        O.bodies[i].dynamic = False
    nb = S.bond_pairs()
    assert nb >= 1, 'no bond formed'
    rate = 1.5 * expected / ramp_time  # N/m per s
    chunk = 20
    F = 0.0
    while O.time < ramp_time:
        F = rate * O.time
        O.forces.setPermF(loaded, (F * direction[0], F * direction[1], 0.0))
        steps(chunk)
        if not any(I.isReal and S.is_bonded(I) for I in O.interactions):
            break
    return F, S


law = sd.Law(**BONDED)
F_dem, S = dem_ramp(law, [(0.0, 0.0, R), (2 * R, 0.0, R)], 'none', [0], 1, (1.0, 0.0), f_a_pair, 'rupture')
print(f'  DEM: kn = {S.kn:.3g} N/m, dt = {S.dt:.3g} s, ramp to rupture: {F_dem:.6g} N/m')
report('rupture', 'soft DEM', F_dem, f_a_pair)

# ----------------------------------------------------------- 2. rolling threshold
print(f'2. rolling threshold of a disk bonded to a wall, pushed at its centre: F = mu_r l f_a / r = {F_roll:.6g} N/m '
      f'(sliding would need {MU_S * f_a_wall:.3g})')


def cd_push(F):
    eng, ids = cd_scene([(0.0, R, R)], BONDED, bondCreation='touching', bottomWall=0.0)
    O.forces.setPermF(ids[0], (F, 0.0, 0.0))
    O.dt = 1e-4
    O.run(300, True)
    b = O.bodies[ids[0]]
    return b.state.angVel[2], b.state.vel[0]


w_hold, v_hold = cd_push(0.995 * F_roll)
w_roll, v_roll = cd_push(1.005 * F_roll)
rolls = w_roll < -1e-3 and v_roll > 0 and abs(v_roll + w_roll * R) < 1e-3 * abs(v_roll)
print(f'  CD: 0.995 F: w = {w_hold:.2e} rad/s, v = {v_hold:.2e} m/s; 1.005 F: w = {w_roll:.3g} rad/s, '
      f'v = {v_roll:.3g} m/s (v + w r = {v_roll + w_roll * R:.1e}: rolls, no slip)')
report('rolling', 'contact dynamics', F_roll if (abs(w_hold) < 1e-9 and rolls) else float('nan'), F_roll)
F_dem, S = dem_ramp(law, [(0.0, R, R)], 'bottom', [], 0, (1.0, 0.0), F_roll, 'rolling')
print(f'  DEM: ramp until the bond breaks at its rolling threshold: {F_dem:.6g} N/m')
report('rolling', 'soft DEM', F_dem, F_roll)

# ------------------------------------------------------ 3. rolling along a wall
G = 9.81
F_push = 0.5 * 3.0 * MU_S * mass * G
T = 0.2
v_exact = 2.0 * F_push * T / (3.0 * mass)
print(f'3. disk rolling on a wall under gravity, F = {F_push:.4g} N/m = 1.5 mu m g: v({T} s) = 2FT/(3m) = {v_exact:.6g} m/s')
FRICT = dict(h=0.0, sigma_a=0.0, mu_s=MU_S, mu_r=0.0)
eng, ids = cd_scene([(0.0, R, R)], FRICT, bondCreation='never', bottomWall=0.0, gravity=(0, -G, 0))
O.forces.setPermF(ids[0], (F_push, 0.0, 0.0))
O.dt = 1e-3
O.run(int(round(T / O.dt)), True)
b = O.bodies[ids[0]]
print(f'  CD: v = {b.state.vel[0]:.8g} m/s, w r = {-b.state.angVel[2] * R:.8g} m/s')
report('rolling on wall', 'contact dynamics', b.state.vel[0], v_exact)

S = sd.Scene([(0.0, R, R)], 1.0, 0.0, 1.0, sd.Law(**FRICT), density=RHO, d_mean=2 * R, walls='bottom',
             periodic=False, damping=0.5)
S.newton.gravity = (0, -G, 0)
O.run(int(0.05 / O.dt), True)  # settle on the wall (damped)
S.newton.damping = 0.0
b = O.bodies[S.disk_ids[0]]
v0 = b.state.vel[0]
t0 = O.time
O.forces.setPermF(S.disk_ids[0], (F_push, 0.0, 0.0))
O.run(int(round(T / O.dt)), True)
v = b.state.vel[0] - v0
v_at = v_exact * (O.time - t0) / T
print(f'  DEM: after {O.time - t0:.6g} s: v = {v:.8g} m/s, w r = {-b.state.angVel[2] * R:.8g} m/s '
      f'(analytic at that time {v_at:.8g})')
report('rolling on wall', 'soft DEM', v, v_at)

print('| check | method | measured | analytic | difference |')
print('|---|---|---|---|---|')
for (n, m, v, e, err) in table:
    print(f'| {n} | {m} | {v:.6g} | {e:.6g} | {100 * err:.3f} % |')
if failures:
    print('FAIL: analytic_checks: ' + '; '.join(failures))
    sys.exit(1)
print(f'PASS: analytic_checks: rupture, rolling threshold and rolling on a wall within {100 * TOL:g} % (CD and soft DEM)')
sys.exit(0)
