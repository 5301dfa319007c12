"""Helpers for YADE scripts that use the cemcd plugin (libcemcd_yade.so).

Import after `import yade` (plain python3 with PYTHONPATH=<yade>/py, which is
what `scripts/yade/run_yade.sh --python` gives) or inside `yade -x`:

    import sys, os; sys.path.insert(0, os.path.join(REPO, 'scripts', 'yade'))
    import cemcd_yade as cy
    eng = cy.sample_scene(n=400, seed=1)          # O gets disks, walls, engine
    cy.run_stage(eng, 'aggregate', series)        # the core's stages
    ...

Everything physical is done by the core through CemcdEngine; this module only
builds scenes, loops O.step() and writes the standalone program's series.csv
columns.
"""
import json
import os
import sys

import yade
from yade import O, utils
from yade import CemcdEngine, CemcdMat  # provided by libcemcd_yade.so

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from series_csv import SeriesWriter  # noqa: E402

EXTRA_COLUMNS = ['syx', 'coordination', 'kinetic_energy', 'sigma_star', 'v_wall', 'wall_force_y', 'inertia_number']

PROTOCOL_ROW_STEPS = 100   # as the standalone program: a row every 100 steps in aggregate/densify/confine
SHEAR_ROW_GAMMA = 0.005    # ... and every 0.005 of gamma in a shear stage

# Paper Table I (construction / initial / residual) and the cohesionless reference.
CEMENTED = dict(h=0.1, sigma_a=30e3, mu_s=0.3, mu_r=0.0167, delta_c=0.005, omega=0.005, residual_h=0.0,
                residual_sigma_a=0.0, residual_mu_s=0.3, residual_mu_r=0.0, construction_mu_r=0.0)
COHESIONLESS = dict(CEMENTED, h=0.0, sigma_a=0.0, mu_r=0.0)


class Series(SeriesWriter):
    """series.csv with the standalone columns (+ the extra ones after them), a row per record(eng)."""

    def __init__(self, path, extra=True):
        super().__init__(path, EXTRA_COLUMNS if extra else ())

    def record(self, eng):
        return self.add(eng.observe())


def walls_and_cell(width, bottom, top, thickness=0.01):
    """Bottom and top walls as Box bodies (surfaces at y = bottom, top), and a
    periodic cell of the sample's width in x (large in y and z: only x matters)."""
    half = 0.5 * thickness
    ib = O.bodies.append(utils.box((0.5 * width, bottom - half, 0.0), (width, half, half), fixed=True))
    it = O.bodies.append(utils.box((0.5 * width, top + half, 0.0), (width, half, half), fixed=True))
    O.periodic = True
    O.cell.setBox((width, 10.0 * (top - bottom) + 1.0, 0.1))
    return ib, it


def add_disks(disks, mat):
    """Spheres of a 2D sample (x, y, r[, vx, vy]) with blockedDOFs='zXY'; returns their ids."""
    ids = []
    for d in disks:
        b = utils.sphere((d[0], d[1], 0.0), d[2], material=mat)
        if len(d) >= 5:
            b.state.vel = (d[3], d[4], 0.0)
        b.state.blockedDOFs = 'zXY'
        ids.append(O.bodies.append(b))
    return ids


def sample_scene(n, seed=1, d_mean=0.01, material=None, density=2600.0, label='cd', **engine_kw):
    """O gets the standalone program's generated sample (same n, seed: same disks),
    the two walls and a CemcdEngine (returned, also bound to `label`)."""
    O.reset()
    s = CemcdEngine.generateSample(n, seed, d_mean)
    mat = O.materials.append(CemcdMat(density=density, label='cemcdMat', **(material or CEMENTED)))
    add_disks(s['disks'], mat)
    ib, it = walls_and_cell(s['width'], s['bottom'], s['top'])
    # Exact walls and width (see simple_shear.scene_from_json).
    kw = dict(bottomWall=s['bottom'], topWall=s['top'], bottomWallId=ib, topWallId=it, periodicWidth=s['width'])
    kw.update(engine_kw)
    eng = CemcdEngine(label=label, dMean=d_mean, **kw)
    O.engines = [eng]
    O.dt = 1e-4  # replaced by each stage's own step
    eng.build()
    return eng


def run_stage(eng, kind, series=None, row_every=None, progress_every=None, row_gamma=SHEAR_ROW_GAMMA, **stage_kw):
    """Begin a core stage and step it to its end, writing rows as the standalone
    program does (protocol stages: every 100 steps; shear: every 0.005 of gamma;
    both: at the end; row_every=K: every K steps; row_gamma: the shear's row
    interval in gamma). Returns the last row."""
    info = eng.beginStage(kind, **stage_kw)
    every = row_every or PROTOCOL_ROW_STEPS
    next_k = 1
    while True:
        O.step()
        if eng.stageDone:
            break
        if series is not None:
            if kind == 'shear' and row_every is None:
                g = eng.stageGamma
                if g >= next_k * row_gamma:
                    series.record(eng)
                    while next_k * row_gamma <= g:
                        next_k += 1
            elif eng.stageSteps % every == 0:
                series.record(eng)
        if progress_every and eng.stageSteps % progress_every == 0:
            print(f'  [{kind}] step {eng.stageSteps}, t = {O.time:.4g} s, gamma = {eng.stageGamma:.4g}, '
                  f'{eng.iterations} sweeps', flush=True)
    last = series.record(eng) if series is not None else eng.observe()
    last['dt'] = info['dt']
    last['timed_out'] = eng.stageTimedOut
    last['torn'] = eng.stageTorn
    return last


def export_packing(eng, path):
    """A neutral description of the present sample (for soft_dem_shear.py and the
    cross-checks): width, walls, density, disks (x wrapped, y, r) by core id, and
    the pairs within delta_c (those bonded at the start of a test) with walls -1
    (bottom) / -2 (top)."""
    disks = eng.diskList()
    body_to_core = {d[0]: k for k, d in enumerate(disks)}
    mat = O.bodies[disks[0][0]].material
    contacts = []
    for (i, j, nx, ny, fn, ft, m, bonded, gap, l) in eng.contactList():
        contacts.append([body_to_core[i], body_to_core.get(j, j), gap, l, bool(bonded)])
    o = eng.observe()
    data = dict(width=eng.periodicWidth if eng.periodicWidth > 0 else O.cell.size[0],
                bottom=o['bottom_wall_y'], top=o['top_wall_y'],
                density=mat.density, d_mean=eng.dMean, stress_scale=eng.stressScale, delta_c=mat.delta_c,
                disks=[[d[1], d[2], d[7]] for d in disks], contacts=contacts, void_ratio=o['void_ratio'])
    with open(path, 'w') as f:
        json.dump(data, f)
    return data
