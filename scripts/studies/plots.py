#!/usr/bin/python3
"""The figures of a study: OUT/figures/NAME.png, each with NAME.csv of the
plotted data beside it. `plots.py OUT` or plots.make_all(OUT).

Each figure has a data function (data_NAME(study) -> (header, rows, extra))
that report.py also uses, and a drawing function. A figure whose runs are not
there (yet) is drawn with what exists, or skipped with a note."""
from __future__ import annotations

import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import measures  # noqa: E402
from results_io import Study, _num, mean_std, write_csv  # noqa: E402

nan = math.nan


def _sig(st: Study, n: str) -> float:
    return float(st.meta(n).get("sigma_star", nan))


# ------------------------------------------------------------------ data
def data_fig08(st: Study):
    rows = []
    for mat in ("cem", "coh"):
        for n in st.names("samples", material=mat, kind="densify"):
            if st.done(n):
                rows.append([mat, _sig(st, n), st.value(n, "densify", "void_ratio"),
                             st.value(n, "densify", "p_star"), int(bool(st.stage(n, "densify").get("timed_out")))])
    return ["material", "sigma_star", "void_ratio", "p_star", "timed_out"], rows


def coulomb_slope(st: Study) -> float:
    """Cohesionless steady state q*/p* (mean over the cohesionless steady runs)."""
    r = [st.value(n, "shear", "steady_ratio") for n in st.names("steady", material="coh") if st.done(n)]
    return mean_std(r)[0]


def _coulomb_line(ax, st: Study, p_values, p_least: float, fmt: str, **style) -> None:
    """The cohesionless steady state q* = M p*, from 0 to the largest finite p* (at least p_least); none
    without a finished cohesionless steady run."""
    M = coulomb_slope(st)
    if math.isnan(M):
        return
    pmax = max([p for p in p_values if not math.isnan(p)] + [p_least])
    ax.plot([0, pmax], [0, M * pmax], fmt, label=f"cohesionless steady state q*/p* = {M:.3f}", **style)


def data_fig10(st: Study):
    rows = []
    for mat in ("cem", "coh"):
        for n in st.names("k0", material=mat):
            if st.done(n):
                rows.append([mat, _sig(st, n), st.value(n, "confine", "p_star"), st.value(n, "confine", "q_star"),
                             st.value(n, "confine", "void_ratio"), st.value(n, "confine", "eps_p"),
                             int(bool(st.stage(n, "confine").get("timed_out"))), int(st.torn(n, "confine"))])
    return ["material", "sigma_star", "p_star", "q_star", "void_ratio", "eps_p", "timed_out", "torn"], rows


def k0_slope(rows, mat="coh") -> float:
    """q*/p* of the K0 line through the origin (least squares) of one material."""
    p = np.array([r[2] for r in rows if r[0] == mat])
    q = np.array([r[3] for r in rows if r[0] == mat])
    return float((p * q).sum() / (p * p).sum()) if p.size and (p * p).sum() > 0 else nan


SHEAR_CURVE_COLUMNS = ["gamma", "eps_q", "eps_p", "p_star", "q_star", "void_ratio", "y_wall", "band_void_ratio",
                       "band_kappa", "kappa", "band_thickness_d", "inertia_number"]


def _shear_curves(st: Study, names):
    rows = []
    for n in names:
        s = st.series(n, "shear")
        if not s:
            continue
        cols = [s.get(c, np.full(len(s["gamma"]), nan)) for c in SHEAR_CURVE_COLUMNS]  # a column not written: nan
        for i in range(len(s["gamma"])):
            rows.append([n, _sig(st, n), *[c[i] for c in cols]])
    return ["run", "sigma_star", *SHEAR_CURVE_COLUMNS], rows


def data_fig11(st: Study):
    return _shear_curves(st, [n for n in st.names("yield") if st.done(n)])


YIELD_KEYS = ("p_star", "q_star", "eps_q", "d_eps_p", "d_eps_q", "dilatancy_angle")


def yield_of(st: Study, name: str) -> tuple[list[float], str]:
    """The yield point of a test (YIELD_KEYS) and where it comes from: the first rigid peak of its shear rows
    (measures.yield_point, cemcd's rule) where the rows are here (series.csv, or those Fig. 11 kept:
    "rows"); else its summary's: "summary" (first peak) or, for a summary made before cemcd took the first
    peak (no max_q_star), "summary, largest q*". A sample torn in its confinement has none ("torn")."""
    if st.torn(name, "confine"):
        return [nan] * len(YIELD_KEYS), "torn"
    s = st.series(name, "shear")
    if s and len(s.get("eps_q", [])) >= 2:
        y = measures.yield_point(s["eps_q"], s["eps_p"], s["p_star"], s["q_star"])
        return [y[k] for k in YIELD_KEYS], "rows"
    values = [st.value(name, "shear", "peak_" + k if k in ("p_star", "q_star", "eps_q") else k) for k in YIELD_KEYS]
    first = (st.stage(name, "shear") or {}).get("max_q_star") is not None
    return values, "summary" if first else "summary, largest q*"


