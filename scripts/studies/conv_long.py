#!/usr/bin/python3
"""Tables of the long steady-shear convergence study (scripts/studies/conv_long.sh).

    conv_long.py CSV LABEL=OUT [LABEL=OUT ...]

For each run OUT/runs/cs_seed{K}_sf{f}_tol{t}: peak q* and band thickness from summary.json; from the
shear rows of series.csv, over gamma >= 1.2 (the last 40 % of the shear): q*/p* (mean q* / mean p*), the
void ratio and the bonded fraction kappa (means), and kappa at gamma 0.3 and 0.5 (the small study's
steady shears end at 0.5). Writes every run to CSV and prints, per LABEL, mean +- std over seeds per
setting and the paired differences from (0.002, 1e-5) with their standard errors."""
from __future__ import annotations

import glob
import json
import os
import re
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from results_io import mean_std, write_csv  # noqa: E402

KEYS = ["peak_q_star", "q_over_p", "void_ratio", "kappa", "band_thickness_d", "kappa_at_0.3", "kappa_at_0.5"]
BASE = (0.002, 1e-5)


def load(out: str) -> dict:
    rows = {}
    for d in sorted(glob.glob(os.path.join(out, "runs", "cs_*"))):
        if not os.path.exists(os.path.join(d, "summary.json")):
            continue
        m = re.search(r"seed(\d+)_sf([\d.]+)_tol([\de.+-]+)$", d)
        seed, sf, tol = int(m[1]), float(m[2]), float(m[3])
        s = json.load(open(os.path.join(d, "summary.json")))["stages"][-1]
        a = np.genfromtxt(os.path.join(d, "series.csv"), delimiter=",", names=True, dtype=None, encoding=None)
        a = a[a["stage"] == "shear"]
        late = a["gamma"] >= 1.2
        rows[(sf, tol, seed)] = {
            "peak_q_star": s["peak_q_star"]["value"],
            "q_over_p": float(np.mean(a["q_star"][late]) / np.mean(a["p_star"][late])),
            "void_ratio": float(np.mean(a["void_ratio"][late])),
            "kappa": float(np.mean(a["kappa"][late])),
            "band_thickness_d": s["band_thickness_d"]["value"],
            "kappa_at_0.3": float(np.interp(0.3, a["gamma"], a["kappa"])),
            "kappa_at_0.5": float(np.interp(0.5, a["gamma"], a["kappa"])),
        }
    return rows


def main(argv: list[str]) -> None:
    out_csv, groups = argv[0], [g.split("=", 1) for g in argv[1:]]
    table = []
    for label, out in groups:
        rows = load(out)
        table += [[label, f"{k[0]:g}", f"{k[1]:g}", k[2]] + [f"{rows[k][x]:.6g}" for x in KEYS] for k in sorted(rows)]
        print(f"\n{label} ({out}):\n")
        print("| step_fraction | tol | seeds | " + " | ".join(KEYS) + " |")
        print("|---|---|---|" + "---|" * len(KEYS))
        settings = sorted({k[:2] for k in rows}, key=lambda x: (-x[0], -x[1]))
        for st in settings:
            sel = [rows[k] for k in rows if k[:2] == st]

            def cell(x):
                m, sd, n = mean_std([r[x] for r in sel])
                return f"{m:.3g} +- {sd:.2g}" if n > 1 else f"{m:.3g}"
            print(f"| {st[0]:g} | {st[1]:g} | {len(sel)} | " + " | ".join(cell(x) for x in KEYS) + " |")
        print(f"\npaired differences from {BASE}, mean +- standard error over the seeds both have:\n")
        for st in settings:
            if st == BASE:
                continue
            seeds = sorted(k[2] for k in rows if k[:2] == st and BASE + (k[2],) in rows)
            n = len(seeds)
            parts = []
            for x in ("kappa", "void_ratio", "q_over_p", "kappa_at_0.5"):
                m, sd, _ = mean_std([rows[st + (s,)][x] - rows[BASE + (s,)][x] for s in seeds])
                se = sd / np.sqrt(n) if n > 1 else float("nan")
                parts.append(f"{x} {m:+.3f} +- {se:.3f}")
            print(f"- ({st[0]:g}, {st[1]:g}), {n} seeds: " + "; ".join(parts))
    write_csv(out_csv, ["scheme", "step_fraction", "tol", "seed"] + KEYS, table)

if __name__ == "__main__":
    main(sys.argv[1:])
