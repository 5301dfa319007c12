#!/usr/bin/python3
"""Work-precision curves of the solvers on the fixtures (docs/solver.md).

For every fixture folder (state.bin and reference.bin, reference/solver/
fixtures/) and every method setting below, runs `cemcd bench --state DIR
--json` (one step from the saved state, measured against the reference
after every sweep and linear solve), keeps the JSON in OUT/runs/, and
draws per fixture the true velocity error, the stress error and the
natural-map residual against the CPU time (OUT/work_precision.png), with a
table of the CPU time each setting needs to reach a velocity error of 1e-3
(OUT/work_precision.md).

  /usr/bin/python3 scripts/solver/work_precision.py [--build build] [--out docs/solver] [--fixtures DIR ...]
"""
from __future__ import annotations

import argparse
import hashlib
import json
import math
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parents[2]

# (label, bench arguments). Each runs to its own stopping rule or cap; the
# curve is what it measured on the way.
SETTINGS = [
    ("nlgs, tol 1e-5 + drift (the studies)",
     ["--method", "nlgs", "--set", "solver.tol=1e-5", "--set", "solver.tol_max=1e-3", "--set", "solver.max_iter=3000",
      "--set", "solver.extrapolate=200"]),
    ("nlgs, 100k sweeps",
     ["--method", "nlgs", "--set", "solver.tol=1e-14", "--set", "solver.tol_max=1e-14", "--set",
      "solver.max_iter=100000", "--set", "solver.extrapolate=0", "--set", "solver.check_every=1000"]),
    ("nlgs_proximal, 100k sweeps",
     ["--method", "nlgs_proximal", "--set", "solver.tol=1e-14", "--set", "solver.tol_max=1e-14", "--set",
      "solver.max_iter=100000", "--set", "solver.check_every=1000"]),
    ("newton",
     ["--method", "newton", "--set", "solver.velocity_tol=1e-12", "--set", "solver.max_iter=100000"]),
    ("admm, 20k iterations",
     ["--method", "admm", "--set", "solver.tol=1e-14", "--set", "solver.tol_max=1e-14", "--set",
      "solver.max_iter=20000", "--set", "solver.check_every=10"]),
    ("admm, tol 1e-7 / 1.5e-6 (its stopping rule)",
     ["--method", "admm", "--set", "solver.tol=1e-7", "--set", "solver.tol_max=1.5e-6", "--set",
      "solver.max_iter=20000", "--set", "solver.check_every=10"]),
]


def run(cemcd: Path, fixture: Path, args: list[str], out: Path) -> dict:
    if out.exists():
        return json.loads(out.read_text())
    cmd = [str(cemcd), "bench", "--state", str(fixture), "--json", "--record-ratio", "1.2", *args]
    res = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if res.returncode != 0:
        raise SystemExit(f"work_precision: {' '.join(cmd)} failed: {res.stderr.strip()}")
    out.write_text(res.stdout)
    return json.loads(res.stdout)


def cpu_to_reach(records: list[dict], target: float) -> float | None:
    for r in records:
        e = r.get("velocity_error")
        if e is not None and e <= target:
            return r["cpu_s"]
    return None


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=str(HERE / "build"))
    ap.add_argument("--out", default=str(HERE / "docs" / "solver"))
    ap.add_argument("--fixtures", nargs="*", default=None, help="fixture folders (default: all with a reference)")
    a = ap.parse_args()
    cemcd = Path(a.build) / "standalone" / "cemcd"
    out = Path(a.out)
    (out / "runs").mkdir(parents=True, exist_ok=True)
    fixtures = [Path(f) for f in a.fixtures] if a.fixtures else sorted(
        p for p in (HERE / "reference" / "solver" / "fixtures").iterdir() if (p / "reference.bin").exists())
    if not fixtures:
        print("work_precision: no fixture with a reference.bin", file=sys.stderr)
        return 2
    results: dict[str, dict[str, dict]] = {}
    for f in fixtures:
        results[f.name] = {}
        for label, args in SETTINGS:
            # The same run (setting, arguments, state and reference bytes) is read back, not run again.
            digest = hashlib.sha1(json.dumps([label, args]).encode())
            for name in ("state.bin", "reference.bin"):
                digest.update((f / name).read_bytes())
            key = label.split(",")[0].replace(" ", "_") + "_" + digest.hexdigest()[:10]
            print(f"work_precision: {f.name}: {label}", file=sys.stderr)
            results[f.name][label] = run(cemcd, f, args, out / "runs" / f"{f.name}__{key}.json")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = len(fixtures)
    fig, axes = plt.subplots(3, n, figsize=(3.6 * n, 9.0), squeeze=False, sharex="col")
    for col, f in enumerate(fixtures):
        for label, _ in SETTINGS:
            recs = results[f.name][label]["records"]
            t = [max(r["cpu_s"], 1e-6) for r in recs]
            for row, key in enumerate(("velocity_error", "stress_error", "residual")):
                y = [r.get(key) for r in recs]
                pts = [(ti, yi) for ti, yi in zip(t, y) if yi is not None and yi > 0]
                if pts:
                    axes[row][col].loglog(*zip(*pts), label=label, lw=1.2)
        axes[0][col].set_title(f.name, fontsize=9)
        axes[0][col].axhline(1e-3, color="k", lw=0.6, ls=":")
        axes[2][col].set_xlabel("CPU time of the step, s")
    axes[0][0].set_ylabel("velocity error (M-norm, relative)")
    axes[1][0].set_ylabel("stress error (relative)")
    axes[2][0].set_ylabel("natural-map residual")
    axes[0][0].legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(out / "work_precision.png", dpi=110)

    lines = ["| fixture | disks | contacts | " + " | ".join(l for l, _ in SETTINGS) + " |",
             "|---|---:|---:|" + "---:|" * len(SETTINGS)]
    for f in fixtures:
        any_run = next(iter(results[f.name].values()))
        cells = []
        for label, _ in SETTINGS:
            d = results[f.name][label]
            t = cpu_to_reach(d["records"], 1e-3)
            final = d.get("velocity_error")
            end = f"{'stops' if d['report']['converged'] else 'capped'} at {final:.2g}, {d['cpu_s']:.3g} s"
            cells.append(f"{t:.3g} s ({end})" if t is not None else f"not reached ({end})")
        lines.append(f"| {f.name} | {any_run['disks']} | {any_run['contacts']} | " + " | ".join(cells) + " |")
    table = "\n".join(lines) + "\n"
    (out / "work_precision.md").write_text(
        "CPU time of one step to a true velocity error of 1e-3 (against the fixture's reference), and where "
        "each setting ends (stops: its own rule; capped: max_iter), by `scripts/solver/work_precision.py`.\n\n"
        + table)
    print(table)
    return 0


if __name__ == "__main__":
    sys.exit(main())
