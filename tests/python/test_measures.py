"""scripts/studies/measures.py on cases with known answers, the report's use
of the file's tolerances, Fig. 12's arrows, and the ruptures-by-cause and
fabric figures from summaries that record them; and cemcd's yield point
against measures.yield_point on the same rows. Fast (< 10 s)."""
import json
import math
import shutil
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts" / "studies"))
sys.path.insert(0, str(ROOT / "tests" / "python"))

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import measures  # noqa: E402
import plots  # noqa: E402
import report  # noqa: E402
import verdicts  # noqa: E402
from results_io import Study  # noqa: E402
from test_studies import CEMCD, TINY_SOURCE, _fake_study, _verdict, cemcd, needs_cemcd  # noqa: E402


def test_first_peak_is_the_rigid_one_not_a_later_maximum():
    # A rise to 0.06 by eps_q 1e-4, softening, then a late maximum 0.08 (a collapsing sample's).
    eq = [0.0, 2e-5, 5e-5, 1e-4, 3e-4, 1e-3, 6e-3, 0.05, 0.19, 0.2]
    q = [0.0, 0.04, 0.059, 0.06, 0.05, 0.03, 0.02, 0.03, 0.08, 0.07]
    assert measures.first_peak(eq, q) == 3
    y = measures.yield_point(eq, [-0.1 * e for e in eq], [0.1] * len(eq), q)
    assert (y["q_star"], y["eps_q"], y["softens"]) == (0.06, 1e-4, True)
    assert y["d_eps_q"] == pytest.approx(6e-3 - 1e-4) and y["dilatancy_angle"] == pytest.approx(
        math.degrees(math.asin(0.1)))
    # A blip on the rise is exceeded within the window; a monotonic rise peaks at its last row.
    assert measures.first_peak([0, 2e-5, 3e-5, 8e-5, 2e-3], [0, 0.05, 0.049, 0.061, 0.04]) == 3
    assert measures.first_peak([0, 1e-3, 2e-3], [0.0, 0.01, 0.02]) == 2


def test_normality_deviation_of_known_vectors():
    # A flat yield surface q* = 0.1 (normal straight up): a vertical vector deviates 0 deg, one at 45 deg to
    # the left (dilatant) 45 deg, a horizontal one 90 deg.
    p = [0.0, 0.1, 0.2]
    dev = measures.normality_deviation(p, [0.1, 0.1, 0.1], [0.0, -1.0, 1.0], [1.0, 1.0, 0.0])
    assert dev == pytest.approx([0.0, 45.0, 90.0])
    # On a line q* = p* (normal (-1, 1)), the vector (-1, 1) is normal.
    assert measures.normality_deviation([0.0, 1.0, 2.0], [0.0, 1.0, 2.0], [-1.0] * 3, [1.0] * 3) == pytest.approx(
        [0.0] * 3, abs=1e-4)


def test_curvature_span_slope_sign_change_half_life():
    p = np.linspace(0, 0.2, 6)
    assert measures.curvature_ratio(p, 0.1 + 0.3 * p) == 1.0            # a straight line: not curved
    assert measures.curvature_ratio(p, 0.1 + 2 * p - 8 * p ** 2) < 1e-20   # a parabola: exactly curved
    assert math.isnan(measures.curvature_ratio(p[:3], p[:3] ** 2))         # 3 points prove nothing
    assert measures.covered_share([0.323, 0.568], 0.213, 0.775) == pytest.approx(0.245 / 0.562)
    assert measures.covered_share([0.1, 0.9], 0.213, 0.775) == 1.0
    g = np.linspace(0, 2.5, 501)
    assert measures.slope_over_tail(g, 1 - 0.02 * g, 0.2) == pytest.approx(-0.02)
    assert measures.sign_change([0.0, 0.02, 0.04], [-1.0, 1.0, 2.0]) == pytest.approx(0.01)
    assert math.isnan(measures.sign_change([0.0, 0.1], [1.0, 2.0]))
    assert measures.half_life([0, 1, 2], [1.0, 0.6, 0.2]) == pytest.approx(1.25)
    assert measures.half_life([0, 1], [1.0, 0.9]) == math.inf
    assert measures.window_means([0.0, 0.05, 0.1, 0.15], [1, 3, 5, 7], 0.1) == [2.0, 6.0]
    # Rows every step resolve a peak at 1e-4; rows every 0.005 of gamma do not.
    assert measures.rows_resolve_start(np.arange(1, 300) * 3e-5, np.arange(1, 300) * 3e-5)
    assert not measures.rows_resolve_start(np.arange(1, 10) * 0.005, np.arange(1, 10) * 0.005)


