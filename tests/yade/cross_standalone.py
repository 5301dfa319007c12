"""Plugin side of the plugin-vs-standalone cross-check (test (a)).
    scripts/yade/run_yade.sh --python tests/yade/cross_standalone.py DIR
DIR holds case.toml (tests/yade/cross_case.py) and standalone/ (the output of
`cemcd run case.toml --out DIR/standalone` on the host). Builds the same disks
in a YADE scene (disk k = body k, the bottom wall a Box, the top wall by its y,
periodicity from O.cell), runs the same steps with CemcdEngine, writes
DIR/plugin/{bodies,contacts}.csv and compares: positions, velocities and
forces must agree to 1e-9 relative, and the last series row (observe()) to
the bit. Prints PASS/FAIL; exit status 0/1.
"""
import csv
import math
import os
import sys
import tomllib

import yade
from yade import *
from yade import utils

DIR = sys.argv[1]
TOL = 1e-9
case = tomllib.load(open(os.path.join(DIR, 'case.toml'), 'rb'))
W, C, S = case['world'], case['contact'], case['solver']
steps = sum(st['steps'] for st in case['stage'])

mat = O.materials.append(CemcdMat(density=W['density'], h=C['h'], sigma_a=C['sigma_a'], mu_s=C['mu_s'],
                                  mu_r=C['mu_r'], delta_c=C['delta_c'], omega=C['omega'], label='cdmat'))
for d in case['disk']:
    b = utils.sphere((d['x'], d['y'], 0.0), d['r'], material=mat)
    b.state.vel = (d.get('vx', 0.0), d.get('vy', 0.0), 0.0)
    b.state.angVel = (0.0, 0.0, d.get('w', 0.0))
    b.state.blockedDOFs = 'zXY'
    if d.get('fixed', False):
        b.dynamic = False
    i = O.bodies.append(b)
    if 'fx' in d or 'fy' in d:
        O.forces.setPermF(i, (d.get('fx', 0.0), d.get('fy', 0.0), 0.0))
    if 'torque' in d:
        O.forces.setPermT(i, (0.0, 0.0, d['torque']))
width = W['periodic_width']
bottom = O.bodies.append(utils.box((0.5 * width, W['bottom_wall'] - 0.005, 0.0), (width, 0.005, 0.01), fixed=True,
                                   material=mat))
O.periodic = True
O.cell.setBox((width, 1.0, 0.1))
eng = CemcdEngine(label='cd', gravity=(W['gravity'][0], W['gravity'][1], 0.0), bottomWallId=bottom,
                  topWall=W['top_wall'], bondCreation=C['bond'],
                  bondRupture=C.get('rupture', 'displacement'), lawSet='single', tol=S['tol'],
                  tolMax=S['tol_max'], maxIter=S['max_iter'])
O.engines = [eng]
O.dt = S['dt']
O.run(steps, True)

out = os.path.join(DIR, 'plugin')
os.makedirs(out, exist_ok=True)
disks = cd.diskList()
contacts = cd.contactList()
with open(os.path.join(out, 'bodies.csv'), 'w') as f:
    f.write('id,x,y,theta,vx,vy,w,r\n')
    for k, (bid, x, y, th, vx, vy, w, r) in enumerate(disks):
        f.write(','.join(repr(v) for v in (k, x, y, th, vx, vy, w, r)) + '\n')
with open(os.path.join(out, 'contacts.csv'), 'w') as f:
    f.write('i,j,nx,ny,fn,ft,m,bonded,gap\n')
    for (i, j, nx, ny, fn, ft, m, bonded, gap, l) in contacts:
        f.write(','.join(repr(v) for v in (i, j, nx, ny, fn, ft, m, int(bonded), gap)) + '\n')

def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))

ok = True
ref_b = rows(os.path.join(DIR, 'standalone', 'bodies.csv'))
ref_c = rows(os.path.join(DIR, 'standalone', 'contacts.csv'))
d_mean = sum(2 * float(r['r']) for r in ref_b) / len(ref_b)
vmax = max(max(abs(float(r['vx'])), abs(float(r['vy']))) for r in ref_b) or 1.0
wmax = max(abs(float(r['w'])) for r in ref_b) or 1.0
worst = {}

