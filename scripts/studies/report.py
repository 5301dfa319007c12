#!/usr/bin/python3
"""OUT/report.md: each figure of a study beside what the paper states
(reference/paper_values.json), with plain verdicts and numbers, the
convergence table and the wall time of every run. `report.py OUT` or
report.write_report(OUT) (after plots.make_all(OUT))."""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(ROOT / "reference"))

import plots  # noqa: E402
from load_reference import load  # noqa: E402
from results_io import Study, mean_std  # noqa: E402

nan = math.nan


def f(x, p=3) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "n/a"
    return f"{x:.{p}g}"


class Ref:
    def __init__(self):
        self.d = load()

    def value(self, id):
        return self.d[id]["value"]

    def quote(self, id) -> str:
        e = self.d[id]
        v = e["value"]
        vs = "" if v is None else f" = {v}"
        return f"{e['quantity']}{vs} ({e['source']})"


def _fig(lines, name, title):
    lines += ["", f"## {title}", "", f"![{name}](figures/{name}.png)  (data: `figures/{name}.csv`)", ""]


def _verdict(lines, ok, text):
    tag = {True: "**agrees**", False: "**does not agree**", None: "**not decidable here**"}[ok]
    lines.append(f"- {tag}: {text}")


def _holds_for_all(values, test):
    """Whether `test` holds for every value, as a verdict: None (not decidable) when there is none or one
    is nan (a run without the series it needs)."""
    if not values or any(math.isnan(v) for v in values):
        return None
    return all(test(v) for v in values)


def _holds_at_each(values, test):
    """`_holds_for_all` over {sigma*: value}, and the text that names where it fails ("; not at 0.08, 0.15"):
    the paper's claims cover several sigma* at once, and a failing verdict should say which."""
    ok = _holds_for_all(list(values.values()), test)
    fails = [s for s, v in values.items() if not test(v)]
    return ok, (f"; not at {', '.join(f'{s:g}' for s in fails)}" if ok is False else "")


def section_fig08(st, R, L):
    _fig(L, "fig08_void_ratio", "Fig. 8: void ratio after densification")
    h, rows = plots.data_fig08(st)
    L.append(f"- paper: {R.quote('densification_e_vs_sigma_star')}; {R.quote('densification_cohesionless_reference_e')}"
             f"; range of the Fig. 19 samples {R.value('compactness_void_ratio_range')}.")
    cem = sorted([r for r in rows if r[0] == "cem"], key=lambda r: r[1])
    coh = sorted([r for r in rows if r[0] == "coh"], key=lambda r: r[1])
    L.append("- here: cemented " + ", ".join(f"e = {f(r[2])} at sigma* = {r[1]:g}" for r in cem) +
             "; cohesionless " + ", ".join(f"e = {f(r[2])} at {r[1]:g}" for r in coh) + ".")
    tout = [f"{r[0]} {r[1]:g}" for r in rows if r[4]]
    if tout:
        L.append(f"- densifications stopped by max_time before the equilibrium criterion: {', '.join(tout)} "
                 "(their e is an upper bound).")
    if len(cem) >= 2:
        e = [r[2] for r in cem]
        _verdict(L, all(b <= a + 1e-3 for a, b in zip(e, e[1:])),
                 f"e of the cemented sample decreases with sigma* (from {f(e[0])} to {f(e[-1])}).")
    if cem and coh:
        cm = {r[1]: r[2] for r in coh}
        pairs = [(r[2], cm[r[1]]) for r in cem if r[1] in cm]
        _verdict(L, all(a > b for a, b in pairs),
                 "the cohesionless material is denser than the cemented one at the same sigma* (paper: the dashed "
                 "line lies below): " + ", ".join(f"{f(a)} vs {f(b)}" for a, b in pairs) + ".")
    if cem:
        lo, hi = R.value("compactness_void_ratio_range")
        inside = [r for r in cem if lo - 0.05 <= r[2] <= hi + 0.05]
        _verdict(L, len(inside) == len(cem),
                 f"the cemented void ratios lie in the paper's range [{lo}, {hi}] (+-0.05): {len(inside)} of {len(cem)}.")


def section_fig10(st, R, L):
    _fig(L, "fig10_k0", "Fig. 10: K0 trajectory")
    h, rows = plots.data_fig10(st)
    L.append(f"- paper: {R.quote('k0_transition_p_star')}: the cemented K0 trajectory is curved below it and "
             f"close to the cohesionless K0 line above it; sigma* over {R.value('k0_sigma_star_range')} "
             f"({R.value('k0_n_sigma_star')} values); negative sigma* reaches equilibrium.")
    cem = sorted([r for r in rows if r[0] == "cem"], key=lambda r: r[1])
    kc = plots.k0_slope(rows, "coh")
    L.append("- here (p*, q*) at the end of confinement: " +
             ", ".join(f"sigma* {r[1]:g}: ({f(r[2])}, {f(r[3])}; e = {f(r[4])}{', timed out' if r[6] else ''})"
                       for r in cem) + f"; cohesionless K0 slope "
             f"q*/p* = {f(kc)} (fit through the origin of {len([r for r in rows if r[0] == 'coh'])} points).")
    lost = [r for r in rows if r[7]]
    if lost:
        L.append("- the top wall lost the sample (torn: the wall moved away instead of loading it) at " +
                 ", ".join(f"{r[0]} sigma* {r[1]:g} (e = {f(r[4])})" for r in lost) +
                 ": at negative sigma* the wall pulls, and it holds only if the disks touching it are bonded to it "
                 "and those bonds, and the sample, resist the pull.")
    neg = [r for r in cem if r[1] < 0]
    if neg:
        ok = [r for r in neg if not r[6] and not r[7]]
        _verdict(L, len(ok) == len(neg), f"confinement at negative sigma* reached equilibrium in {len(ok)} of "
                                         f"{len(neg)} tests (the others stopped by max_time or lost the wall).")
    hi = [r for r in cem if r[2] > 0.2]
    if hi and not math.isnan(kc):
        ratios = [r[3] / r[2] for r in hi]
        _verdict(L, all(abs(x - kc) < 0.5 * kc for x in ratios),
                 f"above p* = 0.2 the cemented q*/p* ({', '.join(f(x) for x in ratios)}) is close to the "
                 f"cohesionless K0 slope {f(kc)} (within 50 %).")
    lo = [r for r in cem if r[2] <= 0.2]
    if len(lo) >= 3:
        p, q = np.array([r[2] for r in lo]), np.array([r[3] for r in lo])
        c = np.polyfit(p, q, 2)
        lin = np.polyfit(p, q, 1)
        res2 = float(np.sum((np.polyval(c, p) - q) ** 2))
        res1 = float(np.sum((np.polyval(lin, p) - q) ** 2))
        _verdict(L, res2 < 0.5 * res1 if res1 > 0 else None,
                 f"below p* = 0.2 the trajectory is curved: a parabola fits with {f(res2)} squared residual against "
                 f"{f(res1)} for a line ({len(lo)} points).")