def yield_points(st: Study, names):
    """Per test: sigma*, p*, q* at the end of confinement, the yield point (the first rigid peak: yield_of),
    the plastic increment there, where the yield point comes from."""
    rows = []
    for n in names:
        if not st.done(n):
            continue
        peak, source = yield_of(st, n)
        rows.append([n, _sig(st, n), float(st.meta(n).get("densify_sigma", nan)),
                     st.value(n, "confine", "p_star"), st.value(n, "confine", "q_star"), *peak,
                     st.value(n, "confine", "void_ratio"), source])
    return ["run", "sigma_star", "densify_sigma", "p_star_confined", "q_star_confined", "peak_p_star", "peak_q_star",
            "peak_eps_q", "d_eps_p", "d_eps_q", "dilatancy_angle_deg", "void_ratio_confined", "yield_source"], rows


def data_fig12(st: Study):
    return yield_points(st, st.names("yield"))


def data_fig13(st: Study):
    names = [n for n in st.names("steady") if st.done(n)]
    header, rows = _shear_curves(st, names)
    # V/V0 = y_wall / y_wall at the shear start (the width is fixed).
    y0 = {n: st.value(n, "confine", "y_wall") for n in names}
    return header + ["material", "V_over_V0"], [r + [st.meta(r[0])["material"], r[8] / y0[r[0]]] for r in rows]


def data_fig15(st: Study):
    rows = []
    for n in st.names("steady"):
        pr = st.last_profile(n) if st.done(n) else {}
        if not pr:
            continue
        for i in range(len(pr["layer"])):
            rows.append([n, _sig(st, n), pr["gamma_end"], pr["y_over_ywall"][i], pr["x_over_xwall"][i],
                         pr["void_ratio"][i], pr["kappa"][i],
                         *[pr[f"broken_{c}"][i] if f"broken_{c}" in pr else nan for c in CAUSES]])
    # The ruptures per layer ride along, so that a checkout without profile.csv keeps them (results_io.py).
    return ["run", "sigma_star", "gamma", "y_over_ywall", "x_over_xwall", "void_ratio", "kappa",
            *[f"broken_{c}" for c in CAUSES]], rows


def band_10_90(y, u) -> float:
    """cemcd's band rule (src/analysis.cpp, find_band) on a profile u(y) pinned to 0 at y = 0 and 1 at y = 1:
    the height over which u goes from 0.1 to 0.9, divided by 0.8 (in units of y)."""
    y = np.concatenate([[0.0], y, [1.0]])
    u = np.concatenate([[0.0], u, [1.0]])

    def first(level):
        k = int(np.argmax(u >= level))
        du = u[k] - u[k - 1]
        frac = (level - u[k - 1]) / du if du > 0 else 1.0
        return y[k - 1] + min(max(frac, 0.0), 1.0) * (y[k] - y[k - 1])

    y10 = first(0.1)
    return (max(first(0.9), y10) - y10) / 0.8


def incremental_band(st: Study, name: str) -> tuple[float, float, int]:
    """Band thickness (<d>) of the displacement increments between successive profiles of the steady part
    (gamma >= the summary's steady_gamma_from), by cemcd's 10-90 % rule: the band where the sample shears
    now, where the final profile (cemcd's band_thickness_d) also counts the places a band has been.
    Mean, std and number of increments. A run whose profile.csv this checkout lacks: the values the previous
    drawing of Fig. 16 wrote for it (its count is not kept: 0)."""
    if not st.has_file(name, "profile.csv"):
        rows = st.carried_rows(["fig16_band_thickness"], name)
        if rows:
            r = rows[0]
            return _num(r["band_thickness_incremental_d"]), _num(r["band_thickness_incremental_std_d"]), 0
    prof = st.profiles(name)
    g_from = st.value(name, "shear", "steady_gamma_from")
    d = st.value(name, "shear", "band_thickness") / st.value(name, "shear", "band_thickness_d")
    out = []
    gs = sorted(prof)
    for a, b in zip(gs, gs[1:]):
        if not (a >= g_from - 1e-9) or not (d > 0):
            continue
        pa, pb = prof[a], prof[b]
        if len(pa["layer"]) != len(pb["layer"]):
            continue
        keep = (pa["n_disks"] > 0) & (pb["n_disks"] > 0)
        inc = (pb["x_over_xwall"] * b - pa["x_over_xwall"] * a) / (b - a)  # x_wall ~ gamma y_wall
        height = np.nanmax(pb["y_hi"]) - np.nanmin(pb["y_lo"])
        out.append(band_10_90(pb["y_over_ywall"][keep], inc[keep]) * height / d)
    m, sd, n = mean_std(out)
    return m, sd, n