def cmp(name, a, b, scale):
    global ok
    err = abs(a - b) / scale
    worst[name] = max(worst.get(name, 0.0), err)
    if not err <= TOL:
        ok = False

if len(disks) != len(ref_b):
    print(f'FAIL: cross_standalone: {len(disks)} disks vs {len(ref_b)}')
    sys.exit(1)
for k, r in enumerate(ref_b):
    bid, x, y, th, vx, vy, w, rad = disks[k]
    # Positions relative to <d> (x is wrapped into [0, width) on both sides).
    dx = x - float(r['x'])
    dx -= width * round(dx / width)
    cmp('position', dx, 0.0, d_mean)
    cmp('position', y, float(r['y']), d_mean)
    cmp('theta', th, float(r['theta']), 1.0)
    cmp('velocity', vx, float(r['vx']), vmax)
    cmp('velocity', vy, float(r['vy']), vmax)
    cmp('spin', w, float(r['w']), wmax)
# Contacts: same set, same forces (relative to the largest force / couple).
mine = {(c[0], c[1]): c for c in contacts}
theirs = {(int(r['i']), int(r['j'])): r for r in ref_c}
if set(mine) != set(theirs):
    ok = False
    print('contact sets differ: only plugin', sorted(set(mine) - set(theirs))[:10], 'only standalone',
          sorted(set(theirs) - set(mine))[:10])
fmax = max(abs(float(r['fn'])) for r in ref_c) if ref_c else 1.0
mmax = max(abs(float(r['m'])) for r in ref_c) if ref_c else 1.0
nb = 0
for key in set(mine) & set(theirs):
    c, r = mine[key], theirs[key]
    cmp('normal', c[2], float(r['nx']), 1.0)
    cmp('normal', c[3], float(r['ny']), 1.0)
    cmp('force', c[4], float(r['fn']), fmax)
    cmp('force', c[5], float(r['ft']), fmax)
    cmp('couple', c[6], float(r['m']), mmax or 1.0)
    cmp('gap', c[8], float(r['gap']), d_mean)
    if int(c[7]) != int(r['bonded']):
        ok = False
        print('bond state differs at', key)
    nb += int(c[7])
# The series row: the plugin's observe() and the standalone's series.csv are
# built by the same core function (cemcd/observe.hpp), so the last row
# (output every = steps) must match to the bit; the columns that need the
# engine's stressScale / dMean, which the case does not pass, are left out.
row = cd.observe()
ref_row = rows(os.path.join(DIR, 'standalone', 'series.csv'))[-1]
row_columns = ['step', 'gamma', 'sxx', 'syy', 'sxy', 'syx', 'eps_p', 'eps_q', 'void_ratio', 'y_wall', 'x_wall',
               'n_contacts', 'n_bonded', 'kappa', 'iterations', 'kinetic_energy', 'coordination', 'v_wall',
               'wall_force_y', 'converged']
for name in row_columns:
    a, b = row[name], ref_row[name]
    same = math.isnan(a) if b == '' else float(a) == float(b)
    if not same:
        ok = False
        print(f'series row differs in {name}: plugin {a!r}, standalone {b!r}')
print(f'[cross] series row at step {ref_row["step"]}: {len(row_columns)} columns compared to the bit')
summary = ', '.join(f'{k} {v:.2e}' for k, v in sorted(worst.items()))
print(f'[cross] rupture {C.get("rupture", "displacement")}: {len(disks)} disks, {len(contacts)} contacts ({nb} bonded), {steps} steps; '
      f'largest relative differences: {summary}')
if ok:
    print(f'PASS: cross_standalone: plugin == standalone to {TOL:g} relative')
    sys.exit(0)
print(f'FAIL: cross_standalone: differences above {TOL:g}')
sys.exit(1)
