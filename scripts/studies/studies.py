"""The numerical studies of the paper (Figs. 8-19) and a convergence study, as
a set of `cemcd run` cases: what each run is, its case file, and which runs it
starts from (`[sample] from`). No running here (run_studies.py), no plotting
(plots.py).

Every run has a name (its folder OUT/runs/NAME and its case OUT/cases/NAME.toml)
and metadata (study, material, sigma*, ...) written to OUT/study.json, which
plots.py and report.py read.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field, asdict
from pathlib import Path

STRESS_SCALE, DENSITY, D_MEAN = 3000.0, 2600.0, 0.01  # the defaults of cemcd (Pa, kg/m^3, m)

# [solver] of the construction stages (aggregate, densify) and of the tests
# (confine, shear).
# The tests need tol 1e-5: at 1e-4 (measured, small-scale convergence study and the YADE shear
# cross-check) the NLGS leaves spurious creep that breaks bonds, so a cemented sample at sigma* = 0.02
# collapses (e 0.65 -> 0.40 at 1e-4, stays at 0.67 at 1e-5) and a cohesionless one shows a spurious
# shear strength (q*/p* 0.33 at 1e-4, 0.25 at 1e-5, 0.26 for YADE's soft DEM). See results/small_tol1e-4.
CONSTRUCTION_SOLVER = {"tol": 1e-3, "tol_max": 1e-1, "max_iter": 300}
# The tests follow the NLGS drift (solver.extrapolate, docs/solver.md): measured on the
# 1,024-disk shear at sigma* = 0.02, 342 sweeps per step against 1,373 and 5 steps at the sweep cap against
# 142, the velocities of a step as close to a 100,000-sweep solution as the plain NLGS's.
TEST_SOLVER = {"tol": 1e-5, "tol_max": 1e-3, "max_iter": 3000, "extrapolate": 200.0}
# The cohesionless steady shears start each step's NLGS from 0.9 of the last step's impulses (solver.warm_start;
# the other runs keep the full warm start, 1). The rigid disks' horizontal stress is statically indeterminate, and
# a full warm start carries whatever self-stress a step leaves into the next: in the cohesionless shears it grew
# with strain (paper scale, sigma* 0.1: sxx/syy 1.08 at gamma 0.04-0.09, 2.60 at 2.05-2.31, q*/p* 0.27 -> 0.45;
# the state at gamma 1.807 re-solved from zero impulses: sxx 297 Pa instead of 693, q*/p* 0.273 instead of
# 0.387). At 1,024 disks (gamma 0.25-0.5) 0.9 gives sxx/syy 1.05 and q*/p* 0.278 against 1.92 and 0.396, the
# volume measures unchanged (e 0.239 / 0.237); q*/p* 0.278 is also the soft-DEM (YADE) value's range (0.26,
# above). The cemented shears build little (paper scale, sigma* 0.15: sxx/syy 1.02 -> 1.15 by gamma 2; 1,024
# disks at 0.3: 0.96 at w 0.9 against 0.99), so they keep 1 (docs/solver.md, warm_start).
COH_STEADY_SOLVER = {**TEST_SOLVER, "warm_start": 0.9}

# The cohesionless reference material: no cement (h = sigma_a = 0), no rolling
# friction, in all three law tables; stress_scale stays at its default 3 kPa.
COHESIONLESS_LAWS = {t: {"h": 0.0, "sigma_a": 0.0, "mu_r": 0.0} for t in ("construction", "initial", "residual")}

# The yield tests' (and Fig. 19's) shear time step. Their peak comes within a few steps, while the NLGS
# lets a bonded network creep by what its tolerance leaves per step: at dt = 0.002 <d> / v_wall the creep
# takes up the first steps' strain and bonds break before the rigid peak is reached. Measured on the small
# yield tests (1,024 disks, tol 1e-5), peak q* at step_fraction 0.002 / 0.0005 / 0.00025: sigma* 0:
# 0.0442 / 0.0499 / 0.0501; sigma* -0.05: 0.0330 / 0.0372 / 0.0374 (tol 1e-6 at 0.002: 0.0481). 0.0005 is
# within 0.5 % of the next halving; see the conv_yield study. Paper scale, sigma* 0: 0.0487 / 0.0613 / 0.0632
# (within 3 %; its first 4 steps stop at the sweep cap at either dt).
YIELD_STEP_FRACTION = 0.0005
# The convergence study (docs/studies.md): 400 disks at sigma* = 0.02 sheared to gamma 0.3, one setting at a
# time against the studies' own (base: shear step fraction, tol): dt doubled and halved, tol tightened and loosened.
CONV = {"n": 400, "sigma": 0.02, "gamma_max": 0.3, "base": [0.002, 1e-5],
        "settings": [[0.004, 1e-5], [0.002, 1e-5], [0.001, 1e-5], [0.002, 3e-6], [0.002, 1e-4]],
        "seeds": [1, 2, 3]}

# The yield peak's convergence study: as "conv" (same samples), to gamma 0.01 (the peak and its 0.005 of
# eps_q of plastic flow), around YIELD_STEP_FRACTION.
CONV_YIELD = {"n": 400, "sigma": 0.02, "gamma_max": 0.01, "base": [YIELD_STEP_FRACTION, 1e-5],
              "settings": [[0.001, 1e-5], [YIELD_STEP_FRACTION, 1e-5], [0.00025, 1e-5], [YIELD_STEP_FRACTION, 3e-6]],
              "seeds": [1, 2, 3]}

# The cemented steady shears (and their convergence study, "conv") count only a bond's motion at a threshold
# towards its rupture (contact.rupture = "plastic", docs/studies.md): with the paper's
# displacement measure the NLGS creep of sticking bonds (what tol leaves each step, ~tol x dt per unit of
# strain) breaks bonds, and their bonded fraction and e at gamma 1.2-2 moved with dt and tol beyond the
# seed scatter (results/conv-long/: kappa 0.50 / 0.63 / 0.71 at step_fraction 0.004 / 0.002 / 0.001, 0.78
# at tol 1e-6). With "plastic" (same runs) kappa is 0.77 / 0.80 at 0.002 / 0.001 and tol 1e-5, as the
# displacement measure's at tol 1e-6; both measures agree in the converged model, where a sticking bond does
# not move. The yield and Fig. 19 tests keep the paper's measure at their smaller dt (conv_yield study).
STEADY_CONTACT = {"rupture": "plastic"}  # protocol v1's (PROTOCOLS below)

# How the samples and the steady shears are made. A study folder records the protocol it was made with
# (OUT/study.json "protocol"; run_studies.py --protocol chooses, a folder made before protocols had names
# is "v1"). Each protocol lists where it departs from the paper (Sec. III) and why; report.py prints that.
PROTOCOLS = {
    # What results/paper-study ran (10,000 disks), and what results/small runs: a scale-down that reproduces
    # bit for bit the runs it made.
    "v1": {
        "densify_from": "previous",      # each densified sample from the one at the previous sigma*
        "aggregate_max_time": 200.0,     # s: the aggregation stops at its criterion or here
        "steady_rupture": "plastic",     # contact.rupture of the cemented steady shears
        "variant_rupture": "displacement",  # ... beside them, at the scale's steady_spec_rupture_sigma
        "variant_sigma": "steady_spec_rupture_sigma",
        "steady_every_step_to_gamma": 0.0,  # no rows every step at the shear's start
        "scale": {},                     # per-scale overrides of SCALES
        "departures": [
            "densification along one loading path: each densified sample starts from the one at the previous "
            "sigma*, not from the finished aggregate (it settles faster; the paper densifies each sample from "
            "the aggregate)",
            "the aggregation stops at its criterion (ke_ratio 1e-3) or at max_time = 200 s of simulated time, "
            "whichever comes first (the paper runs it until the velocities vanish)",
            "the cemented steady shears count towards Omega only a bond's motion in steps at a threshold "
            "(contact.rupture = plastic): with the paper's displacement rule the creep the NLGS tolerance leaves "
            "breaks sticking bonds and kappa moved with dt and tol (results/conv-long); the paper's rule runs "
            "beside them only at the scale's steady_spec_rupture_sigma (paper scale: 0.02)",
            "the steady shears end at gamma = 2.5 (the paper's), where the volume at sigma* 0.02 still moves",
            "the steady shears write a row every 0.005 of gamma: their rigid initial peak (within ~1e-4 of "
            "eps_q) falls between rows",
        ],
    },
    # The paper's protocol (Sec. III) where v1 departs from it. Defined here, to be run once the solver makes
    # 10,000-disk shears to gamma 4 affordable.
    "paper": {
        "densify_from": "aggregate",
        # The paper runs the aggregation "until their velocity finally vanishes": to its own criterion (ke_ratio
        # 1e-3); max_time is only a bound against a run that never settles.
        "aggregate_max_time": 5000.0,
        "steady_rupture": "displacement",   # the paper's rule (docs/model.md: every motion counts towards Omega)
        "variant_rupture": "plastic",       # ... and the studies' plastic measure beside it at every sigma*
        "variant_sigma": "steady_sigma",
        "steady_every_step_to_gamma": 0.01,  # the rigid peak of a steady shear comes within ~1e-4 of eps_q
        "scale": {
            "paper": {
                # The volume at sigma* 0.02 still moves at gamma 2.5 (v1): to 4, the steady state over
                # gamma >= 0.6 gamma_max = 2.4.
                "steady_gamma_max": 4.0,
                # Looser and denser samples, towards the paper's e range 0.213-0.775 (Fig. 19): v1's
                # 0.01-1 gave e 0.323-0.568.
                "densify_sigma": [0.001, 0.003, 0.01, 0.03, 0.1, 0.3, 1.0, 3.0],
            },
        },
        "departures": [
            "the tests' time step and NLGS tolerance are this model's choice (the paper states neither): see the "
            "convergence studies",
        ],
    },
}

SCALES = {
    # Fits in ~30 min on 2 shared cores (measured: see the report).
    "small": {
        "protocol": "v1",
        "n": 1024,
        # Densification: equilibrium when the rms speed < 1e-2 v_ref (default 1e-3), at most 100 s:
        # the default criterion is not met within 200 s at sigma* = 0.01 and dominated the cost.
        "densify": {"speed_tol": 1e-2, "max_time": 100.0},
        "confine_max_steps": 3000,  # confinement at most ~3000 steps (tension tests do not come to rest)
        # The confinement before a shear: equilibrium at rms speed < 1e-2 v_ref (K0 runs: the default 1e-3).
        "test_confine": {"speed_tol": 1e-2},
        # Densified along one loading path: each sample from the previous one (see build_runs).
        "densify_sigma": [0.01, 0.03, 0.1, 0.3, 1.0],
        "k0_sigma": [-0.08, -0.04, 0.0, 0.02, 0.05, 0.1, 0.2, 0.4],
        "k0_coh_sigma": [0.02, 0.1, 0.2, 0.4],
        "yield_sigma": [-0.05, 0.0, 0.02, 0.05, 0.1, 0.2],
        "yield_gamma_max": 0.04,
        "steady_sigma": [0.02, 0.08, 0.15, 0.3],
        "steady_gamma_max": 0.5,  # at tol 1e-5 a 1024-disk shear step takes ~3000 sweeps: ~1 h per 0.8 of gamma
        "steady_coh_sigma": [0.1],
        "surface": {0.1: [0.0, 0.3], 1.0: [0.0, 1.0]},
        # Steady shears: dt = 0.002 <d> / v_wall (default rule: 0.001), with STEADY_CONTACT (above): their
        # bonded fraction moves by +0.03 +- 0.02 at 0.001 by gamma 2 (results/conv-long/, "plastic").
        "shear_step_fraction": 0.002,
        "yield_step_fraction": YIELD_STEP_FRACTION,
        "conv": CONV,
        "conv_yield": CONV_YIELD,
    },
    # The paper's: 10000 disks (hours; resumable).
    "paper": {
        "protocol": "paper",
        "n": 10000,
        # The small scale's criteria (measured at 10000 disks: aggregation + densification at sigma* = 0.01 with
        # these took 1,034 s on a loaded machine; the default speed_tol 1e-3 was not met after 3,300 s).
        "densify": {"speed_tol": 1e-2, "max_time": 100.0},
        "confine_max_steps": 3000,  # as the small scale: at 10000 disks a confinement step costs ~0.2 s (3000 sweeps, the cap)
        "test_confine": {"speed_tol": 1e-2},
        "densify_sigma": [0.01, 0.03, 0.1, 0.3, 1.0],
        "k0_sigma": [-0.12, -0.08, -0.04, 0.0, 0.02, 0.05, 0.1, 0.15, 0.2, 0.3, 0.4],
        "k0_coh_sigma": [0.02, 0.05, 0.1, 0.2, 0.3, 0.4],
        "yield_sigma": [-0.1, 0.0, 0.02, 0.05, 0.1, 0.2],
        # The peak comes within the first eps_q 1e-3 (rows every step); its 0.005 of plastic flow and Fig. 11
        # (drawn to eps_q 0.01) end well before gamma 0.02. At step_fraction 0.0005, yield_s0 takes ~20 s of CPU
        # per 0.001 of gamma here (0.05 was ~800 s per test at sigma* 0).
        "yield_gamma_max": 0.02,
        "steady_sigma": [0.02, 0.08, 0.15, 0.3],
        "steady_gamma_max": 2.5,
        "steady_coh_sigma": [0.02, 0.1, 0.3],
        # A shear to gamma 2.5 takes ~90,000 steps at ~0.15 s: a checkpoint every 2,000 (~5 min, 2.3 MB) loses
        # little to a stop (the default 20,000 would lose up to an hour).
        "steady_checkpoint_every": 2000,
        # The cemented steady shears at these sigma* also with the paper's rupture measure ("displacement"):
        # the one at 0.02 ran with it to gamma 2.5 before the studies' shears took "plastic".
        "steady_spec_rupture_sigma": [0.02],
        "surface": {0.1: [-0.1, 0.0, 0.1, 0.3], 1.0: [-0.1, 0.0, 0.3, 1.0]},
        # As the small scale. The convergence study (results/small/report.md) finds that dt = 0.004 and
        # 0.001 <d> / v_wall move peak q* and the void ratio by more than the seed scatter of 3 seeds at 0.002
        # (the scatter of the band thickness and of q*/p* covers them); 0.002 is the middle of the three.
        # Sheared further (gamma 2.0, 5 seeds: scripts/studies/conv_long.sh, results/conv-long/), the bonded
        # fraction was not converged at 0.002 and tol 1e-5 with the paper's rupture measure (biased low; docs/studies.md);
        # the steady shears now use STEADY_CONTACT. The paper-scale
        # steady shear at sigma* = 0.02 (results/paper-study/) ran with the paper's measure.
        "shear_step_fraction": 0.002,
        "yield_step_fraction": YIELD_STEP_FRACTION,
        "conv": CONV,
        "conv_yield": CONV_YIELD,
    },
}


@dataclass
class Run:
    name: str
    study: str                  # samples, k0, yield, steady, surface, conv, conv_yield (conv_sample: their samples)
    case: dict                  # the case as nested dicts/lists (written as TOML)
    deps: list = field(default_factory=list)   # runs it starts from
    meta: dict = field(default_factory=dict)   # material, sigma_star, densify_sigma, ...


def fmt_sigma(s: float) -> str:
    return f"{s:g}".replace("-", "m")


# ---------------------------------------------------------------- TOML
def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        r = repr(v)
        return r if ("." in r or "e" in r or "inf" in r or "nan" in r) else r + ".0"
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"no TOML for {v!r}")


def to_toml(case: dict, header: str = "") -> str:
    """Tables (dict values) as [name], lists of dicts as [[name]]."""
    out = [f"# {line}" for line in header.splitlines()] if header else []
    for name, body in case.items():
        blocks = body if isinstance(body, list) else [body]
        for b in blocks:
            out.append("")
            out.append(f"[[{name}]]" if isinstance(body, list) else f"[{name}]")
            for k, v in b.items():
                out.append(f"{k} = {_toml_value(v)}")
    return "\n".join(out).lstrip("\n") + "\n"


# ---------------------------------------------------------------- cases
def _laws(material: str) -> dict:
    return {k: dict(v) for k, v in COHESIONLESS_LAWS.items()} if material == "coh" else {}


# Under tension a stage stops once the top wall is 1.5 times as high as at its start: the sample has torn
# and the wall leaves with its attached disks (a test that holds dilates by a few percent at most). Before
# this, a torn paper-scale test ran on to its max_time, ~40 min of CPU with nothing left to measure.
TORN_HEIGHT_RATIO = 1.5  # dimensionless


def _confine(sigma: float, max_steps: int) -> dict:
    """Confinement, stopped at the equilibrium criterion or after about `max_steps` steps: max_time is
    max_steps dt with the stage's dt rule (0.05 <d> / v_ref, v_ref = sqrt(max(|sigma|, 0.01 scale) / rho))."""
    v_ref = math.sqrt(max(abs(sigma), 0.01) * STRESS_SCALE / DENSITY)
    st = {"kind": "confine", "sigma_star": sigma, "max_time": round(max_steps * 0.05 * D_MEAN / v_ref, 4)}
    if sigma < 0:
        st["max_height_ratio"] = TORN_HEIGHT_RATIO
    return st