# q* just after the yield peak, robust to dt where the peak is not (results/yield-peak/README.md).
YIELD_ROBUST_EPS_Q = 1e-4


def q_at_eps_q(st, name: str, eps_q: float) -> float:
    """q* at the first shear row with eps_q >= `eps_q` (nan without a series or before it)."""
    s = st.series(name, "shear")
    if not s or not len(s.get("eps_q", [])):
        return nan
    k = np.nonzero(s["eps_q"] >= eps_q)[0]
    return float(s["q_star"][k[0]]) if k.size else nan


def section_fig11_12(st, R, L):
    _fig(L, "fig11_yield_tests", "Fig. 11: yield tests (q*, p*, eps_p against eps_q)")
    _fig(L, "fig12_yield_surface", "Fig. 12: stress paths, yield points, plastic strain vectors")
    h, rows = plots.data_fig12(st)
    L.append(f"- paper: {R.quote('yield_p_star_nearly_constant')}; {R.quote('yield_q_star_rigid_peak')}; "
             f"dilation at sigma* = -0.1 and 0, contraction at 0.1 and 0.2; {R.quote('yield_dilatant_p_star_limit')}"
             f"; yield surface concave down; deviation from normality up to "
             f"{R.value('yield_normality_deviation_max')} deg.")
    if not rows:
        L.append("- here: no yield test finished.")
        return
    L.append("")
    L.append("| sigma* | p* confined | q* confined | p* at yield | q* at yield | eps_q at yield | d eps_p | d eps_q | psi (deg) "
             f"| q* at eps_q = {YIELD_ROBUST_EPS_Q:g} |")
    L.append("|---|---|---|---|---|---|---|---|---|---|")
    for r in sorted(rows, key=lambda r: r[1]):
        L.append(f"| {r[1]:g} | {f(r[3])} | {f(r[4])} | {f(r[5])} | {f(r[6])} | {f(r[7])} | {f(r[8])} | {f(r[9])} | "
                 f"{f(r[10])} | {f(nan if math.isnan(r[6]) else q_at_eps_q(st, r[0], YIELD_ROBUST_EPS_Q))} |")
    L.append(f"- the yield point is the largest q*; on some samples it is a spike of the first shear steps whose height "
             f"depends on dt (up to ~10 % below the value at 1/8 of the studies' dt), while q* from eps_q = "
             f"{YIELD_ROBUST_EPS_Q:g} on moves by 0.2-4 % (results/yield-peak/): the last column.")
    # p* nearly constant during shear
    spreads = []
    for r in rows:
        s = st.series(r[0], "shear")
        if s and len(s["p_star"]):
            p = s["p_star"]
            spreads.append((r[1], float(np.nanmax(p) - np.nanmin(p)), float(np.nanmean(np.abs(p)))))
    if spreads:
        L.append("- p* range during the shear (max - min): " + ", ".join(f"sigma* {a:g}: {f(b)}" for a, b, _ in spreads)
                 + ".")
    no_yield = [r[1] for r in rows if not math.isfinite(r[6])]  # torn in the confinement
    rows = [r for r in rows if math.isfinite(r[6])]
    if no_yield:
        L.append("- no yield point (the sample tore apart in its confinement) at sigma* = " +
                 ", ".join(f"{x:g}" for x in no_yield) + "; the checks below leave it out.")
    # The yield point is the peak of q*; where the largest q* is the test's last row, q* was still
    # rising: no peak within the test, and the "yield" values above are a lower bound.
    no_peak = []
    for r in rows:
        s = st.series(r[0], "shear")
        if s and len(s["q_star"]) >= 3 and int(np.nanargmax(s["q_star"])) >= len(s["q_star"]) - 2:
            no_peak.append(r[1])
    _verdict(L, not no_peak,
             "q* peaks within the test (paper: a peak at small strain, then softening)" +
             (": not at sigma* = " + ", ".join(f"{x:g}" for x in sorted(no_peak)) +
              ", where q* still rises at the end of the test; their 'yield' row is its last row, a lower bound."
              if no_peak else f" at every sigma* ({len(rows)})."))
    # The yield point is the largest q* of the test. Where it comes late, it is not the early "rigid" peak
    # of the paper's Fig. 11 (at sigma* 0.2, a sample damaged in its confinement: a spike of the compaction).
    late = []
    for r in rows:
        s = st.series(r[0], "shear")
        if r[7] > plots.FIG11_EPS_Q_MAX and s and len(s["q_star"]):
            early = s["eps_q"] <= plots.FIG11_EPS_Q_MAX
            if early.any():
                k = int(np.nanargmax(np.where(early, s["q_star"], -np.inf)))
                late.append((r, s["q_star"][k], s["p_star"][k], s["eps_q"][k]))
    if late:
        L.append(f"- the largest q* comes late (eps_q > {plots.FIG11_EPS_Q_MAX:g}) at " +
                 ", ".join(f"sigma* {r[1]:g} (eps_q {f(r[7])}, p* {f(r[5])}); its early maximum is q* {f(q)} at "
                           f"p* {f(p)}, eps_q {f(e)}" for r, q, p, e in late) +
                 ": the yield point above is the largest q* of the test, as cemcd's summary defines it.")
    dil = {r[1]: r[8] for r in rows}   # d eps_p < 0: dilation (compression positive)
    low = [s for s in (-0.1, 0.0) if s in dil]
    high = [s for s in (0.1, 0.2) if s in dil]
    for sig, word, test in ((low, "dilation", lambda x: x < 0), (high, "contraction", lambda x: x > 0)):
        if sig:
            ok, where = _holds_at_each({s: dil[s] for s in sig}, test)
            _verdict(L, ok, f"{word} at yield at sigma* = "
                     + ", ".join(f"{s:g} (d eps_p = {f(dil[s])})" for s in sig) + f"{where}.")
    pts = sorted([(r[5], r[6]) for r in rows if not math.isnan(r[5])])
    if len(pts) >= 3:
        p, q = np.array(pts).T
        c = np.polyfit(p, q, 2)
        _verdict(L, c[0] < 0, f"yield surface concave down: quadratic fit q* = {f(c[0])} p*^2 + {f(c[1])} p* + "
                              f"{f(c[2])} (negative curvature = concave down).")
        if late:  # the same fit through the early maxima where the largest q* comes late (not a verdict)
            early = {r[0]: (pe, qe) for r, qe, pe, _ in late}
            pe, qe = np.array(sorted(early.get(r[0], (r[5], r[6])) for r in rows if not math.isnan(r[5]))).T
            ce = np.polyfit(pe, qe, 2)
            L.append(f"- the same fit through the early maximum at sigma* " +
                     ", ".join(f"{r[1]:g}" for r, *_ in late) + f": q* = {f(ce[0])} p*^2 + {f(ce[1])} p* + {f(ce[2])} "
                     f"({'concave down' if ce[0] < 0 else 'not concave down'}).")
    M = plots.coulomb_slope(st)
    L.append(f"- cohesionless steady-state Coulomb line drawn: q*/p* = {f(M)} (from the cohesionless steady run(s)).")


