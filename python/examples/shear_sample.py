#!/usr/bin/python3
"""Builds a cemented sample, shears it and plots q*(gamma) (docs/python.md).

    /usr/bin/python3 python/examples/shear_sample.py [--disks 256] [--gamma 0.1] [--out shear.png]

The sample: n disks aggregated and densified at sigma* = 0.01 (the paper's
laws: cemcd's defaults), then confined and sheared at sigma* = 0.05. q* and
gamma are read from the simulation every 10 steps of the shear by a
callback, and drawn with matplotlib. ~7 s at 256 disks on one core (1,750 steps).
"""
import argparse

import matplotlib

matplotlib.use("Agg")  # a file, no window
import matplotlib.pyplot as plt  # noqa: E402

import cemcd  # noqa: E402


def build_case(disks: int, gamma_max: float, sigma_star: float) -> cemcd.Case:
    case = cemcd.Case()
    case["sample.n"] = disks
    case["sample.seed"] = 3
    case["solver.max_iter"] = 300
    # construction: loose criteria, so that the sample is made in seconds
    case.add_stage("aggregate", step_fraction=0.01, ke_ratio=1e-2, max_time=3.0)
    case.add_stage("densify", sigma_star=0.01, step_fraction=0.05, speed_tol=1e-2, window_steps=10, max_time=20.0)
    # the test: confinement, then a shear at the same sigma*
    case.add_stage("confine", sigma_star=sigma_star, step_fraction=0.05, speed_tol=1e-2, window_steps=10,
                   max_time=20.0)
    case.add_stage("shear", sigma_star=sigma_star, gamma_max=gamma_max, step_fraction=0.002)
    return case


def shear_curve(case: cemcd.Case, every: int = 10):
    """Runs the case; returns gamma and q* of the shear stage, every `every` steps."""
    sim = cemcd.Simulation(case)
    while sim.stage_kind != "shear":
        sim.run_stage()
    gamma, q = [], []

    def record(s: cemcd.Simulation) -> None:
        o = s.observe()  # gamma from the stage's start (x_wall / H), q* = (s1 - s3) / (2 h sigma_a)
        gamma.append(o["gamma"])
        q.append(o["q_star"])

    sim.run_stage(callback=record, every=every)
    return gamma, q, sim


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--disks", type=int, default=256)
    ap.add_argument("--gamma", type=float, default=0.1, help="shear strain to reach (dimensionless)")
    ap.add_argument("--sigma", type=float, default=0.05, help="sigma* of the test (dimensionless)")
    ap.add_argument("--every", type=int, default=10, help="a point every this many steps")
    ap.add_argument("--out", default="shear.png")
    a = ap.parse_args()
    gamma, q, sim = shear_curve(build_case(a.disks, a.gamma, a.sigma), a.every)
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.plot(gamma, q, "-", lw=1)
    ax.set_xlabel(r"$\gamma$")
    ax.set_ylabel(r"$q^*$")
    ax.set_title(f"{sim.n_disks} cemented disks, $\\sigma^*$ = {a.sigma:g}")
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
    print(f"{a.out}: {len(q)} points, peak q* {max(q):.4f} at gamma {gamma[q.index(max(q))]:.4f}, "
          f"{sim.step_index} steps")


if __name__ == "__main__":
    main()