def data_fig16(st: Study):
    rows = []
    for n in st.names("steady"):
        if st.done(n):
            rows.append([n, st.meta(n)["material"], _sig(st, n), st.value(n, "shear", "band_thickness_d"),
                         st.value(n, "shear", "inertia_number"), st.value(n, "shear", "band_void_ratio"),
                         st.value(n, "shear", "steady_ratio"), st.value(n, "shear", "steady_p_star"),
                         st.value(n, "shear", "steady_q_star"), st.value(n, "shear", "peak_q_star"),
                         st.value(n, "shear", "void_ratio"), st.value(n, "confine", "void_ratio"),
                         *incremental_band(st, n)[:2]])
        # I from the band's shear rate: v_wall over the band where the sample shears now (the increments); the
        # summary's I is v_wall over the final band, so it scales by H_final / H_increments.
        r = rows[-1]
        rows[-1].append(r[4] * r[3] / r[12] if r[12] > 0 else nan)
    return ["run", "material", "sigma_star", "band_thickness_d", "inertia_number", "band_void_ratio",
            "steady_ratio", "steady_p_star", "steady_q_star", "peak_q_star", "void_ratio_end",
            "void_ratio_confined", "band_thickness_incremental_d", "band_thickness_incremental_std_d",
            "inertia_number_band"], rows


def steady_rupture_pairs(st: Study) -> list[tuple[str, str]]:
    """(run with the paper's rupture measure, the steady shear of the same sigma* with the studies' measure):
    the pairs of the comparison; the second may not be done yet."""
    out = []
    for v in st.names("steady_rupture"):
        if st.done(v):
            same = [n for n in st.names("steady", material="cem") if _sig(st, n) == _sig(st, v)]
            out.append((v, same[0] if same else ""))
    return out


def data_steady_rupture(st: Study):
    names = [n for pair in steady_rupture_pairs(st) for n in pair if n and st.done(n)]
    header, rows = _shear_curves(st, names)
    return header + ["rupture"], [r + [st.meta(r[0]).get("rupture", "plastic")] for r in rows]


def data_fig19(st: Study):
    names = st.names("yield") + st.names("surface")
    header, rows = yield_points(st, names)
    e = {}
    for r in rows:
        d = r[2]
        src = [n for n in st.names("samples", material="cem", kind="densify") if abs(_sig(st, n) - d) < 1e-12]
        e[r[0]] = st.value(src[0], "densify", "void_ratio") if src and st.done(src[0]) else nan
    return header + ["void_ratio_sample"], [r + [e[r[0]]] for r in rows]


# ------------------------------------------------------------------ bond ruptures by cause, fabric
CAUSES = ("tension", "sliding", "rolling", "mixed", "stuck")


def breaks_of(st: Study, name: str, kind: str, key: str = "bond_breaks") -> list[float] | None:
    """Ruptures by cause (CAUSES) of a run's stage `kind` (summary.json `key`); None where the summary does
    not record them (made before cemcd counted them)."""
    entry = (st.stage(name, kind) or {}).get(key)
    if not entry:
        return None
    return [float(entry[c]["value"]) for c in CAUSES]


def breakage_runs(st: Study) -> list[str]:
    """The done steady shears (and their rupture-measure variants) whose summaries count ruptures by cause."""
    return [n for n in st.names("steady") + st.names("steady_rupture")
            if st.done(n) and breaks_of(st, n, "shear") is not None]


def data_breakage(st: Study):
    """Rows (run, sigma*, where, y_over_ywall, the five causes): per stage of each steady shear ("stage:KIND"),
    inside the final band and outside it ("band", "outside"), and per layer of its last profile ("layer")."""
    rows = []
    for n in breakage_runs(st):
        s = _sig(st, n)
        for stage in st.summary(n).get("stages", []):
            b = breaks_of(st, n, stage["kind"])
            if b is not None:
                rows.append([n, s, f"stage:{stage['kind']}", nan, *b])
        for where, key in (("band", "bond_breaks_in_band"), ("outside", "bond_breaks_outside_band")):
            b = breaks_of(st, n, "shear", key)
            if b is not None:
                rows.append([n, s, where, nan, *b])
        prof = st.last_profile(n)
        if prof and all(f"broken_{c}" in prof and np.isfinite(prof[f"broken_{c}"]).any() for c in CAUSES):
            for i in range(len(prof["y_over_ywall"])):
                rows.append([n, s, "layer", prof["y_over_ywall"][i], *[prof[f"broken_{c}"][i] for c in CAUSES]])
    return ["run", "sigma_star", "where", "y_over_ywall", *CAUSES], rows


def fabric_of(st: Study, name: str, kind: str, key: str = "fabric") -> dict | None:
    """A fabric entry of a run's stage (summary.json; None where not recorded)."""
    return (st.stage(name, kind) or {}).get(key)


def data_fabric(st: Study):
    """Rows (run, sigma*, when, set, sector_lo_deg, count, anisotropy, direction_deg): the densified samples
    (Fig. 8's insets: "densified") and each steady shear at its start and end, bonded and unbonded."""
    rows = []
    picks = [(n, "densify", "fabric", "densified") for n in st.names("samples", material="cem", kind="densify")]
    for n in st.names("steady"):
        picks += [(n, "shear", "fabric_start", "shear start"), (n, "shear", "fabric", "shear end")]
    for n, kind, key, when in picks:
        f = fabric_of(st, n, kind, key) if st.done(n) else None
        if not f:
            continue
        width = float(f["sector_width"]["value"])
        for part in ("bonded", "unbonded"):
            e = f[part]
            for k, c in enumerate(e["counts"]["value"]):
                rows.append([n, _sig(st, n), when, part, k * width, c, e["anisotropy"]["value"],
                             e["direction"]["value"]])
    return ["run", "sigma_star", "when", "set", "sector_lo_deg", "count", "anisotropy", "direction_deg"], rows