# "Initially rises to a peak" (Sec. IV B 1): the largest q* over the first STEADY_EARLY_GAMMA of a steady
# shear, the range of the yield tests, whose peaks come at eps_q ~1e-4 to 5e-3. The largest q* of the whole
# shear (cemcd's peak_q_star) can be a fluctuation of the plateau, late in the shear.
STEADY_EARLY_GAMMA = 0.05
# The 10-90 % rule gives H = the sample height for a linear (homogeneous) profile; a band is localized when
# it is thinner than this fraction of the sample (the paper's at sigma* = 0.02: ~10-20 <d> of 60 or more).
LOCALIZED_FRACTION = 0.75


def early_peak(st, name: str) -> tuple[float, float, float]:
    """(largest q* at gamma <= STEADY_EARLY_GAMMA, its gamma, the gamma between rows) of a steady shear's
    series (nan without one)."""
    s = st.series(name, "shear")
    if not s or not len(s.get("gamma", [])):
        return nan, nan, nan
    g, q = s["gamma"], s["q_star"]
    k = np.nonzero((g <= STEADY_EARLY_GAMMA) & np.isfinite(q))[0]
    if not len(k):
        return nan, nan, nan
    i = k[np.argmax(q[k])]
    return float(q[i]), float(g[i]), float(np.median(np.diff(g))) if len(g) > 1 else nan


def sample_height_d(st, name: str) -> float:
    """The sample's height at the end of the shear in mean diameters (y_wall / layer_height; nan if unknown)."""
    y = st.value(name, "shear", "y_wall")
    return y / st.value(name, "shear", "layer_height") if y == y else nan


