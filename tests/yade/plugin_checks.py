"""Checks of libcemcd_yade.so inside YADE (run by tests/yade/test_plugin.sh):
  1. the classes are registered; attributes and labels work
  2. O.forces: for every free disk, m (v_new - v_old)/dt = O.forces.f + m g and
     I (w_new - w_old)/dt = O.forces.t (contact dynamics: the velocity change of
     a step is exactly the impulses), and the forces sum to zero (walls are bodies)
  3. O.interactions: the disk-disk contacts of the core, with their forces;
     utils.getStress(V) equals the core's stress less its disk-wall terms
  4. O.save/O.load and O.saveTmp/O.loadTmp in the middle of a protocol stage:
     the continued run equals the uninterrupted one bit for bit; labels survive
  5. a protocol stage (densify) runs and reports; generateSample is the core's
  6. under tension a confinement stops once torn, at the default height bound
     or the one asked for (stageTorn)
    scripts/yade/run_yade.sh --python tests/yade/plugin_checks.py OUTDIR
Prints PASS/FAIL; exit status 0/1.
"""
import math
import os
import sys

import yade
from yade import *
from yade import utils

sys.path.insert(0, os.path.join(os.getcwd(), 'scripts', 'yade'))
import cemcd_yade as cy

OUT = sys.argv[1] if len(sys.argv) > 1 else '/tmp'
os.makedirs(OUT, exist_ok=True)
failures = []


def check(ok, what):
    print(('  ok   ' if ok else '  FAIL ') + what, flush=True)
    if not ok:
        failures.append(what)


# 1. classes
import yade.system
for c, base in (('CemcdEngine', 'GlobalEngine'), ('CemcdMat', 'Material'), ('CemcdPhys', 'IPhys'),
                ('Ip2_CemcdMat_CemcdMat_CemcdPhys', 'IPhysFunctor')):
    check(c in yade.system.childClasses(base), f'{c} is a {base}')

# A settled sample: the core's generated disks dropped under gravity with
# bonds forming at every contact, so that there are many bonded and unbonded
# contacts, disk-wall contacts and periodic contacts.
G = -9.81
eng = cy.sample_scene(n=64, seed=5, gravity=(0, G, 0), bondCreation='always', lawSet='single')
check(type(cd).__name__ == 'CemcdEngine' and cd.gravity[1] == G, 'label and attributes')
O.dt = 2e-4
O.run(400, True)
obs = cd.observe()
print(f'  [settled] {obs["n_contacts"]} contacts, {obs["n_bonded"]} bonded, {obs["iterations"]} sweeps')
check(obs['n_contacts'] > 40 and obs['n_bonded'] > 10, 'settled sample has contacts and bonds')

# 2. forces against the velocity change (plain NLGS, then following its drift:
#    the velocities rebuilt after a move must still be the impulses' exactly)
def snapshot():
    # tuple(): YADE returns Vector3 attributes by reference
    return {i: (tuple(O.bodies[i].state.vel), O.bodies[i].state.angVel[2]) for i in cd.diskBodies}

for follow, parts in ((0.0, 1), (200.0, 1), (0.0, 2)):
    cd.extrapolate = follow
    cd.threads = parts  # 2: the split sweep (src/parts.hpp), its parts one after the other here
    worst_f = worst_t = 0.0
    fscale = max(abs(c[4]) for c in cd.contactList())
    for step in range(5):
        before = snapshot()
        O.step()
        after = snapshot()
        for k, i in enumerate(cd.diskBodies):
            b = O.bodies[i]
            if not b.dynamic:
                continue
            m, I = b.state.mass, b.state.inertia[0]
            dv = [(a - b) / O.dt for a, b in zip(after[i][0], before[i][0])]
            f = O.forces.f(i)
            worst_f = max(worst_f, abs(m * dv[0] - f[0]) / fscale, abs(m * (dv[1] - G) - f[1]) / fscale)
            worst_t = max(worst_t, abs(I * (after[i][1] - before[i][1]) / O.dt - O.forces.t(i)[2]) / (fscale * 0.005))
    sx = sum(O.forces.f(b.id)[0] for b in O.bodies)
    sy = sum(O.forces.f(b.id)[1] for b in O.bodies)
    print(f'  [forces, extrapolate {follow:g}, threads {parts}] largest |m dv/dt - F| / max fn = {worst_f:.2e}, torques {worst_t:.2e}, sum F = ({sx:.2e}, {sy:.2e})')
    check(worst_f < 1e-9 and worst_t < 1e-9, f'O.forces equal the velocity changes (Newton, 1e-9; extrapolate {follow:g}, threads {parts})')
    check(abs(sx) < 1e-9 * fscale and abs(sy) < 1e-9 * fscale * len(cd.diskBodies), f'forces on disks and walls sum to zero (extrapolate {follow:g}, threads {parts})')