CONV_METRICS = ["peak_q_star", "steady_ratio", "void_ratio", "band_thickness_d"]
CONV_YIELD_METRICS = ["peak_q_star", "peak_p_star", "dilatancy_angle"]
# (study, metrics) of each convergence study: the steady shears' dt, the yield tests' dt.
CONV_STUDIES = {"conv": CONV_METRICS, "conv_yield": CONV_YIELD_METRICS}


def data_convergence(st: Study, study: str = "conv"):
    metrics = CONV_STUDIES[study]
    rows = []
    for n in st.names(study):
        if st.done(n):
            m = st.meta(n)
            rows.append([n, m["seed"], m["step_fraction"], m["tol"]] + [st.value(n, "shear", k) for k in metrics]
                        + [st.wall_s(n)])
    return ["run", "seed", "step_fraction", "tol"] + metrics + ["wall_s"], rows


def convergence_table(rows):
    """Per (step_fraction, tol): mean, std, count of each metric (the rows of data_convergence: run, seed,
    step_fraction, tol, the metrics, wall_s)."""
    settings = sorted({(r[2], r[3]) for r in rows}, key=lambda x: (-x[0], -x[1]))
    n_metrics = len(rows[0]) - 5 if rows else 0
    table = []
    for sf, tol in settings:
        sel = [r for r in rows if r[2] == sf and r[3] == tol]
        stats = [mean_std([r[4 + i] for r in sel]) for i in range(n_metrics)]
        table.append((sf, tol, stats, mean_std([r[-1] for r in sel])[0]))
    return table


# ------------------------------------------------------------------ drawing
def _cmap(values):
    values = sorted(set(values))
    cm = plt.get_cmap("viridis")
    return {v: cm(i / max(1, len(values) - 1)) for i, v in enumerate(values)}


def _col(rows, header, key):
    return [r[header.index(key)] for r in rows]


def _by_run(rows):
    out: dict = {}
    for r in rows:
        out.setdefault(r[0], []).append(r)
    return out


def _steady_style(first_row, colors) -> dict:
    """Line style of a steady-state run (rows: run, sigma*, ..., material, ...): the cohesionless dashed, black."""
    coh = first_row[-2] == "coh"
    return {"ls": "--" if coh else "-", "color": "k" if coh else colors[first_row[1]],
            "label": f"{'cohesionless ' if coh else ''}sigma* = {first_row[1]:g}"}


def _gamma_panels(fig, axs, ylabels, title, path: Path):
    """Panels against gamma: their labels, the legend in the first, the title; saved."""
    for ax, yl in zip(axs, ylabels):
        ax.set_xlabel("gamma")
        ax.set_ylabel(yl)
    axs[0].legend(fontsize=7)
    fig.suptitle(title)
    _save(fig, path)


def _save(fig, path: Path):
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def fig08(st, figdir):
    h, rows = data_fig08(st)
    write_csv(figdir / "fig08_void_ratio.csv", h, rows)
    fig, ax = plt.subplots(figsize=(5, 4))
    for mat, mk, lab in (("cem", "o-", "cemented"), ("coh", "s--", "cohesionless")):
        r = sorted([x for x in rows if x[0] == mat], key=lambda x: x[1])
        if r:
            ax.plot([x[1] for x in r], [x[2] for x in r], mk, label=lab)
    ax.set_xscale("log")
    ax.set_xlabel("sigma* of densification")
    ax.set_ylabel("void ratio e")
    ax.set_title("Fig. 8: void ratio after densification")
    ax.legend()
    _save(fig, figdir / "fig08_void_ratio.png")


def fig10(st, figdir):
    h, rows = data_fig10(st)
    write_csv(figdir / "fig10_k0.csv", h, rows)
    fig, ax = plt.subplots(figsize=(5, 4))
    cem = sorted([r for r in rows if r[0] == "cem"], key=lambda r: r[1])
    coh = sorted([r for r in rows if r[0] == "coh"], key=lambda r: r[1])
    if cem:
        ax.plot([r[2] for r in cem], [r[3] for r in cem], "o-", label="cemented (from sigma* = 0.01 sample)")
    if coh:
        ax.plot([r[2] for r in coh], [r[3] for r in coh], "s", label="cohesionless")
        k = k0_slope(rows, "coh")
        pmax = max([r[2] for r in rows] + [0.1])
        ax.plot([0, pmax], [0, k * pmax], "k--", lw=1, label=f"cohesionless K0 line q*/p* = {k:.3f}")
    ax.axvline(0.2, color="grey", lw=0.5, ls=":")
    ax.set_xlabel("p*")
    ax.set_ylabel("q*")
    ax.set_title("Fig. 10: K0 trajectory (end of confinement)")
    ax.legend(fontsize=7)
    _save(fig, figdir / "fig10_k0.png")