def _test_confine(sigma: float, P: dict) -> dict:
    return {**_confine(sigma, P["confine_max_steps"]), **P["test_confine"]}


def _nominal_height(n: int) -> float:
    """Sample height, m, estimated for n disks (<d^2> = 1.12 <d>^2 for diameters uniform in [0.4, 1.6] <d>, width
    ceil(sqrt n) 1.6 <d>, solid fraction 0.5 at the loosest)."""
    width = math.ceil(math.sqrt(n)) * 1.6 * D_MEAN
    return n * math.pi / 4 * 1.12 * D_MEAN ** 2 / 0.5 / width


def _shear(sigma: float, gamma_max: float, step_fraction, n: int = 0) -> dict:
    st = {"kind": "shear", "sigma_star": sigma, "gamma_max": gamma_max}
    if sigma < 0 and n:
        # Under tension the sample can tear apart: the top wall then leaves with its attached disks, the
        # height grows and gamma = x_wall / H never reaches gamma_max. Stop after 3 times the time the shear
        # would take at the loosest height (timed_out in summary.json says it happened).
        v_wall = 0.01 * math.sqrt(max(abs(sigma), 0.02) * STRESS_SCALE / DENSITY)
        st["max_time"] = round(3 * gamma_max * _nominal_height(n) / v_wall, 1)
    if sigma < 0:
        st["max_height_ratio"] = TORN_HEIGHT_RATIO
    if step_fraction:
        st["step_fraction"] = step_fraction
    return st


