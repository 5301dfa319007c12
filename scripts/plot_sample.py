#!/usr/bin/python3
"""Draws a run's final state: every disk, coloured by its horizontal velocity
over the top wall's (bodies.csv; the wall's from summary.json's v_wall, or the
largest vx), and the bonded contacts as lines (contacts.csv).

  /usr/bin/python3 scripts/plot_sample.py RUN_DIR OUT.png [--title TEXT]
"""
from __future__ import annotations

import argparse
import csv
import json
import sys
from pathlib import Path


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", type=Path)
    ap.add_argument("out", type=Path)
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    with open(a.run / "bodies.csv") as f:
        disks = [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]
    if not disks:
        print(f"plot_sample: no disks in {a.run / 'bodies.csv'}", file=sys.stderr)
        return 2
    v_wall = None
    summary = a.run / "summary.json"
    if summary.exists():
        for st in json.loads(summary.read_text()).get("stages", []):
            v = st.get("v_wall", {}).get("value") if isinstance(st.get("v_wall"), dict) else None
            if v:
                v_wall = v
    if not v_wall:
        v_wall = max(abs(d["vx"]) for d in disks) or 1.0

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Circle

    xs = [d["x"] for d in disks]
    ys = [d["y"] for d in disks]
    aspect = (max(ys) - min(ys)) / max(max(xs) - min(xs), 1e-12)
    fig, ax = plt.subplots(figsize=(8.0, max(2.5, 8.0 * aspect * 0.9 + 1.0)))
    patches = [Circle((d["x"], d["y"]), d["r"]) for d in disks]
    col = PatchCollection(patches, cmap="viridis", linewidths=0.2, edgecolors="k")
    col.set_array([d["vx"] / v_wall for d in disks])
    col.set_clim(0.0, 1.0)
    ax.add_collection(col)
    rmax = max(d["r"] for d in disks)
    ax.set_xlim(min(xs) - rmax, max(xs) + rmax)
    ax.set_ylim(min(ys) - rmax, max(ys) + rmax)
    ax.set_aspect("equal")
    ax.set_xlabel("x, m")
    ax.set_ylabel("y, m")
    if a.title:
        ax.set_title(a.title, fontsize=9)
    fig.colorbar(col, ax=ax, label="v_x / v_wall", shrink=0.9, pad=0.02)
    fig.tight_layout()
    a.out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(a.out, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