FIG11_EPS_Q_MAX = 0.01  # dimensionless: the x range of Fig. 11


def fig11(st, figdir):
    h, rows = data_fig11(st)
    write_csv(figdir / "fig11_yield_tests.csv", h, rows)
    fig, axs = plt.subplots(1, 3, figsize=(12, 3.8))
    runs = _by_run(rows)
    colors = _cmap([r[0][1] for r in runs.values()])
    for n, r in runs.items():
        c = colors[r[0][1]]
        # The beginning of the shear, as in the paper's Fig. 11: the peaks come by eps_q ~1e-3, and a test
        # torn under tension runs on to eps_q ~1e3, which would hide the others.
        r = [row for row in r if row[h.index("eps_q")] <= FIG11_EPS_Q_MAX]
        eq = _col(r, h, "eps_q")
        axs[0].plot(eq, _col(r, h, "q_star"), color=c, label=f"sigma* = {runs[n][0][1]:g}")
        axs[1].plot(eq, _col(r, h, "p_star"), color=c)
        axs[2].plot(eq, _col(r, h, "eps_p"), color=c)
    for ax, yl in zip(axs, ("q*", "p*", "eps_p")):
        ax.set_xlabel("eps_q")
        ax.set_ylabel(yl)
        ax.set_xlim(0, FIG11_EPS_Q_MAX)
    axs[0].legend(fontsize=7)
    fig.suptitle(f"Fig. 11: yield tests (sample densified at sigma* = 0.01), eps_q <= {FIG11_EPS_Q_MAX:g}")
    _save(fig, figdir / "fig11_yield_tests.png")


# Fig. 12's plastic strain vectors: arrows of this fraction of the larger axis span, so that they show
# whatever the range of the stress paths (at the paper's scale a fixed 0.15 q* left them a few pixels long).
ARROW_FRACTION = 0.12


def draw_yield_surface(st, ax) -> list:
    """Fig. 12 on `ax`: the stress paths of the yield tests over Fig. 11's range of eps_q, the K0 trajectory,
    the yield points (first peaks) with the quadratic fit of the yield surface, the cohesionless Coulomb
    line, and each plastic strain vector (d eps_p, d eps_q) as an arrow of ARROW_FRACTION of the view.
    Returns the arrows (matplotlib annotations)."""
    h, rows = data_fig12(st)
    rows = [r for r in rows if r[h.index("peak_q_star")] == r[h.index("peak_q_star")]]
    for n in [r[0] for r in rows]:
        s = st.series(n, "shear")
        if s and len(s.get("eps_q", [])):
            keep = s["eps_q"] <= FIG11_EPS_Q_MAX
            ax.plot(s["p_star"][keep], s["q_star"][keep], color="0.7", lw=0.7)
    _, k0rows = data_fig10(st)
    cem = sorted([r for r in k0rows if r[0] == "cem" and r[1] >= 0], key=lambda r: r[1])
    if cem:
        ax.plot([r[2] for r in cem], [r[3] for r in cem], "k:", lw=1, label="K0 trajectory (compression)")
    arrows = []
    if not rows:
        return arrows
    p, q = np.array(_col(rows, h, "peak_p_star")), np.array(_col(rows, h, "peak_q_star"))
    o = np.argsort(p)
    ax.plot(p[o], q[o], "ro", label="yield points (first peak of q*)")
    c = measures.quadratic_fit(p, q)
    if c is not None:
        pp = np.linspace(p.min(), p.max(), 50)
        ax.plot(pp, np.polyval(c, pp), "r-", lw=1, label="yield surface (quadratic fit)")
    _coulomb_line(ax, st, list(p), 0.2, "g--")
    ax.set_aspect("equal", adjustable="datalim")
    ax.autoscale_view()
    x0, x1 = ax.get_xlim()
    y0, y1 = ax.get_ylim()
    length = ARROW_FRACTION * max(x1 - x0, y1 - y0)
    dp, dq = np.array(_col(rows, h, "d_eps_p")), np.array(_col(rows, h, "d_eps_q"))
    norm = np.hypot(dp, dq)
    for pi, qi, a, b, m in zip(p, q, dp, dq, norm):
        if m > 0:
            arrows.append(ax.annotate("", xy=(pi + length * a / m, qi + length * b / m), xytext=(pi, qi),
                                      arrowprops={"arrowstyle": "->", "color": "b", "lw": 1.5}))
    ax.plot([], [], "b-", label="plastic strain vector (d eps_p, d eps_q); left: dilation")
    return arrows


def fig12(st, figdir):
    h, rows = data_fig12(st)
    write_csv(figdir / "fig12_yield_surface.csv", h, rows)
    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    draw_yield_surface(st, ax)
    ax.set_xlabel("p*")
    ax.set_ylabel("q*")
    ax.set_title("Fig. 12: stress paths, yield points, plastic strain vectors")
    ax.legend(fontsize=6)
    _save(fig, figdir / "fig12_yield_surface.png")