def _from_case(src: str, material: str, stages: list, solver: dict, checkpoint_every: int = 20000,
               rows_every_step: bool = False, contact: dict | None = None) -> dict:
    """A test from sample `src`. rows_every_step: a series row every step (tests whose q* peaks within their
    first few steps), else each stage kind's default rows. contact: its [contact] table (e.g. STEADY_CONTACT)."""
    case = {"sample": {"from": f"../runs/{src}"}, "solver": dict(solver)}
    if contact:
        case["contact"] = dict(contact)
    case.update(_laws(material))
    case["stage"] = stages
    case["output"] = {"checkpoint_every": checkpoint_every}
    if rows_every_step:
        case["output"]["every"] = 1
    return case


def _yield_case(src: str, sigma: float, P: dict, sf: float, n: int) -> dict:
    """A yield test (Figs. 11, 12 and 19): confinement, then a short shear, from sample `src`. It writes a
    series row every step: q* rises to its peak within a few steps (small scale: gamma 3e-4 to 5e-4 at
    sigma* = -0.05 and 0) and is softening by gamma 1.5e-3, so the default row every 0.005 of gamma misses
    the peak (it read q* = 0.0068 at sigma* = 0, where the peak is 0.044), and under tension the pulling
    wall runs away after it (docs/studies.md)."""
    stages = [_test_confine(sigma, P), _shear(sigma, P["yield_gamma_max"], sf, n)]
    return _from_case(src, "cem", stages, TEST_SOLVER, rows_every_step=True)