def test_verdicts_take_their_tolerance_from_the_reference_file(tmp_path):
    # The same numbers, judged with a tolerance changed in (a copy of) paper_values.json, turn the verdict.
    R = verdicts.Ref()
    assert R.tol("steady_approaches_cohesionless_envelope") == 0.1 and R.relative("steady_approaches_cohesionless_envelope")
    assert R.within("steady_approaches_cohesionless_envelope", 0.54, 0.5)
    assert not R.within("steady_approaches_cohesionless_envelope", 0.56, 0.5)
    text = R.criterion("band_void_ratio_steady_common")
    assert "`band_void_ratio_steady_common`" in text and "tolerance 0.02" in text
    assert R.tol("band_thickness_min") == 5.0  # no verdict tolerance: the entry's own
    # No verdict is looser than its entry's check: the file's numbers, read here, are the check's.
    d = json.loads((ROOT / "reference" / "paper_values.json").read_text())
    for e in d:
        if e["id"] == "steady_approaches_cohesionless_envelope":
            e["verdict"]["tolerance"] = 0.2
    path = tmp_path / "paper_values.json"
    path.write_text(json.dumps(d))
    assert verdicts.Ref(path).within("steady_approaches_cohesionless_envelope", 0.56, 0.5)


def _with_data(st_dir: Path):
    """A fake small study whose steady shears and densified samples record ruptures by cause and fabrics."""
    _fake_study(st_dir)
    def q(v):
        return {"value": v, "unit": "dimensionless"}

    def breaks(t, s, r, m, k):
        return {"tension": q(t), "sliding": q(s), "rolling": q(r), "mixed": q(m), "stuck": q(k),
                "total": q(t + s + r + m + k)}

    def fab(counts_b, counts_u, a):
        part = lambda c: {"n": q(sum(c)), "counts": q(c), "anisotropy": q(a), "direction": {"value": 90.0,  # noqa: E731
                                                                                             "unit": "degrees"}}
        return {"sectors": q(len(counts_b)), "sector_width": {"value": 180.0 / len(counts_b), "unit": "degrees"},
                "bonded": part(counts_b), "unbonded": part(counts_u), "all": part([a + b for a, b in zip(counts_b,
                                                                                                         counts_u)])}
    for n in ("steady_cem_s0.02", "steady_cem_s0.08", "steady_cem_s0.15", "steady_cem_s0.3"):
        path = st_dir / "runs" / n / "summary.json"
        s = json.loads(path.read_text())
        s["stages"][0]["bond_breaks"] = breaks(1, 0, 0, 0, 0)
        s["stages"][1]["bond_breaks"] = breaks(5, 20, 3, 2, 10)
        s["stages"][1]["bond_breaks_in_band"] = breaks(4, 15, 3, 2, 6)
        s["stages"][1]["bond_breaks_outside_band"] = breaks(1, 5, 0, 0, 4)
        s["stages"][1]["fabric_start"] = fab([3, 2, 3], [0, 1, 0], 0.05)
        s["stages"][1]["fabric"] = fab([1, 1, 1], [2, 3, 2], 0.08)
        path.write_text(json.dumps(s))
    for n in ("dens_cem_s0.01", "dens_cem_s0.03", "dens_cem_s0.1", "dens_cem_s0.3", "dens_cem_s1"):
        path = st_dir / "runs" / n / "summary.json"
        s = json.loads(path.read_text())
        s["stages"][0]["fabric"] = fab([4, 4, 4], [1, 1, 1], 0.3 if n.endswith("s1") else 0.02)
        path.write_text(json.dumps(s))


def test_breakage_and_fabric_sections_and_figures(tmp_path):
    _with_data(tmp_path)
    figdir = plots.make_all(tmp_path)
    rows = (figdir / "breakage_by_cause.csv").read_text().splitlines()
    assert rows[0] == "run,sigma_star,where,y_over_ywall,tension,sliding,rolling,mixed,stuck"
    assert "steady_cem_s0.02,0.02,band,,4.0,15.0,3.0,2.0,6.0" in rows
    assert (figdir / "breakage_by_cause.png").stat().st_size > 1000
    assert (figdir / "fabric.png").stat().st_size > 1000
    fab = (figdir / "fabric.csv").read_text().splitlines()
    assert fab[0] == "run,sigma_star,when,set,sector_lo_deg,count,anisotropy,direction_deg"
    assert any(r.startswith("dens_cem_s0.01,0.01,densified,bonded,60.0,4,") for r in fab)
    text = report.write_report(tmp_path).read_text()
    sec = text.split("## Bond ruptures by cause")[1].split("\n## ")[0]
    assert "| steady_cem_s0.02 | plastic | shear | 5 | 20 | 3 | 2 | 10 | 40 |" in sec
    assert "| steady_cem_s0.02 | plastic | band | 4 | 15 | 3 | 2 | 6 | 30 |" in sec
    # The share of ruptures below every threshold (the solve's creep) at the top: 10 of 40.
    assert "steady_cem_s0.02 (plastic): 25 % of 40" in text
    # Fig. 8's isotropy, with the file's 0.1: not at sigma* 1 (a = 0.3).
    assert _verdict(text, "the densified samples' contact orientations are almost isotropic") == "**does not agree**"
    assert "0.3 at sigma* 1; not at 1" in text