def fig13_14(st, figdir):
    h, rows = data_fig13(st)
    write_csv(figdir / "fig13_steady_state.csv", h, rows)
    write_csv(figdir / "fig14_stress_paths.csv", ["run", "sigma_star", "material", "p_star", "q_star"],
              [[r[0], r[1], r[-2], r[5], r[6]] for r in rows])
    runs = _by_run(rows)
    colors = _cmap([r[0][1] for r in runs.values() if r[0][-2] == "cem"])
    fig, axs = plt.subplots(1, 3, figsize=(12, 3.8))
    for n, r in runs.items():
        s = _steady_style(r[0], colors)
        g = _col(r, h, "gamma")
        axs[0].plot(g, _col(r, h, "q_star"), lw=0.8, **s)
        s.pop("label")
        axs[1].plot(g, _col(r, h, "p_star"), lw=0.8, **s)
        axs[2].plot(g, _col(r, h, "V_over_V0"), lw=0.8, **s)
    _gamma_panels(fig, axs, ("q*", "p*", "V/V0"), "Fig. 13: steady-state tests", figdir / "fig13_steady_state.png")

    fig, ax = plt.subplots(figsize=(5, 4.5))
    for n, r in runs.items():
        ax.plot(_col(r, h, "p_star"), _col(r, h, "q_star"), lw=0.7, **_steady_style(r[0], colors))
    _coulomb_line(ax, st, [r[5] for r in rows], 0.1, "g:", lw=1.5)
    ax.set_xlabel("p*")
    ax.set_ylabel("q*")
    ax.set_title("Fig. 14: stress paths of the steady-state tests")
    ax.legend(fontsize=7)
    _save(fig, figdir / "fig14_stress_paths.png")


def fig15(st, figdir):
    h, rows = data_fig15(st)
    write_csv(figdir / "fig15_profiles.csv", h, rows)
    fig, ax = plt.subplots(figsize=(5, 4.5))
    runs = _by_run(rows)
    colors = _cmap([r[0][1] for r in runs.values()])
    for n, r in runs.items():
        ax.plot(_col(r, h, "x_over_xwall"), _col(r, h, "y_over_ywall"), "o-", ms=2, color=colors[r[0][1]],
                label=f"{n} (gamma = {r[0][2]:.2f})")
    ax.plot([0, 1], [0, 1], "k:", lw=0.7, label="homogeneous shear")
    ax.set_xlabel("x / x_wall")
    ax.set_ylabel("y / y_wall")
    ax.set_title("Fig. 15: displacement profiles at the end")
    ax.legend(fontsize=6)
    _save(fig, figdir / "fig15_profiles.png")


def fig16(st, figdir, ref=None):
    h, rows = data_fig16(st)
    write_csv(figdir / "fig16_band_thickness.csv", h, rows)
    fig, axs = plt.subplots(1, 2, figsize=(10, 4))
    cem = sorted([r for r in rows if r[1] == "cem"], key=lambda r: r[2])
    coh = [r for r in rows if r[1] == "coh"]
    axs[0].plot([r[2] for r in cem], [r[3] for r in cem], "o-", label="cemented (final profile)")
    inc = [r for r in cem if r[12] == r[12]]  # errorbar() fails on all-nan data
    if inc:
        axs[0].errorbar([r[2] for r in inc], [r[12] for r in inc], yerr=[r[13] for r in inc], fmt="x--", capsize=3,
                        label="cemented (displacement increments, steady part)")
    if coh:
        axs[0].plot([r[2] for r in coh], [r[3] for r in coh], "ks", label="cohesionless")
    s = np.linspace(0, 0.3, 50)
    axs[0].plot(s, np.minimum(10 + (16.7 - 10) / 0.02 * s, 60), "r:", label="paper: 10<d> at 0, linear, saturates")
    hmax = [st.value(r[0], "shear", "y_wall") / (st.summary(r[0]) and 1) for r in cem]  # noqa: F841
    axs[0].set_xlabel("sigma*")
    axs[0].set_ylabel("H / <d>")
    axs[0].set_title("Fig. 16: shear-band thickness")
    axs[0].legend(fontsize=7)
    axs[1].plot([r[2] for r in cem], [r[14] for r in cem], "o-", label="here: from the band's shear rate")
    axs[1].plot([0.02, 0.4], [6e-4, 1.6e-4], "r^", label="paper (= 0.01 <d> / H by its v_wall rule)")
    axs[1].axhline(1e-3, color="grey", ls=":", lw=0.8, label="quasi-static bound 1e-3")
    axs[1].set_xlabel("sigma*")
    axs[1].set_ylabel("inertia number I")
    axs[1].set_yscale("log")
    axs[1].legend(fontsize=7)
    _save(fig, figdir / "fig16_band_thickness.png")


