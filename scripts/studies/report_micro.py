"""The report's sections beyond the paper's figures: where this study departs
from the paper and why (at the top), the bond ruptures by cause (the
subject of the paper's part II) and the contact fabric (Fig. 8's insets),
with the fabric's verdict for Fig. 8. Reads through results_io.Study and
plots' data functions; judges through verdicts.py."""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import plots  # noqa: E402
import studies  # noqa: E402
from verdicts import Ref, f, holds_at_each, judge  # noqa: E402

nan = math.nan


def _protocol(st) -> tuple[str, dict]:
    """The protocol the study was made with, and its definition (a manifest without one: v1)."""
    name = st.manifest.get("protocol", "v1")
    return name, st.manifest.get("protocol_def") or {k: v for k, v in studies.PROTOCOLS[name].items() if k != "scale"}


def band_kappa_split(st, name: str) -> tuple[float, float]:
    """Mean kappa of the last profile's layers inside the final band and outside it (nan without them)."""
    prof = st.last_profile(name)
    if not prof or "kappa" not in prof:
        return nan, nan
    y_wall = st.value(name, "shear", "y_wall")
    lo, hi = st.value(name, "shear", "band_y_lo"), st.value(name, "shear", "band_y_hi")
    if not (y_wall > 0 and lo == lo):
        return nan, nan
    # The generated samples' bottom wall is at y = 0 (src/sample.cpp): heights are the band's y.
    y = np.asarray(prof["y_over_ywall"], float) * y_wall
    k = np.asarray(prof["kappa"], float)
    inside = (y >= lo) & (y <= hi) & np.isfinite(k)
    outside = ~((y >= lo) & (y <= hi)) & np.isfinite(k)
    return (float(k[inside].mean()) if inside.any() else nan, float(k[outside].mean()) if outside.any() else nan)


def section_departures(st, R: Ref, L: list) -> None:
    """Where this study differs from the paper, and why: the protocol's departures, the scale, and the
    largest disagreement measured (the band), with what the runs say of its cause."""
    name, Q = _protocol(st)
    P = st.manifest["params"]
    L += ["", "## Where we differ from the paper and why", ""]
    L.append(f"- protocol `{name}` (scripts/studies/studies.py, PROTOCOLS); its departures from the paper's "
             "(Sec. III):")
    for d in Q.get("departures", []):
        L.append(f"  - {d}")
    if P["n"] != R.value("construction_n_disks"):
        L.append(f"- {P['n']} disks instead of the paper's {R.value('construction_n_disks')}: a scale-down (the "
                 "sample is thinner, so a band fills it sooner).")
    agg = [n for n in st.names("samples", kind="aggregate") if st.done(n)]
    timed = [n for n in agg if not (st.stage(n, "aggregate") or {}).get("criterion_met")]
    if timed:
        L.append("- aggregation stopped by max_time before its criterion in " + ", ".join(
            f"{n} (kinetic energy {f(st.value(n, 'aggregate', 'kinetic_energy_ratio'))} of its start, ke_ratio "
            f"{f(st.value(n, 'aggregate', 'ke_ratio'))})" for n in timed) + ".")
    cem = [n for n in st.names("steady", material="cem") if st.done(n)]
    if cem:
        H = [(plots._sig(st, n), st.value(n, "shear", "band_thickness_d")) for n in cem]
        split = [(plots._sig(st, n), *band_kappa_split(st, n)) for n in cem]
        L.append(f"- the largest disagreement: the shear band is {f(min(h for _, h in H))}-{f(max(h for _, h in H))} "
                 f"<d> thick (paper: ~{R.value('band_thickness_min')} <d> as sigma* -> 0), and the damage is diffuse: "
                 "kappa of the layers inside / outside the final band " +
                 ", ".join(f"{f(a, 2)} / {f(b, 2)} at sigma* {s:g}" for s, a, b in split) +
                 ". Whether the width is the model's or the numerics' (the solve's tolerance, the time step) is not "
                 "measured here: the runs at a tighter tolerance and a smaller dt wait for a faster solver.")
    stuck = []
    for n in cem + [n for n in st.names("steady_rupture") if st.done(n)]:
        b = plots.breaks_of(st, n, "shear")
        if b is not None and sum(b) > 0:
            stuck.append((n, st.meta(n).get("rupture", "?"), b[plots.CAUSES.index("stuck")] / sum(b), sum(b)))
    if stuck:
        L.append("- bonds that left Omega below every threshold (\"stuck\": carried out by the creep the solve's "
                 "tolerance leaves, not by the contact law) among each cemented shear's ruptures: " +
                 ", ".join(f"{n} ({r}): {f(100 * s, 2)} % of {f(t, 6)}" for n, r, s, t in stuck) + ".")
    else:
        L.append("- ruptures by cause (which would tell the solve's creep from the contact law's thresholds) are not "
                 "in these runs' summaries: cemcd counts them since they were made.")