def section_fig13_18(st, R, L):
    _fig(L, "fig13_steady_state", "Fig. 13: steady-state tests (q*, p*, V/V0 against gamma)")
    h16, rows16 = plots.data_fig16(st)
    cem = sorted([r for r in rows16 if r[1] == "cem"], key=lambda r: r[2])
    coh = [r for r in rows16 if r[1] == "coh"]
    L.append(f"- paper: {R.quote('steady_peak_then_residual_undamaged')}; damaged by confinement above "
             f"sigma* in {R.value('steady_confinement_damage_threshold')} (no peak); contraction towards the steady "
             "state; larger steady volume at lower sigma*.")
    if not cem and plots.steady_rupture_pairs(st):
        L.append("- no cemented steady shear with the studies' rupture measure has finished here; the one with the "
                 "SPEC's measure is in the section \"Steady shear with the two rupture measures\" below.")
    if cem:
        L.append("")
        L.append("| sigma* | peak q* | steady q* | steady p* | steady q*/p* | e confined | e end | band H/<d> | band e | I |")
        L.append("|---|---|---|---|---|---|---|---|---|---|")
        for r in cem + coh:
            L.append(f"| {r[2]:g}{' (cohesionless)' if r[1] == 'coh' else ''} | {f(r[9])} | {f(r[8])} | {f(r[7])} | "
                     f"{f(r[6])} | {f(r[11])} | {f(r[10])} | {f(r[3])} | {f(r[5])} | {f(r[4])} |")
        peaks = [(r[2], r[9] / r[8] if r[8] else nan) for r in cem]
        L.append("- largest q* of the whole shear (the table's peak q*) / steady q*: " +
                 ", ".join(f"sigma* {a:g}: {f(b)} (at gamma {f(st.value(r[0], 'shear', 'peak_gamma'))})"
                           for (a, b), r in zip(peaks, cem)) + ".")
        early = [(r[2], *early_peak(st, r[0]), r[8]) for r in cem]
        L.append(f"- initial peak: the largest q* at gamma <= {STEADY_EARLY_GAMMA:g} / steady q*: " +
                 ", ".join(f"sigma* {s:g}: {f(q / qs if qs else nan)} (q* {f(q)} at gamma {f(g)})"
                           for s, q, g, _, qs in early) +
                 (f"; the series has a row every gamma ~{f(early[0][3])}, so a peak narrower than that (the "
                  "yield tests') is not seen here." if early and early[0][3] == early[0][3] else "."))
        low = {s: q / qs if qs else nan for s, q, g, _, qs in early if s <= 0.15}
        ok, where = _holds_at_each(low, lambda x: x > 1.1)
        _verdict(L, ok, f"an initial peak above the residual strength (ratio > 1.1) at sigma* <= 0.15{where}.")
        high = {s: q / qs if qs else nan for s, q, g, _, qs in early if s > 0.15}
        if high:
            ok, where = _holds_at_each(high, lambda x: x <= 1.1)
            _verdict(L, ok, f"no initial peak (ratio <= 1.1) at sigma* > 0.15{where} (damaged in confinement).")
        vol = [(r[2], r[10]) for r in cem]
        _verdict(L, all(b[1] <= a[1] + 1e-3 for a, b in zip(vol, vol[1:])) if len(vol) >= 2 else None,
                 "steady void ratio (volume) larger at lower sigma*: " + ", ".join(f"{f(b)} at {a:g}" for a, b in vol)
                 + ".")
        gm = st.manifest["params"]["steady_gamma_max"]
        L.append(f"- shear here up to gamma = {gm} (paper: {R.value('shear_gamma_max')}); the steady-state "
                 "figures are the mean over gamma >= 0.6 gamma_max.")

    _fig(L, "fig14_stress_paths", "Fig. 14: stress paths of the steady-state tests")
    M = plots.coulomb_slope(st)
    L.append(f"- paper: {R.quote('steady_approaches_cohesionless_envelope')}.")
    if cem and not math.isnan(M):
        ok, where = _holds_at_each({r[2]: r[6] for r in cem}, lambda x: abs(x - M) < 0.25 * M)
        _verdict(L, ok, f"the steady q*/p* ({', '.join(f(r[6]) for r in cem)}) is within 25 % of the cohesionless "
                        f"{f(M)}{where}.")

    _fig(L, "fig15_profiles", "Fig. 15: displacement profiles")
    L.append(f"- paper: {R.quote('band_localized_low_sigma')}; {R.quote('band_homogeneous_high_sigma')}.")
    if cem:
        frac = {r[2]: r[3] / sample_height_d(st, r[0]) for r in cem}
        L.append("- here, the band over the sample's height at the end (H / height; localized below "
                 f"{LOCALIZED_FRACTION:g}): " + ", ".join(f"{f(x)} at sigma* = {s:g}" for s, x in frac.items()) + ".")
        # The final profile sums the whole shear, so a band that narrows late still reads wide there;
        # the increments of the steady part (Fig. 16) say where the sample shears at the end.
        frac_now = {r[2]: r[12] / sample_height_d(st, r[0]) for r in cem if r[12] == r[12]}
        for label, fr in (("", frac), ("from the increments of the steady part: ", frac_now)):
            for ref_id, localized in (("band_localized_low_sigma", True), ("band_homogeneous_high_sigma", False)):
                sig = [s for s in R.d[ref_id]["conditions"]["sigma_star"] if s in fr]
                if sig:
                    ok, where = _holds_at_each({s: fr[s] for s in sig},
                                               lambda x: (x < LOCALIZED_FRACTION) == localized)
                    _verdict(L, ok, f"{label}{'localized' if localized else 'homogeneous'} at sigma* = "
                             + ", ".join(f"{s:g} (H / height {f(fr[s])})" for s in sig) + f"{where}.")
    _fig(L, "fig16_band_thickness", "Fig. 16: band thickness H/<d> and inertia number")
    L.append(f"- paper: H/<d> ~ {R.value('band_thickness_min')} as sigma* -> 0, growing linearly with sigma* up to "
             f"the sample thickness ({R.value('band_thickness_max')} <d>); I = {R.value('inertia_number_at_0p02')} "
             f"at sigma* = 0.02 and {R.value('inertia_number_at_0p4')} at 0.4 (H/<d> = 0.01/I: "
             f"{R.value('band_thickness_at_0p02_from_inertia')}).")
    if cem:
        H = {r[2]: r[3] for r in cem}
        I = {r[2]: r[4] for r in cem}
        hs = [sample_height_d(st, r[0]) for r in cem]
        L.append("- here: " + ", ".join(f"H = {f(H[s])} <d> (sample {f(t)} <d>), I = {f(I[s])} at sigma* = {s:g}"
                                        for s, t in zip(H, hs)) + ".")
        Hi = {r[2]: (r[12], r[13]) for r in cem}
        I_inc = {s: I[s] * H[s] / Hi[s][0] for s in sorted(Hi) if Hi[s][0] > 0}  # I ~ 1 / H at the same wall speed
        L.append("- the band where the sample shears now, from the displacement increments between successive "
                 "profiles of the steady part (the same 10-90 % rule; the final profile also counts where a band "
                 "has been): " + ", ".join(f"H = {f(Hi[s][0])} +- {f(Hi[s][1], 2)} <d> at sigma* = {s:g}"
                                           for s in sorted(Hi)) +
                 "; I from it (I ~ 1 / H at the same wall speed): " +
                 ", ".join(f"{f(i)} at {s:g}" for s, i in I_inc.items()) + ".")
        s0 = min(H)
        _verdict(L, abs(H[s0] - R.value("band_thickness_min")) <= 5,
                 f"paper: band ~{R.value('band_thickness_min')} <d> at sigma* -> 0; here: {f(H[s0])} <d> at "
                 f"sigma* = {s0:g} (within 5 <d>?).")
        ss = sorted(H)
        _verdict(L, all(H[b] >= H[a] - 1 for a, b in zip(ss, ss[1:])) if len(ss) >= 2 else None,
                 "H grows with sigma*" + ("." if len(ss) >= 2 else " (one test)."))
        if 0.02 in I:
            ref = R.d["inertia_number_at_0p02"]
            _verdict(L, ref["min"] <= I[0.02] <= ref["max"],
                     f"I at sigma* = 0.02: paper {ref['value']} (range {ref['min']}-{ref['max']}), here {f(I[0.02])}.")
        if Hi:
            si = min(Hi)
            _verdict(L, abs(Hi[si][0] - R.value("band_thickness_min")) <= 5 if Hi[si][0] == Hi[si][0] else None,
                     f"from the increments: band ~{R.value('band_thickness_min')} <d> at sigma* -> 0 (paper); here "
                     f"{f(Hi[si][0])} <d> at sigma* = {si:g} (within 5 <d>?).")
            if 0.02 in I_inc:
                ref = R.d["inertia_number_at_0p02"]
                _verdict(L, ref["min"] <= I_inc[0.02] <= ref["max"],
                         f"from the increments: I at sigma* = 0.02: paper {ref['value']} (range {ref['min']}-"
                         f"{ref['max']}), here {f(I_inc[0.02])}.")
        h_sample = np.nanmax(hs) if hs else nan
        h_paper = float(R.value('band_thickness_max'))
        if h_sample < 0.8 * h_paper:
            L.append("- at this scale the sample is only about " + f(h_sample) +
                     f" <d> high (paper: {R.value('band_thickness_max')} <d>): the band saturates much earlier, so the linear growth can only be "
                     "seen over a short range.")
        else:
            L.append("- the sample is about " + f(h_sample) + f" <d> high (paper: the band fills the sample at "
                     f"{R.value('band_thickness_max')} <d>).")

    _fig(L, "fig17_band_void_ratio", "Fig. 17: void ratio in the band")
    L.append(f"- paper: {R.quote('band_void_ratio_steady_common')}.")
    if cem:
        be = [r[5] for r in cem]
        ce = mean_std([r[5] for r in coh])[0]
        spread = max(be) - min(be)
        L.append(f"- here: band e at the steady state {', '.join(f(x) for x in be)} (spread {f(spread)}); "
                 f"cohesionless {f(ce)}.")
        _verdict(L, spread < 0.05 if len(be) >= 2 else None,
                 "the same band void ratio for all sigma* (spread < 0.05)" + ("." if len(be) >= 2 else " (one test)."))
        if not math.isnan(ce):
            ok, where = _holds_at_each({r[2]: r[5] for r in cem}, lambda x: abs(x - ce) < 0.05)
            _verdict(L, ok, f"equal to the cohesionless steady-state value (within 0.05){where}.")

    _fig(L, "fig18_kappa", "Fig. 18: proportion of cemented contacts in the band")
    L.append(f"- paper: {R.quote('steady_kappa_vanishes')}; {R.quote('steady_kappa_decay_faster_high_sigma')}.")
    if cem:
        ends = []
        for r in cem:
            s = st.series(r[0], "shear")
            if s and len(s["band_kappa"]):
                k = s["band_kappa"]
                k0 = k[np.isfinite(k)][0] if np.isfinite(k).any() else nan
                ends.append((r[2], k0, st.value(r[0], "shear", "band_kappa")))
        L.append("- here kappa in the band (first row -> end): " +
                 ", ".join(f"sigma* {a:g}: {f(b)} -> {f(c)}" for a, b, c in ends) + ".")
        ok, where = _holds_at_each({a: c for a, _, c in ends}, lambda c: c < 0.1)
        _verdict(L, ok, f"kappa in the band below 0.1 at the end{where}.")
        # Every test starts fully bonded and ends at the same gamma: a faster decay leaves a lower kappa there.
        _verdict(L, all(b[2] < a[2] for a, b in zip(ends, ends[1:])) if len(ends) >= 2 else None,
                 "kappa decays faster at higher sigma*: kappa in the band at the end (the same gamma) falls with "
                 "sigma*: " + ", ".join(f"{f(c)} at {a:g}" for a, _, c in ends) + ".")


