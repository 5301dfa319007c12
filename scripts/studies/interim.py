#!/usr/bin/python3
"""Interim figure of a study's steady shears (paper Figs. 13-18): the finished
ones beside those still running or stopped at a checkpoint, each drawn to the
last row it has written, so that a multi-day paper-scale study can be read
before it ends.

    interim.py OUT      # writes OUT/interim/steady_shears.{png,csv} and steady_profiles.{png,csv}

It reads only. A run in progress is read from runs/NAME/series.csv.tmp and
profile.csv.tmp, which cemcd flushes at each checkpoint (their last line may
be half written: it is left out), and is labelled "in progress, gamma <= G".
The report (report.py) judges finished runs only; nothing here enters it.
kappa is left empty for a cohesionless run: its "bonds" have zero strength (h = sigma_a = 0), so the
fraction that cemcd still counts as bonded for it (zero-strength bonds not yet broken) is not the
paper's kappa.
"""
from __future__ import annotations

import csv
import io
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from results_io import Study, _num, write_csv  # noqa: E402

CURVE_COLUMNS = ["gamma", "p_star", "q_star", "V_over_V0", "void_ratio", "kappa", "band_kappa",
                 "band_thickness_d", "band_void_ratio"]
PANELS = [("q_star", "q*"), ("p_star", "p*"), ("V_over_V0", "V/V0"), ("kappa", "kappa (whole sample; cemented only)"),
          ("band_thickness_d", "band thickness H/<d>"), ("band_void_ratio", "void ratio in the band")]
PROFILE_COLUMNS = ["y_over_ywall", "x_over_xwall", "void_ratio", "kappa"]
KAPPA_COLUMNS = {"kappa", "band_kappa"}  # undefined for a cohesionless run (module docstring)


def without_kappa(columns: list[str], rows: list[list[float]]) -> list[list[float]]:
    """rows with their kappa columns set to nan (written empty, as cemcd writes an undefined quantity)."""
    drop = [i for i, k in enumerate(columns) if k in KAPPA_COLUMNS]
    return [[float("nan") if i in drop else x for i, x in enumerate(r)] for r in rows]


def complete_rows(path: Path) -> list[dict]:
    """The rows of a CSV file being written: a last line without its newline is left out."""
    try:
        text = path.read_text()
    except OSError:
        return []
    if text and not text.endswith("\n"):
        text = text[:text.rfind("\n") + 1]
    rows = list(csv.DictReader(io.StringIO(text)))
    return [r for r in rows if None not in r.values()]


def run_curves(st: Study, name: str) -> tuple[str, list[list[float]]]:
    """(state, rows of CURVE_COLUMNS over the shear) of a steady run: 'done' from its results, 'in progress'
    from the series it has flushed, '' if it has neither."""
    if st.done(name):
        s = st.series(name, "shear")
        if not s:
            return "", []
        y0 = st.value(name, "confine", "y_wall")
        cols = {k: s[k] for k in CURVE_COLUMNS if k in s}
        cols["V_over_V0"] = s["y_wall"] / y0
        n = len(s["gamma"])
        return "done", [[float(cols[k][i]) if k in cols else float("nan") for k in CURVE_COLUMNS] for i in range(n)]
    rows = complete_rows(st.out / "runs" / name / "series.csv.tmp")
    confine = [r for r in rows if r["stage"] == "confine"]
    shear = [r for r in rows if r["stage"] == "shear"]
    if not shear:
        return "", []
    y0 = _num(confine[-1]["y_wall"]) if confine else _num(shear[0]["y_wall"])
    out = []
    for r in shear:
        v = {k: _num(r.get(k)) for k in CURVE_COLUMNS}
        v["V_over_V0"] = _num(r["y_wall"]) / y0
        out.append([v[k] for k in CURVE_COLUMNS])
    return "in progress", out


def run_profile(st: Study, name: str, state: str) -> tuple[float, list[list[float]]]:
    """(gamma, layers of PROFILE_COLUMNS) of the last displacement profile a steady run has written."""
    if state == "done":
        pr = st.last_profile(name)
        if not pr:
            return float("nan"), []
        return float(pr["gamma_end"]), [[float(pr[k][i]) for k in PROFILE_COLUMNS] for i in range(len(pr["layer"]))]
    rows = complete_rows(st.out / "runs" / name / "profile.csv.tmp")
    if not rows:
        return float("nan"), []
    by_gamma: dict[float, list[dict]] = {}
    for r in rows:
        by_gamma.setdefault(_num(r["gamma"]), []).append(r)
    for g in sorted(by_gamma, reverse=True):  # the last one reaching the top wall: whole
        last = by_gamma[g]
        if profile_is_whole(last):
            return g, [[_num(r[k]) for k in PROFILE_COLUMNS] for r in last]
    return float("nan"), []