def fig17_18(st, figdir):
    h, rows = data_fig13(st)
    runs = _by_run(rows)
    colors = _cmap([r[0][1] for r in runs.values() if r[0][-2] == "cem"])
    cohval = [st.value(n, "shear", "band_void_ratio") for n in st.names("steady", material="coh") if st.done(n)]
    write_csv(figdir / "fig17_band_void_ratio.csv", ["run", "sigma_star", "material", "gamma", "band_void_ratio"],
              [[r[0], r[1], r[-2], r[2], r[9]] for r in rows])
    write_csv(figdir / "fig18_kappa.csv", ["run", "sigma_star", "material", "gamma", "band_kappa", "kappa"],
              [[r[0], r[1], r[-2], r[2], r[10], r[11]] for r in rows])
    for name, col, yl, title in (("fig17_band_void_ratio", "band_void_ratio", "void ratio in the band",
                                  "Fig. 17: void ratio in the shear band"),
                                 ("fig18_kappa", "band_kappa", "kappa (cemented contacts) in the band",
                                  "Fig. 18: proportion of cemented contacts in the band")):
        fig, ax = plt.subplots(figsize=(5.5, 4))
        for n, r in runs.items():
            if r[0][-2] == "coh" and col == "band_kappa":
                continue
            ax.plot(_col(r, h, "gamma"), _col(r, h, col), lw=0.8, **_steady_style(r[0], colors))
        if col == "band_void_ratio" and cohval:
            ax.axhline(mean_std(cohval)[0], color="g", ls=":", label="cohesionless steady state (band)")
        ax.set_xlabel("gamma")
        ax.set_ylabel(yl)
        ax.set_title(title)
        ax.legend(fontsize=7)
        _save(fig, figdir / f"{name}.png")


def steady_rupture(st, figdir):
    """The steady shear at the same sigma* with both rupture measures (paper scale: sigma* = 0.02)."""
    h, rows = data_steady_rupture(st)
    if not rows:
        return
    write_csv(figdir / "steady_rupture_measures.csv", h, rows)
    fig, axs = plt.subplots(1, 3, figsize=(12, 3.8))
    for n, r in _by_run(rows).items():
        ls = "-" if r[0][-1] == "plastic" else "--"
        lab = f"sigma* = {r[0][1]:g}, rupture = {r[0][-1]}"
        g = _col(r, h, "gamma")
        for ax, col in zip(axs, ("q_star", "void_ratio", "band_kappa")):
            ax.plot(g, _col(r, h, col), ls, lw=0.8, label=lab)
    _gamma_panels(fig, axs, ("q*", "void ratio", "kappa in the band"),
                  "Steady shear with the two rupture measures (contact.rupture)", figdir / "steady_rupture_measures.png")


def breakage(st, figdir):
    """Bond ruptures by cause of the steady shears: per stage and inside / outside the final band (bars), and
    per layer of the last profile against y / y_wall (lines)."""
    h, rows = data_breakage(st)
    if not rows:
        print("plots: breakage_by_cause: no steady shear records its ruptures by cause", file=sys.stderr)
        return
    write_csv(figdir / "breakage_by_cause.csv", h, rows)
    runs = list(dict.fromkeys(r[0] for r in rows))
    colors = dict(zip(CAUSES, ("C3", "C0", "C2", "C4", "0.5")))
    fig, axs = plt.subplots(1, 2, figsize=(12, 4.2))
    labels, bottom = [], None
    bars = [r for r in rows if r[2] in ("stage:confine", "band", "outside")]
    x = np.arange(len(bars))
    bottom = np.zeros(len(bars))
    for i, c in enumerate(CAUSES):
        v = np.array([r[4 + i] for r in bars], float)
        axs[0].bar(x, v, bottom=bottom, color=colors[c], label=c)
        bottom += v
    axs[0].set_xticks(x)
    axs[0].set_xticklabels([f"{r[0].removeprefix('steady_')}\n{r[2].removeprefix('stage:')}" for r in bars],
                           fontsize=5, rotation=90)
    axs[0].set_ylabel("bonds broken")
    axs[0].set_title("by stage (confine) and in the shear: inside / outside the final band", fontsize=8)
    axs[0].legend(fontsize=7)
    styles = dict(zip(runs, ("-", "--", ":", "-.") * 4))
    for n in runs:
        lay = [r for r in rows if r[0] == n and r[2] == "layer"]
        if not lay:
            continue
        y = np.array([r[3] for r in lay])
        for i, c in enumerate(CAUSES):
            v = np.array([r[4 + i] for r in lay], float)
            if v.sum() > 0:
                axs[1].plot(v, y, styles[n], color=colors[c], lw=0.9, label=f"{n}: {c}")
    axs[1].set_xlabel("bonds broken in the shear, per layer")
    axs[1].set_ylabel("y / y_wall (where the contact was at the rupture)")
    axs[1].legend(fontsize=5)
    fig.suptitle("Bond ruptures by cause (what the bond did in the step it left Omega)")
    _save(fig, figdir / "breakage_by_cause.png")