def section_steady_rupture(st, R, L):
    """The steady shear with the SPEC's rupture measure beside the studies' (only where the scale has one)."""
    pairs = plots.steady_rupture_pairs(st)
    if not pairs:
        return
    _fig(L, "steady_rupture_measures", "Steady shear with the two rupture measures (contact.rupture)")
    drawn = {r[0] for r in plots.data_steady_rupture(st)[1]}
    lost = [n for pair in pairs for n in pair if n and st.done(n) and n not in drawn]
    if lost:
        L.append(f"- no curve of {', '.join(lost)}: its series.csv is not in this checkout.")
    L.append("- not in the paper: the SPEC's measure (`displacement`) counts towards the rupture criterion every "
             "motion of a bonded pair, the NLGS creep of a sticking bond included; the studies' steady shears use "
             "`plastic`, which counts the steps at a threshold only (README, \"The studies\"; converged in dt and "
             "tol at 400 disks: results/conv-long/).")
    L.append("")
    L.append("| run | rupture | gamma | peak q* | steady q* | steady q*/p* | e end | kappa end | band kappa | "
             "band H/<d> | bonds formed / broken (run) |")
    L.append("|---|---|---|---|---|---|---|---|---|---|---|")
    for v, same in pairs:
        for n in (v, same):
            if not n:
                continue
            if not st.done(n):
                L.append(f"| {n} | {st.meta(n).get('rupture', 'plastic')} | not run yet | | | | | | | | |")
                continue
            g = lambda k: st.value(n, "shear", k)  # noqa: E731
            count = lambda k: (st.summary(n).get(k) or {}).get("value", nan)  # noqa: E731
            L.append(f"| {n} | {st.meta(n).get('rupture', 'plastic')} | {f(g('gamma'))} | {f(g('peak_q_star'))} | "
                     f"{f(g('steady_q_star'))} | {f(g('steady_ratio'))} | {f(g('void_ratio'))} | {f(g('kappa'))} | "
                     f"{f(g('band_kappa'))} | {f(g('band_thickness_d'))} | "
                     f"{f(count('bonds_formed'), 6)} / {f(count('bonds_broken'), 6)} |")