def protocol_of(scale: str, protocol: str | None = None) -> str:
    """The protocol a study of `scale` uses: `protocol`, else the scale's default."""
    name = protocol or SCALES[scale]["protocol"]
    if name not in PROTOCOLS:
        raise SystemExit(f"studies: protocol {name!r}: not one of {', '.join(PROTOCOLS)}")
    return name


def params(scale: str, protocol: str | None = None) -> dict:
    """The numbers of a study: the scale's, with the protocol's overrides for that scale."""
    name = protocol_of(scale, protocol)
    return {**SCALES[scale], **PROTOCOLS[name]["scale"].get(scale, {}), "protocol": name}


def _rupture_contact(rupture: str) -> dict | None:
    """The [contact] table of a cemented shear with this rupture measure (none: the paper's displacement)."""
    return None if rupture == "displacement" else {"rupture": rupture}


def build_runs(scale: str, protocol: str | None = None) -> list[Run]:
    P = params(scale, protocol)
    Q = PROTOCOLS[P["protocol"]]
    n = P["n"]
    sf = P["shear_step_fraction"]
    sf_yield = P["yield_step_fraction"]
    runs: list[Run] = []

    # (a) samples: an aggregation per material, then densifications from it.
    for mat in ("cem", "coh"):
        agg = f"agg_{mat}"
        case = {"sample": {"n": n, "seed": 1}, "solver": dict(CONSTRUCTION_SOLVER)}
        case.update(_laws(mat))
        case["stage"] = [{"kind": "aggregate", "ke_ratio": 1e-3, "max_time": Q["aggregate_max_time"]}]
        case["output"] = {"checkpoint_every": 5000}
        runs.append(Run(agg, "samples", case, [], {"material": mat, "kind": "aggregate"}))
        # v1, one loading path: the sample densified at sigma*_k starts from the one at sigma*_(k-1) (the
        # aggregate for the first), as an oedometric loading in steps; it settles much faster than a
        # loose aggregate loaded at once, and e(sigma*) is then the loading curve of Fig. 8. The paper's
        # protocol densifies each sample from the finished aggregate.
        prev = agg
        for s in sorted(P["densify_sigma"]):
            if Q["densify_from"] == "aggregate":
                prev = agg
            name = f"dens_{mat}_s{fmt_sigma(s)}"
            case = _from_case(prev, mat, [{"kind": "densify", "sigma_star": s, **P["densify"]}],
                              CONSTRUCTION_SOLVER, 5000)
            runs.append(Run(name, "samples", case, [prev], {"material": mat, "kind": "densify", "sigma_star": s,
                                                            "from": prev}))
            prev = name

    ref = {"cem": "dens_cem_s0.01", "coh": "dens_coh_s0.01"}

    # (b) K0: confinement only.
    for mat, sigmas in (("cem", P["k0_sigma"]), ("coh", P["k0_coh_sigma"])):
        for s in sigmas:
            name = f"k0_{mat}_s{fmt_sigma(s)}"
            runs.append(Run(name, "k0", _from_case(ref[mat], mat, [_confine(s, P["confine_max_steps"])], TEST_SOLVER), [ref[mat]],
                            {"material": mat, "sigma_star": s, "densify_sigma": 0.01}))

    # (c) yield tests: confine + short shear.
    for s in P["yield_sigma"]:
        name = f"yield_s{fmt_sigma(s)}"
        runs.append(Run(name, "yield", _yield_case(ref["cem"], s, P, sf_yield, n), [ref["cem"]],
                        {"material": "cem", "sigma_star": s, "densify_sigma": 0.01}))

    # (d) steady state: confine + long shear; the cohesionless reference too. The cemented ones with the
    # protocol's rupture measure (v1: STEADY_CONTACT, plastic; the paper's: displacement).
    def steady_case(mat: str, s: float, rupture: str | None) -> dict:
        stages = [_test_confine(s, P), _shear(s, P["steady_gamma_max"], sf, n)]
        solver = COH_STEADY_SOLVER if mat == "coh" else TEST_SOLVER
        case = _from_case(ref[mat], mat, stages, solver, P.get("steady_checkpoint_every", 20000),
                          contact=_rupture_contact(rupture) if rupture else None)
        if Q["steady_every_step_to_gamma"] > 0:
            case["output"]["every_step_to_gamma"] = Q["steady_every_step_to_gamma"]
        return case

    for mat, sigmas in (("cem", P["steady_sigma"]), ("coh", P["steady_coh_sigma"])):
        for s in sigmas:
            name = f"steady_{mat}_s{fmt_sigma(s)}"
            meta = {"material": mat, "sigma_star": s, "densify_sigma": 0.01}
            if mat == "cem":
                meta["rupture"] = Q["steady_rupture"]
            runs.append(Run(name, "steady", steady_case(mat, s, Q["steady_rupture"] if mat == "cem" else None),
                            [ref[mat]], meta))
    # The same cemented shear with the other rupture measure: beside the steady shears, not among them.
    variant = Q["variant_rupture"]
    for s in P.get(Q["variant_sigma"], []):
        runs.append(Run(f"steady_cem_s{fmt_sigma(s)}_{variant}", "steady_rupture", steady_case("cem", s, variant),
                        [ref["cem"]], {"material": "cem", "sigma_star": s, "densify_sigma": 0.01,
                                       "rupture": variant}))

    # (e) Fig. 19: yield surfaces of denser samples (0.01: the yield tests above).
    for dens, sigmas in P["surface"].items():
        src = f"dens_cem_s{fmt_sigma(dens)}"
        for s in sigmas:
            name = f"surf_d{fmt_sigma(dens)}_s{fmt_sigma(s)}"
            runs.append(Run(name, "surface", _yield_case(src, s, P, sf_yield, n), [src],
                            {"material": "cem", "sigma_star": s, "densify_sigma": dens}))

    # (f) convergence: 400 disks, shear at sigma* = 0.02, dt and tol varied, seeds; "conv" for the steady
    # shears' dt, "conv_yield" for the yield tests' (shorter), on the same samples.
    C = P["conv"]
    for seed in C["seeds"]:
        src = f"conv_sample_seed{seed}"
        case = {"sample": {"n": C["n"], "seed": seed}, "solver": dict(CONSTRUCTION_SOLVER),
                "stage": [{"kind": "aggregate", "ke_ratio": 1e-3, "max_time": 200.0},
                          {"kind": "densify", "sigma_star": 0.01, **P["densify"]}],
                "output": {"checkpoint_every": 5000}}
        runs.append(Run(src, "conv_sample", case, [], {"material": "cem", "seed": seed}))
    for study, prefix in (("conv", "conv"), ("conv_yield", "convy")):
        C = P[study]
        for seed in C["seeds"]:
            src = f"conv_sample_seed{seed}"
            for f, tol in C["settings"]:
                name = f"{prefix}_seed{seed}_sf{f:g}_tol{tol:g}"
                solver = {"tol": tol, "tol_max": 100 * tol, "max_iter": TEST_SOLVER["max_iter"],
                          "extrapolate": TEST_SOLVER["extrapolate"]}
                stages = [_test_confine(C["sigma"], P), _shear(C["sigma"], C["gamma_max"], f)]
                # Its peak q* comes within a few steps, as in the yield tests. "conv" checks the steady
                # shears' settings, so it has their rupture measure; "conv_yield" the yield tests'.
                case = _from_case(src, "cem", stages, solver, rows_every_step=True,
                                  contact=_rupture_contact(Q["steady_rupture"]) if study == "conv" else None)
                runs.append(Run(name, study, case, [src],
                                {"material": "cem", "seed": seed, "step_fraction": f, "tol": tol,
                                 "sigma_star": C["sigma"]}))
    return sorted(runs, key=_priority)


