"""Where the yield tests' peak q* depends on dt : the small study's conv_yield samples (400
disks, sigma* = 0.02) confined and sheared to gamma = 5e-4 with every step converged (max_iter 30,000), at
step fractions 0.001 down to 0.0000625, with variants (NLGS tol, Gauss-Seidel order). Writes OUT/runs.csv:
per run the peak (largest q*, the summary's yield point), q* at the first row, and q* at eps_q = 1e-4 and
3e-4 (after the peak).

  /usr/bin/python3 scripts/studies/yield_peak_dt.py [--cemcd BIN] [--small results/small] [--out results/yield-peak]

Needs the small study's conv samples (results/small/runs/conv_sample_seed{1,2,3}: `bash scripts/run_main.sh`
makes them). About a minute on one core.
"""
from __future__ import annotations

import argparse
import csv
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
STEP_FRACTIONS = ["0.001", "0.0005", "0.00025", "0.000125", "0.0000625"]
# name -> extra --set options (every variant converges each step: max_iter 30,000)
VARIANTS = {
    "base": [],
    "tol1e-6": ["solver.tol=1e-6"],
    "threads2": ["solver.threads=2"],  # another Gauss-Seidel order (parts.hpp)
}
TEMPLATE = "convy_seed1_sf0.0005_tol1e-05.toml"


def case_text(small: Path, seed: int, sf: str) -> str:
    t = (small / "cases" / TEMPLATE).read_text()
    t = t.replace('from = "../runs/conv_sample_seed1"', f'from = "{(small / "runs" / f"conv_sample_seed{seed}").resolve()}"')
    t = t.replace("step_fraction = 0.0005", f"step_fraction = {sf}")
    return t.replace("gamma_max = 0.01", "gamma_max = 0.0005")


def measure(run: Path) -> dict:
    rows = [r for r in csv.DictReader(open(run / "series.csv")) if r["stage"] == "shear"]
    e = [float(r["eps_q"]) for r in rows]
    q = [float(r["q_star"]) for r in rows]
    k = max(range(len(q)), key=lambda i: q[i])
    at = lambda x: next((qq for qq, ee in zip(q, e) if ee >= x), float("nan"))  # noqa: E731
    return {"peak_q_star": q[k], "peak_eps_q": e[k], "first_row_q_star": q[0], "q_star_at_eps_q_1e-4": at(1e-4),
            "q_star_at_eps_q_3e-4": at(3e-4), "max_sweeps": max(int(r["iterations"]) for r in rows),
            "unconverged_steps": sum(r["converged"] == "0" for r in rows), "shear_rows": len(rows)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cemcd", type=Path, default=ROOT / "build" / "standalone" / "cemcd")
    ap.add_argument("--small", type=Path, default=ROOT / "results" / "small")
    ap.add_argument("--out", type=Path, default=ROOT / "results" / "yield-peak")
    a = ap.parse_args(argv)
    for seed in (1, 2, 3):
        if not (a.small / "runs" / f"conv_sample_seed{seed}" / "summary.json").exists():
            print(f"yield_peak_dt: no sample {a.small}/runs/conv_sample_seed{seed} (run the small study first)",
                  file=sys.stderr)
            return 1
    (a.out / "cases").mkdir(parents=True, exist_ok=True)
    out_rows = []
    for variant, sets in VARIANTS.items():
        for seed in (1, 2, 3):
            for sf in STEP_FRACTIONS if variant == "base" else ["0.0005", "0.000125"]:
                name = f"{variant}_seed{seed}_sf{sf}"
                case = a.out / "cases" / f"{name}.toml"
                case.write_text(case_text(a.small, seed, sf))
                run = a.out / "runs" / name
                args = [str(a.cemcd), "run", str(case), "--out", str(run), "--set", "solver.max_iter=30000"]
                for s in sets:
                    args += ["--set", s]
                r = subprocess.run(args, capture_output=True, text=True)
                if r.returncode != 0:
                    print(f"yield_peak_dt: {name}: cemcd exited {r.returncode}: {r.stderr.strip()[-300:]}",
                          file=sys.stderr)
                    return 1
                m = measure(run)
                out_rows.append({"variant": variant, "seed": seed, "step_fraction": sf, **m})
                print(f"{variant:9s} seed {seed} sf {sf:9s} peak {m['peak_q_star']:.4f} at eps_q {m['peak_eps_q']:.1e}"
                      f"  q*(1e-4) {m['q_star_at_eps_q_1e-4']:.4f}  q*(3e-4) {m['q_star_at_eps_q_3e-4']:.4f}"
                      f"  max sweeps {m['max_sweeps']}", flush=True)
    with open(a.out / "runs.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(out_rows[0]))
        w.writeheader()
        w.writerows(out_rows)
    (a.out / "cemcd_version.txt").write_text(
        json.loads((a.out / "runs" / f"base_seed1_sf{STEP_FRACTIONS[0]}" / "summary.json").read_text())
        ["cemcd_version"] + "\n")
    print(a.out / "runs.csv")
    return 0


if __name__ == "__main__":
    sys.exit(main())
