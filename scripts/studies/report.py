#!/usr/bin/python3
"""OUT/report.md: each figure of a study beside what the paper states
(reference/paper_values.json), with plain verdicts and numbers, the
convergence table and the wall time of every run. Every verdict states its
criterion and tolerance, read from that file (verdicts.py); the
measurements it judges are measures.py's. `report.py OUT` or
report.write_report(OUT) (after plots.make_all(OUT))."""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
sys.path.insert(0, str(HERE))

import measures  # noqa: E402
import plots  # noqa: E402
import report_micro  # noqa: E402
from results_io import Study, mean_std  # noqa: E402
from verdicts import Ref, f, holds_at_each, holds_for_all, judge, non_increasing  # noqa: E402

nan = math.nan


def _fig(lines, name, title):
    lines += ["", f"## {title}", "", f"![{name}](figures/{name}.png)  (data: `figures/{name}.csv`)", ""]


def section_fig08(st, R, L):
    _fig(L, "fig08_void_ratio", "Fig. 8: void ratio after densification")
    h, rows = plots.data_fig08(st)
    lo, hi = R.value("compactness_void_ratio_range")
    L.append(f"- paper: {R.quote('densification_e_vs_sigma_star')}; {R.quote('densification_cohesionless_reference_e')}"
             f"; the samples of Fig. 19 span e = {lo}-{hi}.")
    cem = sorted([r for r in rows if r[0] == "cem"], key=lambda r: r[1])
    coh = sorted([r for r in rows if r[0] == "coh"], key=lambda r: r[1])
    L.append("- here: cemented " + ", ".join(f"e = {f(r[2])} at sigma* = {r[1]:g}" for r in cem) +
             "; cohesionless " + ", ".join(f"e = {f(r[2])} at {r[1]:g}" for r in coh) + ".")
    tout = [f"{r[0]} {r[1]:g}" for r in rows if r[4]]
    if tout:
        L.append(f"- densifications stopped by max_time before the equilibrium criterion: {', '.join(tout)} "
                 "(their e is an upper bound).")
    agg = [n for n in st.names("samples", kind="aggregate") if st.done(n)]
    if agg:
        met = {n: bool((st.stage(n, "aggregate") or {}).get("criterion_met")) for n in agg}
        judge(L, R, "construction_aggregation_stops", all(met.values()),
              "the aggregation ends at rest: " + ", ".join(
                  f"{n}: kinetic energy {f(st.value(n, 'aggregate', 'kinetic_energy_ratio'))} of its start "
                  f"(ke_ratio {f(st.value(n, 'aggregate', 'ke_ratio'))}) after {f(st.value(n, 'aggregate', 'time'))} s, "
                  f"{'its criterion' if met[n] else 'stopped by max_time'}" for n in agg) + ".")
    if len(cem) >= 2:
        e = [r[2] for r in cem]
        judge(L, R, "densification_e_vs_sigma_star", non_increasing(e, R.tol("densification_e_vs_sigma_star")),
              f"e of the cemented sample decreases with sigma* (from {f(e[0])} to {f(e[-1])}).")
    if cem and coh:
        cm = {r[1]: r[2] for r in coh}
        pairs = [(r[2], cm[r[1]]) for r in cem if r[1] in cm]
        judge(L, R, "densification_cohesionless_reference_e", holds_for_all([a - b for a, b in pairs], lambda x: x > 0),
              "the cohesionless material is denser than the cemented one at the same sigma* (paper: the dashed "
              "line lies below): " + ", ".join(f"{f(a)} vs {f(b)}" for a, b in pairs) + ".")
    if cem:
        e = [r[2] for r in cem]
        tol = R.tol("compactness_void_ratio_range")
        share = measures.covered_share(e, lo, hi)
        judge(L, R, "compactness_void_ratio_range", min(e) <= lo + tol and max(e) >= hi - tol,
              f"the densified void ratios span the paper's range {lo}-{hi}: here {f(min(e))}-{f(max(e))}, "
              f"{f(100 * share)} % of it.")
    report_micro.fabric_verdict(st, R, L)