def test_fig12_draws_its_plastic_strain_vectors_visibly(tmp_path):
    # Each arrow spans ARROW_FRACTION of the view, whatever the range of the stress paths: on screen, tens of
    # pixels (the old fixed 0.15 q* drew them a few pixels long at the paper's scale).
    _fake_study(tmp_path)
    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    arrows = plots.draw_yield_surface(Study(tmp_path), ax)
    assert len(arrows) == 6  # the small study's six yield tests
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    for a in arrows:
        box = a.arrow_patch.get_window_extent(r)
        assert math.hypot(box.width, box.height) > 25, box
    plt.close(fig)


def test_span_verdict_of_fig8_turns_with_the_range(tmp_path):
    _fake_study(tmp_path)
    text = report.write_report(tmp_path).read_text()
    assert _verdict(text, "the densified void ratios span the paper's range") == "**does not agree**"
    e = {0.01: 0.78, 0.03: 0.6, 0.1: 0.45, 0.3: 0.3, 1.0: 0.215}
    for s, v in e.items():
        path = tmp_path / "runs" / f"dens_cem_s{s:g}" / "summary.json"
        d = json.loads(path.read_text())
        d["stages"][0]["void_ratio"]["value"] = v
        path.write_text(json.dumps(d))
    text = report.write_report(tmp_path).read_text()
    assert _verdict(text, "the densified void ratios span the paper's range") == "**agrees**"
    assert "here 0.215-0.78, 99.6 % of it" in text  # 0.213-0.215 uncovered, within the tolerance 0.01


def test_k0_curvature_is_judged_on_the_compression_branch(tmp_path):
    # The K0 points under tension do not count: a straight compression branch is not curved, whatever the
    # tension points add.
    _fake_study(tmp_path)
    text = report.write_report(tmp_path).read_text()
    assert _verdict(text, "below p* = 0.2 the compression branch") == "**does not agree**"  # the fake: a line
    assert "(4 points)" in text  # sigma* 0, 0.02, 0.05, 0.1 (p* = sigma* + 0.01 in the fake) of the eight
    # A curved compression branch agrees, whatever its tension points.
    for s in (0.0, 0.02, 0.05, 0.1, -0.04, -0.08):
        path = tmp_path / "runs" / f"k0_cem_s{'m' if s < 0 else ''}{abs(s):g}" / "summary.json"
        d = json.loads(path.read_text())
        d["stages"][0]["q_star"]["value"] = 0.02 + 0.6 * s - 3 * s * s if s >= 0 else 0.5
        path.write_text(json.dumps(d))
    text = report.write_report(tmp_path).read_text()
    assert _verdict(text, "below p* = 0.2 the compression branch") == "**agrees**"


@needs_cemcd
def test_cemcd_yield_point_is_measures_first_peak(tmp_path):
    # A yield test run by cemcd: its summary's yield point is what measures.yield_point finds on its rows.
    import studies
    studies.write_cases(studies.build_runs("small"), tmp_path, "small")
    (tmp_path / "src.toml").write_text(TINY_SOURCE)
    r = cemcd("run", tmp_path / "src.toml", "--out", tmp_path / "runs" / "dens_cem_s0.01")
    assert r.returncode == 0, r.stderr
    out = tmp_path / "runs" / "yield_s0.05"
    r = cemcd("run", tmp_path / "cases" / "yield_s0.05.toml", "--out", out, "--set", "stage.1.gamma_max=0.02",
              "--set", "solver.max_iter=200")
    assert r.returncode == 0, r.stderr
    st = Study(tmp_path)
    s = st.series("yield_s0.05", "shear")
    y = measures.yield_point(s["eps_q"], s["eps_p"], s["p_star"], s["q_star"])
    for key in ("q_star", "p_star", "eps_q", "d_eps_p", "d_eps_q", "dilatancy_angle"):
        summary_key = "peak_" + key if key in ("q_star", "p_star", "eps_q") else key
        assert y[key] == st.value("yield_s0.05", "shear", summary_key), key
    assert st.value("yield_s0.05", "shear", "max_q_star") >= y["q_star"]