def fabric_verdict(st, R: Ref, L: list) -> None:
    """Fig. 8's insets: the densified samples' contact orientations almost isotropic."""
    names = [n for n in st.names("samples", material="cem", kind="densify") if st.done(n)]
    a = {}
    for n in names:
        fab = plots.fabric_of(st, n, "densify")
        a[plots._sig(st, n)] = fab["all"]["anisotropy"]["value"] if fab else nan
    if not a:
        return
    ok, where = holds_at_each(a, lambda x: x < R.tol("densification_isotropic_contacts"))
    missing = all(v != v for v in a.values())
    judge(L, R, "densification_isotropic_contacts", ok,
          "the densified samples' contact orientations are almost isotropic: " +
          ("not recorded in these runs' summaries (cemcd records the fabric since they were made)." if missing else
           "anisotropy " + ", ".join(f"{f(v, 2)} at sigma* {s:g}" for s, v in a.items()) + f"{where} "
           "(figures/fabric.png)."))


def section_breakage(st, R: Ref, L: list) -> None:
    L += ["", "## Bond ruptures by cause (not in the paper's part I)", ""]
    h, rows = plots.data_breakage(st)
    if not rows:
        L.append("- no steady shear here records its ruptures by cause (their summaries were made before cemcd "
                 "counted them); a run made now does: summary.json `bond_breaks` per stage, `bond_breaks_in_band` "
                 "and `bond_breaks_outside_band` for a shear, profile.csv `broken_*` per layer.")
        return
    L.append("![breakage_by_cause](figures/breakage_by_cause.png)  (data: `figures/breakage_by_cause.csv`)")
    L.append("")
    L.append("- each bond that left Omega is classified by what it did in that step, its impulses against its "
             "thresholds: tension (open at f_a), sliding (at the Coulomb bound), rolling (at the rolling bound), "
             "mixed (sliding and rolling), stuck (below every threshold: the solve's creep, or both sides driven); "
             "placed in the layer of its contact point's height at the rupture.")
    L.append("")
    L.append("| run | rupture measure | where | " + " | ".join(plots.CAUSES) + " | total |")
    L.append("|---|---|---|" + "---|" * (len(plots.CAUSES) + 1))
    for r in rows:
        if r[2] == "layer":
            continue
        L.append(f"| {r[0]} | {st.meta(r[0]).get('rupture', 'n/a')} | {r[2].removeprefix('stage:')} | " +
                 " | ".join(f"{int(x)}" for x in r[4:]) + f" | {int(sum(r[4:]))} |")


def section_fabric(st, R: Ref, L: list) -> None:
    L += ["", "## Contact fabric (Fig. 8's insets)", ""]
    h, rows = plots.data_fabric(st)
    if not rows:
        L.append("- no run here records its contact fabric (their summaries were made before cemcd recorded it); "
                 "a run made now does: summary.json `fabric` at the end of every protocol stage, `fabric_start` at "
                 "a shear's start.")
        return
    L.append("![fabric](figures/fabric.png)  (data: `figures/fabric.csv`)")
    L.append("")
    L.append(f"- paper: {R.quote('densification_isotropic_contacts')}.")
    seen = {}
    for r in rows:
        seen.setdefault((r[0], r[2], r[3]), (r[6], r[7], 0))
        a, d, n = seen[(r[0], r[2], r[3])]
        seen[(r[0], r[2], r[3])] = (a, d, n + r[5])
    L.append("- second-order anisotropy a and major direction of the contact orientations (bonded; unbonded): " +
             "; ".join(f"{run} {when}: " + ", ".join(
                 f"{part} a = {f(seen[(run, when, part)][0], 2)} at {f(seen[(run, when, part)][1], 3)} deg "
                 f"({int(seen[(run, when, part)][2])} contacts)" for part in ("bonded", "unbonded")
                 if (run, when, part) in seen)
                 for run, when in dict.fromkeys((k[0], k[1]) for k in seen)) + ".")