def section_fig19(st, R, L):
    _fig(L, "fig19_compactness", "Fig. 19: yield surfaces of samples of different compactness")
    L.append(f"- paper: {R.quote('compactness_void_ratios')}; {R.quote('compactness_yield_grows_as_e_decreases')}; "
             f"{R.quote('compactness_dense_straight_shifted')}.")
    h, rows = plots.data_fig19(st)
    by = {}
    for r in rows:
        by.setdefault(r[2], []).append(r)
    for d in sorted(by):
        rr = sorted(by[d], key=lambda r: r[1])
        L.append(f"- densified at sigma* = {d:g} (e = {f(rr[0][-1])}): yield (p*, q*) = " +
                 ", ".join(f"({f(r[5])}, {f(r[6])}) at sigma* {r[1]:g}" for r in rr) + ".")
    # Tests under tension whose sample tore apart: in the confinement (no yield point), or in the shear
    # after its peak (the yield point stands; the pulling wall then ran away with the disks bonded to it).
    torn_confined = [r for r in rows if st.torn(r[0], "confine")]
    torn_sheared = [r for r in rows if not st.torn(r[0], "confine") and st.torn(r[0], "shear")]
    if torn_confined:
        L.append("- no yield point where the sample tore apart already in its confinement (beyond its tensile "
                 "strength): " + ", ".join(f"{r[0]} (sigma* {r[1]:g}: e = {f(r[11])} at the end of the "
                                            f"confinement)" for r in torn_confined) + ".")
    if torn_sheared:
        L.append("- torn in the shear after the peak (the pulling top wall ran away with the disks bonded to "
                 "it; the stage stops at 1.5 times its start height): " +
                 ", ".join(f"{r[0]} (sigma* {r[1]:g}, at gamma {f(st.value(r[0], 'shear', 'gamma'))})"
                           for r in torn_sheared) + ".")
    common = None
    for d in by:
        s = {r[1] for r in by[d] if math.isfinite(r[6])}  # with a yield point
        common = s if common is None else common & s
    if common and len(by) >= 2:
        s0 = sorted(common)[0]
        q = [(d, [r[6] for r in by[d] if r[1] == s0][0], by[d][0][-1]) for d in sorted(by)]
        q.sort(key=lambda x: -x[2])  # by decreasing e
        _verdict(L, all(b[1] >= a[1] for a, b in zip(q, q[1:])),
                 f"the yield stress at sigma* = {s0:g} grows as e decreases: " +
                 ", ".join(f"q* = {f(b)} at e = {f(c)}" for _, b, c in q) + ".")


def _first_case(st, study: str, coh: bool | None = None) -> dict | None:
    """The first case of a study, as run (OUT/cases/NAME.toml, parsed); coh: only cohesionless (True) or only
    cemented (False) runs; None: any."""
    import tomllib
    for n in st.names(study):
        path = st.out / "cases" / f"{n}.toml"
        if path.exists() and (coh is None or ("_coh_" in n) == coh):
            return tomllib.loads(path.read_text())
    return None


def _rupture_of(st, study: str) -> str:
    """contact.rupture of the first cemented case of a study, as run (absent: the default, displacement)."""
    case = _first_case(st, study, coh=False)
    return case.get("contact", {}).get("rupture", "displacement") if case else "n/a"


def _solver_of(st, study: str) -> str:
    """The [solver] table of the first case of a study, as run."""
    case = _first_case(st, study)
    return ", ".join(f"{k} {v:g}" for k, v in case.get("solver", {}).items()) if case else "n/a"