def section_fig10(st, R, L):
    _fig(L, "fig10_k0", "Fig. 10: K0 trajectory")
    h, rows = plots.data_fig10(st)
    p_tr = R.value("k0_transition_p_star")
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
        judge(L, R, "k0_tension_sustained", len(ok) == len(neg),
              f"confinement at negative sigma* reached equilibrium in {len(ok)} of {len(neg)} tests (the others "
              "stopped by max_time or lost the wall).")
    above = [r for r in cem if r[2] > p_tr]
    if above and kc == kc:
        ratios = {r[1]: r[3] / r[2] for r in above}
        ok, where = holds_at_each(ratios, lambda x: R.within("k0_close_to_cohesionless_above", x, kc))
        judge(L, R, "k0_close_to_cohesionless_above", ok,
              f"above p* = {p_tr} the cemented q*/p* ({', '.join(f(x) for x in ratios.values())}) is close to the "
              f"cohesionless K0 slope {f(kc)}{where}.")
    branch = [r for r in cem if r[1] >= 0 and r[2] <= p_tr and not r[7]]
    ratio = measures.curvature_ratio([r[2] for r in branch], [r[3] for r in branch])
    judge(L, R, "k0_curved_below_transition", ratio < R.tol("k0_curved_below_transition") if ratio == ratio else None,
          f"below p* = {p_tr} the compression branch (sigma* >= 0) is curved: a parabola leaves {f(ratio)} of a "
          f"straight line's squared residual ({len(branch)} points).")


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
    L.append("- the yield point is the first (rigid) peak of q* against eps_q: the first row whose q* is at least "
             f"every earlier row's and is not exceeded within the next {measures.YIELD_WINDOW_EPS_Q:g} of eps_q "
             "(cemcd's summary; recomputed here from the rows, so that summaries made before the rule are judged "
             "alike); the plastic increment (d eps_p, d eps_q) over that window after it.")
    L.append("")
    L.append("| sigma* | p* confined | q* confined | p* at yield | q* at yield | eps_q at yield | d eps_p | d eps_q | psi (deg) "
             f"| q* at eps_q = {YIELD_ROBUST_EPS_Q:g} | yield from |")
    L.append("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in sorted(rows, key=lambda r: r[1]):
        L.append(f"| {r[1]:g} | {f(r[3])} | {f(r[4])} | {f(r[5])} | {f(r[6])} | {f(r[7])} | {f(r[8])} | {f(r[9])} | "
                 f"{f(r[10])} | {f(nan if math.isnan(r[6]) else q_at_eps_q(st, r[0], YIELD_ROBUST_EPS_Q))} | {r[12]} |")
    L.append(f"- on some samples the first steps' spike of q* depends on dt (up to ~10 % below the value at 1/8 of "
             f"the studies' dt), while q* from eps_q = {YIELD_ROBUST_EPS_Q:g} on moves by 0.2-4 % "
             "(results/yield-peak/): the column before last.")
    largest = [(r, st.value(r[0], "shear", "max_q_star"), st.value(r[0], "shear", "max_eps_q")) for r in rows]
    later = [(r, q, e) for r, q, e in largest if q == q and q > r[6] * (1 + 1e-9)]
    if later:
        L.append("- a larger q* comes later (not the yield point) at " +
                 ", ".join(f"sigma* {r[1]:g}: {f(q)} at eps_q {f(e)}" for r, q, e in later) + ".")
    no_yield = [r[1] for r in rows if not math.isfinite(r[6])]  # torn in the confinement
    rows = [r for r in rows if math.isfinite(r[6])]
    if no_yield:
        L.append("- no yield point (the sample tore apart in its confinement) at sigma* = " +
                 ", ".join(f"{x:g}" for x in no_yield) + "; the checks below leave it out.")
    # The rigid peak: small eps_q, and q* lower after it (not the test's last rows, still rising).
    peak_tol = R.tol("yield_q_star_rigid_peak")
    rigid = {}
    for r in rows:
        s = st.series(r[0], "shear")
        if s and len(s.get("q_star", [])) >= 3:
            y = measures.yield_point(s["eps_q"], s["eps_p"], s["p_star"], s["q_star"])
            rigid[r[1]] = (y["eps_q"], y["softens"] and y["index"] < len(s["q_star"]) - 2)
        else:
            rigid[r[1]] = (r[7], nan)
    ok, where = holds_at_each({s: (e if soft is True else (nan if soft != soft else math.inf))
                               for s, (e, soft) in rigid.items()}, lambda e: e <= peak_tol)
    judge(L, R, "yield_q_star_rigid_peak", ok,
          "q* rises to its first peak with almost no strain and softens after it: eps_q at the peak " +
          ", ".join(f"{f(e)} at sigma* {s:g}{'' if soft is True else (' (no softening within the test)' if soft is False else '')}"
                    for s, (e, soft) in rigid.items()) + f"{where}.")
    # p* nearly constant over Fig. 11's range.
    spread = {}
    for r in rows:
        s = st.series(r[0], "shear")
        if s and len(s.get("p_star", [])):
            scale = max(abs(r[3]), r[6])
            spread[r[1]] = (measures.spread_below(s["eps_q"], plots.FIG11_EPS_Q_MAX, s["p_star"]), scale)
    if spread:
        rel = {s: a / b if b > 0 else nan for s, (a, b) in spread.items()}
        ok, where = holds_at_each(rel, lambda x: x <= R.tol("yield_p_star_nearly_constant"))
        judge(L, R, "yield_p_star_nearly_constant", ok,
              f"p* nearly constant over eps_q <= {plots.FIG11_EPS_Q_MAX:g}: its range " +
              ", ".join(f"{f(a)} ({f(a / b if b else nan, 2)} of {f(b)}) at sigma* {s:g}" for s, (a, b) in spread.items())
              + f"{where}.")
    else:
        judge(L, R, "yield_p_star_nearly_constant", None, "p* during the yield tests: no rows here.")
    dil = {r[1]: r[8] for r in rows}   # d eps_p < 0: dilation (compression positive)
    low = [s for s in (-0.1, 0.0) if s in dil]
    high = [s for s in (0.1, 0.2) if s in dil]
    for sig, ref_id, word, test in ((low, "yield_dilation_low_sigma", "dilation", lambda x: x < 0),
                                    (high, "yield_contraction_high_sigma", "contraction", lambda x: x > 0)):
        if sig:
            ok, where = holds_at_each({s: dil[s] for s in sig}, test)
            judge(L, R, ref_id, ok, f"{word} at yield at sigma* = "
                  + ", ".join(f"{s:g} (d eps_p = {f(dil[s])})" for s in sig) + f"{where}.")
    pts = sorted([(r[5], r[6], r[8], r[9], r[10]) for r in rows if not math.isnan(r[5])])
    if len(pts) >= 2:
        p, q, dp, dq, psi = (np.array(x) for x in zip(*pts))
        p0 = measures.sign_change(p, dp)
        target = R.value("yield_dilatant_p_star_limit")
        judge(L, R, "yield_dilatant_p_star_limit", R.within("yield_dilatant_p_star_limit", p0, target) if p0 == p0 else
              (None if not len(dp) else False),
              f"the plastic strain vectors turn from dilatant to contractant at p* = {f(p0)} (paper ~{target}).")
        judge(L, R, "yield_dilatancy_depends_on_confinement", non_increasing(psi, 0.0),
              "psi at yield decreases with p*: " + ", ".join(f"{f(a)} deg at p* {f(b)}" for a, b in zip(psi, p)) + ".")
    if len(pts) >= 3:
        c = measures.quadratic_fit(p, q)
        judge(L, R, "yield_surface_concave_down", bool(c[0] < 0),
              f"yield surface concave down: quadratic fit q* = {f(c[0])} p*^2 + {f(c[1])} p* + {f(c[2])}.")
        dev = measures.normality_deviation(p, q, dp, dq)
        worst = max([d for d in dev if d == d], default=nan)
        target = R.value("yield_normality_deviation_max")
        judge(L, R, "yield_normality_deviation_max",
              R.within("yield_normality_deviation_max", worst, target) if worst == worst else None,
              "deviation of the plastic strain vectors from the normal of the yield surface: " +
              ", ".join(f"{f(d, 2)} deg at p* {f(a)}" for d, a in zip(dev, p)) +
              f"; largest {f(worst, 2)} deg (paper: up to about {target}).")
    M = plots.coulomb_slope(st)
    L.append(f"- cohesionless steady-state Coulomb line drawn: q*/p* = {f(M)} (from the cohesionless steady run(s)).")


# "Initially rises to a peak" (Sec. IV B 1): the first peak of q* within the first STEADY_EARLY_GAMMA of a
# steady shear, the range of the yield tests, whose peaks come at eps_q ~1e-4 to 5e-3.
STEADY_EARLY_GAMMA = 0.05


# p* of a steady shear is judged by its means over windows of this much gamma (the profiles' interval):
# the row-to-row fluctuations of a sheared sample are not a change of p*.
STEADY_P_WINDOW = 0.1


def early_peak(st, name: str) -> tuple[float, float, float]:
    """(the first peak of q* (measures.first_peak) among the rows at gamma <= STEADY_EARLY_GAMMA, its gamma,
    the median gamma between rows) of a steady shear's series (nan without one)."""
    s = st.series(name, "shear")
    if not s or not len(s.get("gamma", [])):
        return nan, nan, nan
    g, q = s["gamma"], s["q_star"]
    k = np.nonzero((g <= STEADY_EARLY_GAMMA) & np.isfinite(q))[0]
    if not len(k):
        return nan, nan, nan
    i = k[measures.first_peak(s["eps_q"][k], q[k])]
    return float(q[i]), float(g[i]), float(np.median(np.diff(g))) if len(g) > 1 else nan


def resolves_start(st, name: str) -> bool:
    """Whether a steady shear's rows resolve its rigid initial peak (measures.rows_resolve_start)."""
    s = st.series(name, "shear")
    return bool(s) and measures.rows_resolve_start(s["gamma"], s["eps_q"])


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
        L.append("- no cemented steady shear of the studies' own rupture measure has finished here; the variant is "
                 "in the section \"Steady shear with the two rupture measures\" below.")
    if cem:
        L.append("")
        L.append("| sigma* | first peak q* | steady q* | steady p* | steady q*/p* | e confined | e end | band H/<d> | band e | I (band) |")
        L.append("|---|---|---|---|---|---|---|---|---|---|")
        for r in cem + coh:
            L.append(f"| {r[2]:g}{' (cohesionless)' if r[1] == 'coh' else ''} | {f(early_peak(st, r[0])[0])} | {f(r[8])} | "
                     f"{f(r[7])} | {f(r[6])} | {f(r[11])} | {f(r[10])} | {f(r[3])} | {f(r[5])} | {f(r[14])} |")
        early = [(r[2], *early_peak(st, r[0]), r[8], resolves_start(st, r[0])) for r in cem]
        L.append(f"- initial peak: the first peak of q* at gamma <= {STEADY_EARLY_GAMMA:g} / steady q*: " +
                 ", ".join(f"sigma* {s:g}: {f(q / qs if qs else nan)} (q* {f(q)} at gamma {f(g)}"
                           f"{'' if res else f', rows every ~{f(dg)} of gamma'})" for s, q, g, dg, qs, res in early) + ".")
        up = 1 + R.tol("steady_peak_then_residual_undamaged")
        flat = 1 + R.tol("steady_no_peak_damaged")
        damaged = R.d["steady_confinement_damage_threshold"]["min"]  # above it, damaged in the confinement: no peak
        for ref_id, sel, test, word in (
                ("steady_peak_then_residual_undamaged", lambda s: s <= damaged, lambda x: x > up, "an initial peak above"),
                ("steady_no_peak_damaged", lambda s: s > damaged, lambda x: x <= flat, "no initial peak above")):
            pick = [(s, q / qs if qs else nan, res) for s, q, g, dg, qs, res in early if sel(s)]
            if not pick:
                continue
            unresolved = [s for s, _, res in pick if not res]
            ok, where = holds_at_each({s: x for s, x, _ in pick}, test)
            claim = (f"{word} the residual strength (ratio to the steady q* {'>' if 'undamaged' in ref_id else '<='} "
                     f"1 + {f(R.tol(ref_id))}) at sigma* {', '.join(f'{s:g}' for s, _, _ in pick)}")
            if unresolved:
                judge(L, R, ref_id, None, claim + ": the rows of sigma* " + ", ".join(f"{s:g}" for s in unresolved) +
                      " come every ~0.005 of gamma and miss a peak within ~1e-4 of eps_q (the yield tests' "
                      "peaks); the paper's protocol writes a row every step to gamma 0.01.")
            else:
                judge(L, R, ref_id, ok, claim + f"{where}.")
        vol = [(r[2], r[10]) for r in cem]
        judge(L, R, "steady_volume_larger_low_sigma", non_increasing([b for _, b in vol], R.tol("steady_volume_larger_low_sigma")),
              "steady void ratio (volume) larger at lower sigma*: " + ", ".join(f"{f(b)} at {a:g}" for a, b in vol) + ".")
        h13, rows13 = plots.data_fig13(st)
        by = {}
        for row in rows13:
            by.setdefault(row[0], []).append(row)
        frac = 0.2
        stab = {}
        for r in cem:
            rr = by.get(r[0], [])
            g = np.array([x[h13.index("gamma")] for x in rr])
            v = np.array([x[h13.index("V_over_V0")] for x in rr])
            slope = measures.slope_over_tail(g, v, frac)
            stab[r[2]] = (float(v[-1]) if len(v) else nan, slope)
        tol = R.tol("steady_contraction_to_steady")
        ok, where = holds_at_each({s: (slope if end < 1 else math.inf) if end == end else nan
                                   for s, (end, slope) in stab.items()}, lambda x: abs(x) <= tol)
        judge(L, R, "steady_contraction_to_steady", ok,
              f"the volume contracts and stabilises: V/V0 at the end, and its slope over the last {frac:g} of the "
              "shear: " + ", ".join(f"{f(e)}, {f(sl, 2)} per unit gamma at sigma* {s:g}" for s, (e, sl) in stab.items())
              + f"{where}.")
        pconst = {}
        for r in cem:
            rr = by.get(r[0], [])
            means = measures.window_means([x[h13.index("gamma")] for x in rr], [x[h13.index("p_star")] for x in rr],
                                          STEADY_P_WINDOW)
            pconst[r[2]] = (max(abs(m - means[0]) for m in means) / abs(means[0]) if means and means[0] else nan)
        ok, where = holds_at_each(pconst, lambda x: x <= R.tol("steady_p_star_nearly_constant"))
        judge(L, R, "steady_p_star_nearly_constant", ok,
              f"p* nearly constant: the largest departure of its mean over a window of {STEADY_P_WINDOW:g} of gamma "
              "from the first window's, relative: " +
              ", ".join(f"{f(x, 2)} at sigma* {s:g}" for s, x in pconst.items()) + f"{where}.")
        gm = st.manifest["params"]["steady_gamma_max"]
        L.append(f"- shear here up to gamma = {gm} (paper: {R.value('shear_gamma_max')}); the steady-state "
                 "figures are the mean over gamma >= 0.6 gamma_max.")

    _fig(L, "fig14_stress_paths", "Fig. 14: stress paths of the steady-state tests")
    M = plots.coulomb_slope(st)
    L.append(f"- paper: {R.quote('steady_approaches_cohesionless_envelope')}.")
    if cem and not math.isnan(M):
        ok, where = holds_at_each({r[2]: r[6] for r in cem},
                                  lambda x: R.within("steady_approaches_cohesionless_envelope", x, M))
        judge(L, R, "steady_approaches_cohesionless_envelope", ok,
              f"the steady q*/p* ({', '.join(f(r[6]) for r in cem)}) is close to the cohesionless {f(M)}{where}.")

    _fig(L, "fig15_profiles", "Fig. 15: displacement profiles")
    L.append(f"- paper: {R.quote('band_localized_low_sigma')}; {R.quote('band_homogeneous_high_sigma')}.")
    if cem:
        frac = {r[2]: r[3] / sample_height_d(st, r[0]) for r in cem}
        L.append("- here, the band over the sample's height at the end (H / height): " +
                 ", ".join(f"{f(x)} at sigma* = {s:g}" for s, x in frac.items()) + ".")
        # The final profile sums the whole shear, so a band that narrows late still reads wide there;
        # the increments of the steady part (Fig. 16) say where the sample shears at the end.
        frac_now = {r[2]: r[12] / sample_height_d(st, r[0]) for r in cem if r[12] == r[12]}
        for label, fr in (("", frac), ("from the increments of the steady part: ", frac_now)):
            for ref_id, localized in (("band_localized_low_sigma", True), ("band_homogeneous_high_sigma", False)):
                sig = [s for s in R.d[ref_id]["conditions"]["sigma_star"] if s in fr]
                if sig:
                    cut = R.tol(ref_id)
                    ok, where = holds_at_each({s: fr[s] for s in sig}, lambda x: (x < cut) == localized)
                    judge(L, R, ref_id, ok, f"{label}{'localized' if localized else 'homogeneous'} at sigma* = "
                          + ", ".join(f"{s:g} (H / height {f(fr[s])})" for s in sig) + f"{where}.")
    _fig(L, "fig16_band_thickness", "Fig. 16: band thickness H/<d> and inertia number")
    L.append(f"- paper: H/<d> ~ {R.value('band_thickness_min')} as sigma* -> 0, growing linearly with sigma* up to "
             f"the sample thickness ({R.value('band_thickness_max')} <d>).")
    L.append(f"- the paper's inertia number (Eq. 16): I = gamma_dot <d> / sqrt(sigma_wall / rho) with gamma_dot = "
             f"v_wall / H, and v_wall = 0.01 sqrt(sigma_wall / rho): I = 0.01 <d> / H, so its "
             f"I = {R.value('inertia_number_at_0p02')} at sigma* = 0.02 and {R.value('inertia_number_at_0p4')} at 0.4 "
             f"restate H = {R.value('band_thickness_at_0p02_from_inertia')} and "
             f"{R.value('band_thickness_at_0p4_from_inertia')} <d>: they are not judged apart from H. I is judged "
             "against the quasi-static bound only.")
    if cem:
        H = {r[2]: r[3] for r in cem}
        hs = [sample_height_d(st, r[0]) for r in cem]
        L.append("- here (final profile): " + ", ".join(f"H = {f(H[s])} <d> (sample {f(t)} <d>) at sigma* = {s:g}"
                                                        for s, t in zip(H, hs)) + ".")
        Hi = {r[2]: (r[12], r[13]) for r in cem}
        L.append("- the band where the sample shears now, from the displacement increments between successive "
                 "profiles of the steady part (the same 10-90 % rule; the final profile also counts where a band "
                 "has been): " + ", ".join(f"H = {f(Hi[s][0])} +- {f(Hi[s][1], 2)} <d> at sigma* = {s:g}"
                                           for s in sorted(Hi)) + ".")
        s0 = min(H)
        target = R.value("band_thickness_min")
        judge(L, R, "band_thickness_min", R.within("band_thickness_min", H[s0], target),
              f"band ~{target} <d> at sigma* -> 0: here {f(H[s0])} <d> at sigma* = {s0:g} (final profile).")
        if Hi:
            si = min(Hi)
            judge(L, R, "band_thickness_min",
                  R.within("band_thickness_min", Hi[si][0], target) if Hi[si][0] == Hi[si][0] else None,
                  f"from the increments: band ~{target} <d> at sigma* -> 0; here {f(Hi[si][0])} <d> at sigma* = {si:g}.")
        ss = sorted(H)
        judge(L, R, "band_thickness_linear_growth",
              non_increasing([-H[s] for s in ss], R.tol("band_thickness_linear_growth")),
              "H grows with sigma*: " + ", ".join(f"{f(H[s])} at {s:g}" for s in ss) + ".")
        I = {r[2]: r[14] for r in cem}
        ok, where = holds_at_each(I, lambda x: x < R.tol("inertia_quasistatic"))
        judge(L, R, "inertia_quasistatic", ok,
              "quasi-static: I from the band's shear rate (v_wall over the band where the sample shears now, the "
              "increments' H) " + ", ".join(f"{f(i)} at sigma* {s:g}" for s, i in I.items()) + f"{where}.")
        h_sample = np.nanmax(hs) if hs else nan
        h_paper = float(R.value('band_thickness_max'))
        if h_sample < 0.8 * h_paper:
            L.append("- at this scale the sample is only about " + f(h_sample) +
                     f" <d> high (paper: {R.value('band_thickness_max')} <d>): the band saturates much earlier, so "
                     "the linear growth can only be seen over a short range.")
        else:
            L.append("- the sample is about " + f(h_sample) + f" <d> high (paper: the band fills the sample at "
                     f"{R.value('band_thickness_max')} <d>).")

    _fig(L, "fig17_band_void_ratio", "Fig. 17: void ratio in the band")
    L.append(f"- paper: {R.quote('band_void_ratio_steady_common')}.")
    if cem:
        be = [r[5] for r in cem]
        ce = mean_std([r[5] for r in coh])[0]
        spread = max(be) - min(be)
        tol = R.tol("band_void_ratio_steady_common")
        L.append(f"- here: band e at the steady state {', '.join(f(x) for x in be)} (spread {f(spread)}); "
                 f"cohesionless {f(ce)}.")
        judge(L, R, "band_void_ratio_steady_common", spread < tol if len(be) >= 2 else None,
              "the same band void ratio for all sigma*" + ("." if len(be) >= 2 else " (one test)."))
        if not math.isnan(ce):
            ok, where = holds_at_each({r[2]: r[5] for r in cem}, lambda x: abs(x - ce) <= tol)
            judge(L, R, "band_void_ratio_steady_common", ok, f"equal to the cohesionless steady-state value{where}.")

    _fig(L, "fig18_kappa", "Fig. 18: proportion of cemented contacts in the band")
    L.append(f"- paper: {R.quote('steady_kappa_vanishes')}; {R.quote('steady_kappa_decay_faster_high_sigma')}.")
    if cem:
        ends = []
        for r in cem:
            s = st.series(r[0], "shear")
            if s and len(s.get("band_kappa", [])):
                k = s["band_kappa"]
                k0 = k[np.isfinite(k)][0] if np.isfinite(k).any() else nan
                ends.append((r[2], k0, st.value(r[0], "shear", "band_kappa"), measures.half_life(s["gamma"], k)))
        L.append("- here kappa in the band (first row -> end; gamma at which it halves): " +
                 ", ".join(f"sigma* {a:g}: {f(b)} -> {f(c)}; {f(g) if g != math.inf else 'not within the shear'}"
                           for a, b, c, g in ends) + ".")
        tol = R.tol("steady_kappa_vanishes")
        ok, where = holds_at_each({a: c for a, _, c, _ in ends}, lambda c: c < tol)
        judge(L, R, "steady_kappa_vanishes", ok, f"kappa in the band vanishes at the end{where}.")
        halves = [g for *_, g in ends]
        decided = len(ends) >= 2 and any(g != math.inf for g in halves)
        judge(L, R, "steady_kappa_decay_faster_high_sigma", non_increasing(halves, 0.0) if decided else None,
              "kappa decays faster at higher sigma*: the gamma at which kappa in the band halves, by sigma*: " +
              ", ".join(f"{f(g) if g != math.inf else 'beyond the end'} at {a:g}" for a, _, _, g in ends) + ".")


def section_steady_rupture(st, R, L):
    """The steady shear with the paper's rupture measure beside the studies' (only where the scale has one)."""
    pairs = plots.steady_rupture_pairs(st)
    if not pairs:
        return
    _fig(L, "steady_rupture_measures", "Steady shear with the two rupture measures (contact.rupture)")
    drawn = {r[0] for r in plots.data_steady_rupture(st)[1]}
    lost = [n for pair in pairs for n in pair if n and st.done(n) and n not in drawn]
    if lost:
        L.append(f"- no curve of {', '.join(lost)}: its series.csv is not in this checkout.")
    own = _rupture_of(st, "steady")
    L.append("- the paper's rule (`displacement`) counts towards Omega every motion of a bonded pair, the "
             "NLGS creep of a sticking bond included; `plastic` counts only the steps at a threshold (docs/studies.md; "
             "converged in dt and tol at 400 disks: results/conv-long/). This study's steady shears use "
             f"`{own}`; the variant beside them is not among Figs. 13-18.")
    L.append("")
    L.append("| run | rupture | gamma | first peak q* | steady q* | steady q*/p* | e end | kappa end | band kappa | "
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
            L.append(f"| {n} | {st.meta(n).get('rupture', 'plastic')} | {f(g('gamma'))} | {f(early_peak(st, n)[0])} | "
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
    old_rule = [r[0] for r in rows if r[12] == "summary, largest q*"]
    if old_rule:
        L.append("- the yield points of " + ", ".join(old_rule) + " are their summaries' largest q* (made before "
                 "cemcd took the first peak, and their rows are not in this checkout): where a sample compacts "
                 "after its collapse, that is not the rigid peak.")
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
        judge(L, R, "compactness_yield_grows_as_e_decreases", all(b[1] >= a[1] for a, b in zip(q, q[1:])),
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
    protocol, Q = report_micro._protocol(st)
    densified = ("each densified from the finished aggregate" if Q.get("densify_from") == "aggregate" else
                 "densified along one loading path (each sample from the previous one)")
    L = [f"# cemcd studies: {st.manifest['scale']} scale (protocol {protocol})", "",
         "Generated by `scripts/studies/run_studies.py` (figures: `plots.py`, this page: `report.py`). "
         "Each figure is set beside what the paper states (`reference/paper_values.json`); the verdicts are "
         "computed from the numbers shown, each with its criterion and tolerance, which that file states "
         "(`verdict`; most tolerances are chosen there, the paper giving none)."]
    report_micro.section_departures(st, R, L)
    L += ["", "## Set-up and scale-downs", "",
         f"- {P['n']} disks (paper: {R.value('construction_n_disks')}); diameters uniform in [0.4, 1.6] <d>; "
         f"one aggregation (seed 1) per material, {densified} at sigma* in " + f"{P['densify_sigma']}.",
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
         "docs/studies.md).",
         f"- the cohesionless steady shears' [solver]: {_coh_steady_solver(st)} (the NLGS starts each step from that "
         "fraction of the last step's impulses; at 1 their statically indeterminate horizontal stress grows with "
         "the strain: docs/solver.md, warm_start).",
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
    for sec in (section_fig08, section_fig10, section_fig11_12, section_fig13_18, section_steady_rupture,
                report_micro.section_breakage, report_micro.section_fabric, section_fig19, section_convergence):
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