def fabric(st, figdir):
    """Polar distributions of the contact orientations (Fig. 8's insets): each densified sample, and each
    steady shear at its start and end, bonded and unbonded apart (each sector drawn on both halves of the
    circle: n and -n are one orientation)."""
    h, rows = data_fabric(st)
    if not rows:
        print("plots: fabric: no run records its contact fabric", file=sys.stderr)
        return
    write_csv(figdir / "fabric.csv", h, rows)
    panels = list(dict.fromkeys((r[0], r[2]) for r in rows))
    ncol = min(4, len(panels))
    nrow = int(math.ceil(len(panels) / ncol))
    fig, axs = plt.subplots(nrow, ncol, figsize=(3 * ncol, 3.1 * nrow), subplot_kw={"projection": "polar"},
                            squeeze=False)
    for ax in axs.flat[len(panels):]:
        ax.set_visible(False)
    for ax, (n, when) in zip(axs.flat, panels):
        sel = [r for r in rows if r[0] == n and r[2] == when]
        for part, color in (("bonded", "C3"), ("unbonded", "C0")):
            pr = [r for r in sel if r[3] == part]
            if not pr or sum(r[5] for r in pr) == 0:
                continue
            width = math.radians(pr[1][4] - pr[0][4]) if len(pr) > 1 else math.pi
            total = sum(r[5] for r in pr)
            theta = np.radians([r[4] for r in pr]) + width / 2
            share = np.array([r[5] for r in pr], float) / total
            for shift in (0.0, math.pi):
                ax.plot(np.append(theta + shift, theta[0] + shift), np.append(share, share[0]), color=color, lw=1,
                        label=f"{part} (a = {pr[0][6]:.2f})" if shift == 0.0 else None)
        ax.set_title(f"{n}\n{when}", fontsize=7)
        ax.tick_params(labelsize=5)
        ax.legend(fontsize=5, loc="lower left")
    fig.suptitle("Contact orientations (share per sector), bonded and unbonded; a: second-order anisotropy")
    _save(fig, figdir / "fabric.png")


def fig19(st, figdir):
    h, rows = data_fig19(st)
    write_csv(figdir / "fig19_compactness.csv", h, rows)
    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    dens = sorted({r[2] for r in rows})
    colors = _cmap(dens)
    for d in dens:
        r = sorted([x for x in rows if x[2] == d], key=lambda x: x[5])
        e = r[0][-1]
        ax.plot([x[5] for x in r], [x[6] for x in r], "o-", color=colors[d],
                label=f"densified at sigma* = {d:g}, e = {e:.3f}")
    if rows:
        _coulomb_line(ax, st, [x[5] for x in rows], 0.0, "g--", lw=1)
    ax.set_xlabel("p* at yield")
    ax.set_ylabel("q* at yield")
    ax.set_title("Fig. 19: yield surfaces vs compactness")
    ax.legend(fontsize=7)
    _save(fig, figdir / "fig19_compactness.png")


def _convergence(st, figdir, study, name, what):
    metrics = CONV_STUDIES[study]
    h, rows = data_convergence(st, study)
    write_csv(figdir / f"{name}.csv", h, rows)
    table = convergence_table(rows)
    fig, axs = plt.subplots(1, len(metrics), figsize=(3.5 * len(metrics), 3.6))
    labels = [f"sf={sf:g}\ntol={tol:g}" for sf, tol, _, _ in table]
    x = np.arange(len(table))
    for i, (ax, m) in enumerate(zip(axs, metrics)):
        for r in rows:
            j = [k for k, t in enumerate(table) if (t[0], t[1]) == (r[2], r[3])][0]
            ax.plot(j + 0.08 * (r[1] - 2), r[4 + i], ".", color="0.6")
        ax.errorbar(x, [t[2][i][0] for t in table], yerr=[t[2][i][1] for t in table], fmt="o", color="C3",
                    capsize=3)
        ax.set_xticks(x)
        ax.set_xticklabels(labels, fontsize=6)
        ax.set_title(m, fontsize=9)
    fig.suptitle(f"Convergence ({what}): shear at sigma* = 0.02 (400 disks), mean +- std over seeds "
                 "(grey: each seed)", fontsize=9)
    _save(fig, figdir / f"{name}.png")


def convergence(st, figdir):
    _convergence(st, figdir, "conv", "convergence", "steady shears' dt")


def convergence_yield(st, figdir):
    _convergence(st, figdir, "conv_yield", "convergence_yield", "yield tests' dt")


FIGURES = [fig08, fig10, fig11, fig12, fig13_14, fig15, fig16, fig17_18, steady_rupture, breakage, fabric, fig19,
           convergence, convergence_yield]


def make_all(out) -> Path:
    st = Study(Path(out))
    figdir = Path(out) / "figures"
    figdir.mkdir(parents=True, exist_ok=True)
    for f in FIGURES:
        try:
            f(st, figdir)
        except Exception as e:  # a figure whose data is missing must not stop the others
            print(f"plots: {f.__name__}: not drawn ({type(e).__name__}: {e})", file=sys.stderr)
            plt.close("all")
    return figdir


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: plots.py OUT (a study's output folder, e.g. results/small)")
    print(make_all(sys.argv[1]))