def _priority(r: Run) -> int:
    """Start order among the runs that are ready: the samples the tests start from, then the studies
    from the cheapest (so that an interrupted study has as many figures as possible), the long steady-state
    shears last."""
    if r.study == "samples":
        return 0 if (r.meta.get("kind") == "aggregate" or r.meta.get("sigma_star") == 0.01) else 4
    return {"k0": 1, "yield": 2, "surface": 5, "conv_sample": 6, "conv": 7, "conv_yield": 7, "steady": 8,
            "steady_rupture": 9}.get(r.study, 9)


STUDY_OF_ONLY = {
    # --only NAME selects these studies (and what they start from).
    "samples": {"samples"}, "k0": {"k0"}, "yield": {"yield"}, "steady": {"steady", "steady_rupture"},
    "surface": {"surface"}, "conv": {"conv", "conv_yield", "conv_sample"},
}


def select(runs: list[Run], only: list[str] | None) -> list[Run]:
    """The runs of the studies (or run names) in `only`, with their dependencies."""
    if not only:
        return runs
    by_name = {r.name: r for r in runs}
    wanted: set[str] = set()
    for o in only:
        if o in STUDY_OF_ONLY:
            wanted |= {r.name for r in runs if r.study in STUDY_OF_ONLY[o]}
        elif o in by_name:
            wanted.add(o)
        else:
            raise SystemExit(f"run_studies: --only {o}: not a study ({', '.join(STUDY_OF_ONLY)}) nor a run name")
    todo = list(wanted)
    while todo:
        for d in by_name[todo.pop()].deps:
            if d not in wanted:
                wanted.add(d)
                todo.append(d)
    return [r for r in runs if r.name in wanted]


def write_cases(runs: list[Run], out: Path, scale: str, protocol: str | None = None) -> None:
    (out / "cases").mkdir(parents=True, exist_ok=True)
    for r in runs:
        header = f"cemcd study '{r.study}' ({scale} scale), run {r.name}; written by scripts/studies/run_studies.py"
        text = to_toml(r.case, header)
        path = out / "cases" / f"{r.name}.toml"
        if not path.exists() or path.read_text() != text:  # keep the file (and its mtime) when unchanged
            path.write_text(text)
    P = params(scale, protocol)
    Q = PROTOCOLS[P["protocol"]]
    manifest = {"scale": scale, "protocol": P["protocol"],
                "protocol_def": {k: v for k, v in Q.items() if k != "scale"},
                "params": {k: v for k, v in P.items() if k != "surface"},
                "surface": {f"{k:g}": v for k, v in P["surface"].items()},
                "runs": [{"name": r.name, "study": r.study, "deps": r.deps, "meta": r.meta} for r in runs]}
    (out / "study.json").write_text(json.dumps(manifest, indent=1) + "\n")