def profile_is_whole(layers: list[dict]) -> bool:
    """A profile's layers go from y = 0 to the top wall: the top of its last layer is at y_wall (read off a
    layer: y_wall = its mid-height / y_over_ywall). One cut by a flush stops short of it."""
    r0 = layers[0]
    y_wall = 0.5 * (_num(r0["y_lo"]) + _num(r0["y_hi"])) / _num(r0["y_over_ywall"])
    return max(_num(r["y_hi"]) for r in layers) >= y_wall * (1 - 1e-9)


def label(st: Study, name: str, state: str, gamma_last: float) -> str:
    m = st.meta(name)
    lab = f"{'cohesionless' if m.get('material') == 'coh' else 'cemented'} sigma* = {m.get('sigma_star', 0):g}"
    return lab + (f" (in progress, gamma <= {gamma_last:.2f})" if state == "in progress" else "")


def make(out: Path) -> list[Path]:
    st = Study(out)
    d = st.out / "interim"
    d.mkdir(exist_ok=True)
    names = st.names("steady")
    curves = {n: run_curves(st, n) for n in names}
    curves = {n: c for n, c in curves.items() if c[1]}
    coh = {n for n in curves if st.meta(n).get("material") == "coh"}
    curves = {n: (state, without_kappa(CURVE_COLUMNS, rs) if n in coh else rs) for n, (state, rs) in curves.items()}
    rows = [[n, st.meta(n).get("sigma_star"), st.meta(n).get("material"), state, *r]
            for n, (state, rs) in curves.items() for r in rs]
    header = ["run", "sigma_star", "material", "state"] + CURVE_COLUMNS
    write_csv(d / "steady_shears.csv", header, rows)
    cem = sorted({st.meta(n).get("sigma_star") for n in curves if n not in coh})
    coh_s = sorted({st.meta(n).get("sigma_star") for n in coh})
    cmap, greys = plt.get_cmap("viridis"), plt.get_cmap("Greys")
    color = {("cem", s): cmap(i / max(1, len(cem) - 1)) for i, s in enumerate(cem)}
    # Cohesionless: dashed, grey to black with sigma*, so that two of them can be told apart.
    color.update({("coh", s): greys(0.45 + 0.55 * i / max(1, len(coh_s) - 1)) for i, s in enumerate(coh_s)})

    def style(n):
        m = st.meta(n)
        return dict(color=color[(m.get("material"), m.get("sigma_star"))], ls="--" if n in coh else "-", lw=0.8)

    fig, axs = plt.subplots(2, 3, figsize=(13, 7))
    for n, (state, rs) in curves.items():
        a = np.array(rs)
        g = a[:, 0]
        for ax, (key, _) in zip(axs.flat, PANELS):
            ax.plot(g, a[:, CURVE_COLUMNS.index(key)], label=label(st, n, state, g[-1]), **style(n))
    for ax, (_, yl) in zip(axs.flat, PANELS):
        ax.set_xlabel("gamma")
        ax.set_ylabel(yl)
    axs.flat[0].legend(fontsize=7)
    fig.suptitle(f"Steady shears, {out.name}: interim (runs in progress drawn to their last checkpoint)")
    fig.tight_layout()
    fig.savefig(d / "steady_shears.png", dpi=110)
    plt.close(fig)

    prows = []
    fig, ax = plt.subplots(figsize=(5.5, 5))
    for n, (state, _) in curves.items():
        g, layers = run_profile(st, n, state)
        if not layers:
            continue
        if n in coh:
            layers = without_kappa(PROFILE_COLUMNS, layers)
        prows += [[n, st.meta(n).get("sigma_star"), st.meta(n).get("material"), state, g, *lay] for lay in layers]
        a = np.array(layers)
        ax.plot(a[:, 1], a[:, 0], marker="o", ms=2, label=f"{label(st, n, '', g)}, gamma = {g:.2f}"
                + (" (in progress)" if state == "in progress" else ""), **style(n))
    write_csv(d / "steady_profiles.csv", ["run", "sigma_star", "material", "state", "gamma"] + PROFILE_COLUMNS, prows)
    ax.plot([0, 1], [0, 1], "k:", lw=0.7, label="homogeneous shear")
    ax.set_xlabel("x / x_wall")
    ax.set_ylabel("y / y_wall")
    ax.set_title("Displacement profiles, the last of each run (interim)", fontsize=9)
    ax.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(d / "steady_profiles.png", dpi=110)
    plt.close(fig)
    return [d / "steady_shears.png", d / "steady_profiles.png"]


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1 or not (Path(argv[0]) / "study.json").exists():
        print("usage: interim.py OUT  (OUT: a study folder, with its study.json)", file=sys.stderr)
        return 2
    for p in make(Path(argv[0])):
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