cd.extrapolate = 0.0
cd.threads = 1

# 3. interactions and getStress
contacts = cd.contactList()
dd = {(min(c[0], c[1]), max(c[0], c[1])): c for c in contacts if c[1] >= 0}
mine = {(i.id1, i.id2): i for i in O.interactions if isinstance(i.phys, CemcdPhys)}
check(set(dd) == set(mine) and len(mine) > 0, f'O.interactions = the core\'s disk-disk contacts ({len(mine)})')
worst = 0.0
for key, c in dd.items():
    i = mine.get(key)
    if i is None:
        continue
    sgn = 1.0 if c[0] == i.id1 else -1.0
    worst = max(worst, abs(i.phys.fn - c[4]), abs(i.phys.ft - c[5]), abs(i.phys.torque - sgn * c[6]),
                abs(i.phys.normalForce.dot(i.geom.normal) - c[4]), abs(i.geom.normal[0] - sgn * c[2]))
check(worst < 1e-12 * max(1.0, fscale), 'CemcdPhys / ScGeom carry the core\'s forces and normals')
width = O.cell.size[0]
hgt = obs['y_wall']
V = width * hgt
sxx, sxy, syx, syy = cd.stress()
# The core's stress includes the disk-wall contacts: -(1/V) f_disk (x) r.
wxx = wxy = wyx = wyy = 0.0
rad = {b: O.bodies[b].shape.radius for b in cd.diskBodies}
for (i, j, nx, ny, fn, ft, m, bonded, gap, l) in contacts:
    if j >= 0:
        continue
    fx, fy = -(fn * nx - ft * ny), -(fn * ny + ft * nx)  # on the disk
    reach = rad[i] + 0.5 * gap
    rx, ry = reach * nx, reach * ny
    wxx -= fx * rx / V; wxy -= fx * ry / V; wyx -= fy * rx / V; wyy -= fy * ry / V
gs = utils.getStress(V * 1.0)  # unit thickness: V [m^2] x 1 m
dev = max(abs(-gs[0][0] - (sxx - wxx)), abs(-gs[1][1] - (syy - wyy)), abs(-gs[0][1] - (sxy - wxy)),
          abs(-gs[1][0] - (syx - wyx)))
print(f'  [stress] core syy = {syy:.6g} Pa, of which walls {wyy:.4g}; utils.getStress yy = {-gs[1][1]:.6g}; '
      f'largest difference {dev:.2e} Pa')
check(dev < 1e-9 * max(abs(syy), 1.0), 'utils.getStress = core stress without the disk-wall terms (sign: YADE tension +)')

# 4. save / load in the middle of a stage
cd.stressScale = 3000.0
info = cd.beginStage('densify', sigmaStar=0.5, maxTime=1e9)
check(abs(O.dt - info['dt']) == 0 and cd.stage == 'densify' and not math.isnan(cd.sigmaWall), 'beginStage sets O.dt and syncs sigmaWall')
O.run(30, True)

def state_now():
    return ([tuple(O.bodies[i].state.pos) + tuple(O.bodies[i].state.vel) + (O.bodies[i].state.angVel[2],)
             for i in cd.diskBodies], cd.contactList(), cd.stageSteps, O.bodies[cd.topWallId].state.pos[1])

path = os.path.join(OUT, 'mid_stage.xml.bz2')
O.save(path)
O.saveTmp('mid')
O.run(40, True)
ref = state_now()
for how in ('file', 'tmp'):
    if how == 'file':
        O.load(path)
    else:
        O.loadTmp('mid')
    check(cd.stage == 'densify' and cd.stageSteps == 30, f'{how}: label, stage and its progress restored')
    O.run(40, True)
    got = state_now()
    check(got == ref, f'{how}: O.load then 40 steps == 40 uninterrupted steps (bit for bit)')

# 4b. a save whose cemcd state is damaged (one hex digit changed) is refused by O.load with a RuntimeError
# naming why, never rebuilt from the bodies behind the user's back
O.saveTmp('after_load_checks')
plain = os.path.join(OUT, 'mid_stage.xml')
O.save(plain)
text = open(plain).read()
at = text.find('cemcd-yade-')
k = next(i for i in range(at + 100, len(text)) if text[i] in '0123456789abcdef')
damaged = os.path.join(OUT, 'mid_stage_damaged.xml')
open(damaged, 'w').write(text[:k] + ('1' if text[k] == '0' else '0') + text[k + 1:])
try:
    O.load(damaged)
    refused = None