def _coh_steady_solver(st) -> str:
    """solver.warm_start of the cohesionless steady shears, as run (absent: the default 1)."""
    case = _first_case(st, "steady", coh=True)
    return f"warm_start {case.get('solver', {}).get('warm_start', 1.0):g}" if case else "n/a"


def section_convergence(st, R, L):
    _convergence_section(st, L, "conv", "convergence", "Convergence study: the steady shears' dt (not in the paper)",
                         "the steady shears")
    _convergence_section(st, L, "conv_yield", "convergence_yield",
                         "Convergence study: the yield tests' dt (not in the paper)", "the yield and Fig. 19 tests")


def _convergence_section(st, L, study, fig, title, used_by):
    _fig(L, fig, title)
    C = st.manifest["params"].get(study)
    metrics = plots.CONV_STUDIES[study]
    if C is None:
        L.append("- not in this study's manifest.")
        return
    L.append(f"- {C['n']} disks, confine + shear at sigma* = {C['sigma']} to gamma = {C['gamma_max']}; shear "
             f"(step_fraction, tol) in {C['settings']} (dt = step_fraction <d> / v_wall; tol_max = 100 tol, "
             f"max_iter and extrapolate as the tests), one change at a time from the setting of {used_by} "
             f"{C['base']}; seeds {C['seeds']} (each its own aggregated + densified sample). "
             "The paper states neither dt nor the tolerance.")
    h, rows = plots.data_convergence(st, study)
    table = plots.convergence_table(rows)
    if not table:
        L.append("- no convergence run finished.")
        return
    L.append("")
    L.append("| step_fraction | tol | " + " | ".join(f"{m} (mean +- std)" for m in metrics) +
             " | seeds | mean wall s |")
    L.append("|---|---|" + "---|" * len(metrics) + "---|---|")
    for sf, tol, stats, wall in table:
        L.append(f"| {sf:g} | {tol:g} | " + " | ".join(f"{f(m)} +- {f(s, 2)}" for m, s, _ in stats) +
                 f" | {stats[0][2]} | {f(wall)} |")
    # Paired differences against the base setting (the one the studies use), per seed, against the seed scatter.
    base = tuple(C["base"])
    finest = next((t for t in table if (t[0], t[1]) == base), None)
    if finest is None:
        L.append("- the base setting has not finished; no differences.")
        return
    L.append("")
    L.append(f"Differences of each setting from the base one (step_fraction {finest[0]:g}, tol {finest[1]:g}), "
             "paired by seed (mean over seeds), against the seed scatter (std over seeds at the base setting):")
    L.append("")
    fine_rows = {r[1]: r for r in rows if (r[2], r[3]) == (finest[0], finest[1])}
    beyond = []
    for sf, tol, stats, _ in table:
        if (sf, tol) == (finest[0], finest[1]):
            continue
        parts = []
        for i, m in enumerate(metrics):
            diffs = [r[4 + i] - fine_rows[r[1]][4 + i] for r in rows if (r[2], r[3]) == (sf, tol) and r[1] in fine_rows]
            d = mean_std(diffs)[0]
            scatter = finest[2][i][1]
            flag = "" if (math.isnan(d) or math.isnan(scatter) or abs(d) <= scatter) else " (beyond the scatter)"
            if flag:
                beyond.append((sf, tol, m))
            parts.append(f"{m} {f(d)} vs {f(scatter)}{flag}")
        L.append(f"- step_fraction {sf:g}, tol {tol:g}: " + "; ".join(parts))
    L.append("")
    if beyond:
        L.append("**Conclusion:** the settings " + ", ".join(f"(sf {a:g}, tol {b:g}: {m})" for a, b, m in beyond) +
                 " move the results by more than the seed scatter; the others do not.")
    else:
        L.append(f"**Conclusion:** halving dt or tightening tol does not move {', '.join(metrics)} by more than "
                 "the seed-to-seed scatter at this size: the base setting is adequate for these measures.")


def section_timings(st, L):
    L += ["", "## Wall time", ""]
    t = st.timings
    inv = t.get("_invocations", [])
    if inv:
        ran = [i for i in inv if i.get("runs_done")]
        L.append("- study invocations that ran something: " + "; ".join(
            f"{i['started']}: {f(i['wall_s'], 4)} s, {i['runs_done']} runs, --jobs {i['jobs']}" for i in ran) +
                 f" (total {f(sum(i['wall_s'] for i in ran), 4)} s).")
    elif "_last_invocation_wall_s" in t:
        L.append(f"- last invocation: {t['_last_invocation_wall_s']} s.")
    by_type = {}
    for n, r in st.runs.items():
        w = st.wall_s(n)
        if not math.isnan(w):
            c = t.get(n, {}).get("cpu_s", nan)
            key = r["study"] + ("/" + r["meta"].get("kind", "") if r["study"] == "samples" else "")
            by_type.setdefault(key, []).append((w, c))
    L.append("")
    L.append("Wall time depends on the machine's load (it was shared with other work); the CPU time of each "
             "`cemcd` process does not (n/a: measured before CPU times were recorded).")
    L.append("")
    L.append("| run type | runs | wall total s | wall mean s | wall max s | CPU total s |")
    L.append("|---|---|---|---|---|---|")
    for k, v in sorted(by_type.items()):
        w = [a for a, _ in v]
        c = [b for _, b in v if not math.isnan(b)]
        L.append(f"| {k} | {len(v)} | {f(sum(w), 4)} | {f(sum(w) / len(w))} | {f(max(w))} | "
                 f"{f(sum(c), 4) if c else 'n/a'}{'' if len(c) == len(v) else f' ({len(c)} runs)'} |")
    allw = [a for v in by_type.values() for a, _ in v]
    allc = [b for v in by_type.values() for _, b in v if not math.isnan(b)]
    L.append(f"| all | {len(allw)} | {f(sum(allw), 4)} | | | {f(sum(allc), 4)} ({len(allc)} runs) |")
    L.append("")
    L.append("Per run (wall s): " + ", ".join(f"{n} {f(st.wall_s(n))}" for n in st.runs
                                             if not math.isnan(st.wall_s(n))))
    missing = [n for n in st.runs if not st.done(n)]
    if missing:
        L.append("")
        L.append(f"**Not finished ({len(missing)}):** {', '.join(missing)}")