except Exception as e:  # YADE hands the engine's std::runtime_error over as a RuntimeError
    refused = f'{type(e).__name__}: {e}'
print(f'  [damaged save] {refused}')
check(at >= 0 and refused is not None and 'refused' in refused and 'CRC' in refused,
      'O.load refuses a save whose cemcd state has one changed hex digit, naming why')
O.loadTmp('after_load_checks')

# 5. the stage runs to its criterion; generateSample is the core's
last = cy.run_stage(cd, 'densify', sigmaStar=0.5, maxTime=20.0)
print(f'  [densify] done after {cd.stageSteps} steps, timed out: {cd.stageTimedOut}, p* = {last["p_star"]:.4g}, '
      f'e = {last["void_ratio"]:.4g}')
check(cd.stageDone, 'densify stage reaches its end')
s = CemcdEngine.generateSample(16, 7)
check(len(s['disks']) == 16 and abs(s['width'] - 4 * 1.6 * 0.01) < 1e-15, 'generateSample')

# 6. under tension a confinement stops once the sample has torn: at the core's default height bound (1.5 times
# the height at the stage start) or at the one asked for; flagged stageTorn, not stageTimedOut. beginStage
# right after O.loadTmp, before any step, also checks that a loaded engine uses the present scene.
O.saveTmp('before_tension')
for bound in (None, 1.2):
    O.loadTmp('before_tension')
    info = cd.beginStage('confine', sigmaStar=-1.0, maxTime=50.0,
                         **({} if bound is None else {'maxHeightRatio': bound}))
    while not cd.stageDone:
        O.step()
    ratio = (O.bodies[cd.topWallId].state.pos[1] - O.bodies[cd.bottomWallId].state.pos[1]) / info['height0']
    asked = 1.5 if bound is None else bound
    print(f'  [tension] maxHeightRatio {bound}: stopped after {cd.stageSteps} steps at height ratio {ratio:.4g}, '
          f'torn {cd.stageTorn}, timed out {cd.stageTimedOut}')
    check(cd.stageTorn and not cd.stageTimedOut and asked < ratio < asked + 0.3,
          f'confine at sigma* = -1 torn past a height ratio of {asked} ({"default" if bound is None else "asked"})')
try:
    cd.beginStage('confine', sigmaStar=-1.0, maxHeightRatio=0.0)
    check(False, 'beginStage refuses maxHeightRatio = 0')
except Exception as e:
    check('maxHeightRatio' in str(e), f'beginStage refuses maxHeightRatio = 0 ({e})')

# solver.warm_start as the attribute warmStart: a value outside [0, 1] is
# refused by the core's check, naming the setting; 0.9 is taken.
cd.warmStart = 1.5
try:
    O.step()
    check(False, 'warmStart = 1.5 is refused')
except Exception as e:
    check('warm_start' in str(e), f'warmStart = 1.5 is refused ({e})')
cd.warmStart = 0.9
O.step()
check(cd.warmStart == 0.9, 'warmStart = 0.9 is taken and the engine steps')

# Any [solver] key of the standalone case file through solverSettings, with
# its bounds and names (the core's one table of settings).
cd.solverSettings = 'method=nlgs_proximal proximal_stiffness=1e5'
O.step()
check(cd.solverSettings.startswith('method=nlgs_proximal'), 'solverSettings method=nlgs_proximal is taken and the engine steps')
cd.solverSettings = 'method=admm admm_penalty=2 admm_iterations=500'
O.step()
check(cd.solverSettings.startswith('method=admm'), 'solverSettings method=admm is taken and the engine steps')
for bad, name in (('tolerance=1', 'solver.tolerance'), ('proximal_stiffness=0.5', 'solver.proximal_stiffness'),
                  ('method=gauss', 'solver.method'), ('admm_relaxation=2', 'solver.admm_relaxation')):
    cd.solverSettings = bad
    try:
        O.step()
        check(False, f'solverSettings {bad!r} is refused')
    except Exception as e:
        check(name in str(e), f'solverSettings {bad!r} is refused naming {name} ({e})')
cd.solverSettings = ''

if failures:
    print(f'FAIL: plugin_checks: {len(failures)} failed: ' + '; '.join(failures))
    sys.exit(1)
print('PASS: plugin_checks: classes, forces, interactions, stress, save/load, stages, height bound, warmStart, solverSettings')
sys.exit(0)