def write_report(out) -> Path:
    st = Study(Path(out))
    R = Ref()
    P = st.manifest["params"]
    L = [f"# cemcd studies: {st.manifest['scale']} scale", "",
         "Generated by `scripts/studies/run_studies.py` (figures: `plots.py`, this page: `report.py`). "
         "Each figure is set beside what the paper states (`reference/paper_values.json`); the verdicts are "
         "computed from the numbers shown, with the criterion stated.", "",
         "## Set-up and scale-downs", "",
         f"- {P['n']} disks (paper: {R.value('construction_n_disks')}); diameters uniform in [0.4, 1.6] <d>; "
         "one aggregation (seed 1) per material, densified along one loading path (each sample from the previous one) at sigma* in " + f"{P['densify_sigma']}.",
         "- cohesionless reference: h = sigma_a = mu_r = 0 in [construction], [initial], [residual]; "
         "stress_scale 3 kPa as for the cemented material.",
         f"- construction stages: [solver] {_solver_of(st, 'samples')}; tests (confine, shear): "
         f"{_solver_of(st, 'yield')}; densify: {P.get('densify')} (else the defaults); confine: the equilibrium criterion "
         f"or about {P.get('confine_max_steps')} steps (max_time = that many dt), and before a shear also "
         f"{P.get('test_confine')}. A stage stopped by max_time is flagged `timed_out` in its summary.json.",
         f"- K0 sigma*: {P['k0_sigma']} (cohesionless: {P['k0_coh_sigma']}); yield tests: {P['yield_sigma']} to "
         f"gamma {P['yield_gamma_max']}; steady tests: {P['steady_sigma']} to gamma {P['steady_gamma_max']} "
         f"(paper {R.value('shear_gamma_max')}), cohesionless steady at {P['steady_coh_sigma']}; Fig. 19 surfaces: "
         f"{st.manifest['surface']}.",
         f"- shear time step (dt = step_fraction <d> / v_wall): steady shears step_fraction "
         f"{P['shear_step_fraction'] or 'default 0.001'}; yield and Fig. 19 tests "
         f"{P.get('yield_step_fraction', P['shear_step_fraction'])} (their peak comes within a few steps); see the "
         "two convergence studies for their effect.",
         f"- bond rupture measure (contact.rupture): cemented steady shears {_rupture_of(st, 'steady')}, convergence "
         f"study of the steady shears {_rupture_of(st, 'conv')}; K0, yield and Fig. 19 tests "
         f"{_rupture_of(st, 'yield')} (plastic: only the motion in steps at a threshold counts towards Omega; "
         "README, \"The studies\").",
         f"- the cohesionless steady shears' [solver]: {_coh_steady_solver(st)} (the NLGS starts each step from that "
         "fraction of the last step's impulses; at 1 their statically indeterminate horizontal stress grows with "
         "the strain: README, \"a partial warm start\").",
         "- the tests start from the sample densified at sigma* = 0.01 (`[sample] from`), as in the paper."]
    missing = [n for n in st.runs if not st.done(n)]
    if missing:
        L += ["", f"**Status: incomplete: {len(st.runs) - len(missing)} of {len(st.runs)} runs finished.** The "
                  "sections below use what exists; a figure or verdict without its runs says so or is missing. "
                  "Continue the study with the same command (`bash scripts/"
                  + ("run_paper_scale.sh" if st.manifest.get("scale") == "paper" else "run_main.sh")
                  + "`): finished runs are skipped, interrupted ones continue from their checkpoint."]
        if (st.out / "interim" / "steady_shears.png").exists():
            L.append("The steady shears so far, those in progress drawn to their last checkpoint (not judged here): "
                     "`interim/steady_shears.png` and `interim/steady_profiles.png` (`scripts/studies/interim.py`; "
                     "redraw them with it).")
        stale = [n for n in st.runs if st.stale(n) and (st.out / "runs" / n / "summary.json").exists()]
        if stale:
            L.append(f"Not counted and not shown: {len(stale)} runs whose results are of an earlier case (their case "
                     f"changed since; the same command re-runs them): {', '.join(stale)}.")
    at = len(L)
    for sec in (section_fig08, section_fig10, section_fig11_12, section_fig13_18, section_steady_rupture, section_fig19,
                section_convergence):
        try:
            sec(st, R, L)
        except Exception as e:  # a section whose data is missing must not stop the report
            L.append(f"- (section not written: {type(e).__name__}: {e})")
    if st.carried:  # known only once the sections have read them
        L[at:at] = ["", f"Curves of {len(st.carried)} runs whose series.csv / profile.csv this checkout lacks "
                        "(git keeps their summaries only) are those the previous drawing kept in `figures/` "
                        f"(results_io.py): {', '.join(sorted(st.carried))}."]
    section_timings(st, L)
    path = Path(out) / "report.md"
    path.write_text("\n".join(L) + "\n")
    return path


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: report.py OUT (a study's output folder, after plots.py OUT)")
    print(write_report(sys.argv[1]))
