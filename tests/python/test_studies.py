"""scripts/studies: the generated cases are valid TOML that `cemcd run`
accepts (a few steps of some of them, the `from` ones on a tiny finished
source run), the plots and the report run on a tiny synthetic study, and the
band/yield fields are read from a real summary.json. Fast (< 30 s)."""
import json
import math
import re
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts" / "studies"))

import studies  # noqa: E402
import plots  # noqa: E402
import report  # noqa: E402
from results_io import Study  # noqa: E402

CEMCD = ROOT / "build" / "standalone" / "cemcd"
needs_cemcd = pytest.mark.skipif(not CEMCD.exists(), reason="cemcd not built (scripts/setup.sh)")

TINY_SOURCE = (ROOT / "tests" / "cli" / "cases" / "tiny_sample.toml").read_text()


def cemcd(*args, cwd=None):
    return subprocess.run([str(CEMCD), *map(str, args)], capture_output=True, text=True, cwd=cwd, timeout=60)


@pytest.mark.parametrize("protocol", sorted(studies.PROTOCOLS))
@pytest.mark.parametrize("scale", sorted(studies.SCALES))
def test_cases_are_valid_toml_with_known_structure(scale, protocol, tmp_path):
    runs = studies.build_runs(scale, protocol)
    Q = studies.PROTOCOLS[protocol]
    names = [r.name for r in runs]
    assert len(names) == len(set(names))
    studies.write_cases(runs, tmp_path, scale, protocol)
    by = {r.name: r for r in runs}
    for r in runs:
        case = tomllib.loads((tmp_path / "cases" / f"{r.name}.toml").read_text())
        assert case["stage"], r.name
        for d in r.deps:  # dependencies exist and come from `from`
            assert d in by
            assert case["sample"] == {"from": f"../runs/{d}"}
        if r.meta.get("material") == "coh":
            for t in ("construction", "initial", "residual"):
                assert case[t] == {"h": 0.0, "sigma_a": 0.0, "mu_r": 0.0}
        # The rupture measure: the protocol's for the cemented steady shears and their convergence study (v1:
        # plastic, converged in dt and tol, results/conv-long/; the paper's: displacement, no key), its variant
        # beside them, the paper's (no key) for every other run.
        if r.study == "conv" or (r.study == "steady" and r.meta.get("material") == "cem"):
            rupture = Q["steady_rupture"]
        elif r.study == "steady_rupture":
            rupture = Q["variant_rupture"]
        else:
            rupture = "displacement"
        assert case.get("contact", {}).get("rupture", "displacement") == rupture, r.name
        if r.study == "steady_rupture":  # the other measure beside a steady shear: the same case otherwise
            same = tomllib.loads((tmp_path / "cases" / f"{r.name.rsplit('_', 1)[0]}.toml").read_text())
            same.pop("contact", None)
            case.pop("contact", None)
            assert case == same and r.meta["rupture"] == rupture, r.name
        if r.study in ("steady", "steady_rupture"):
            assert case["output"].get("every_step_to_gamma", 0.0) == Q["steady_every_step_to_gamma"], r.name
    # Dependency order: every source is scheduled before (sorted by priority) or is a sample run.
    man = json.loads((tmp_path / "study.json").read_text())
    assert {r["name"] for r in man["runs"]} == set(names) and man["protocol"] == protocol
    assert studies.select(runs, ["steady"]) and all(
        r.study in ("steady", "steady_rupture", "samples") for r in studies.select(runs, ["steady"]))
    assert (scale == "paper" or protocol == "paper") == any(r.study == "steady_rupture" for r in runs)


@pytest.mark.parametrize("scale,out", [("paper", "results/paper-study"), ("small", "results/small")])
def test_protocol_v1_is_what_the_committed_studies_ran(scale, out, tmp_path):
    # Protocol v1 writes, byte for byte, the case files of the committed studies: their runs stay of their
    # cases (not stale), so the report is regenerated from them.
    studies.write_cases(studies.build_runs(scale, "v1"), tmp_path, scale, "v1")
    committed = {p.name: p.read_text() for p in (ROOT / out / "cases").glob("*.toml")}
    made = {p.name: p.read_text() for p in (tmp_path / "cases").glob("*.toml")}
    assert committed and made == committed


def test_the_paper_protocol_departs_from_v1_where_it_says(tmp_path):
    # The paper's protocol (Sec. III): each densified sample from the finished aggregate, the aggregation to
    # its own criterion, the displacement rule in every cemented steady shear with plastic beside it at every
    # sigma*, steady shears to gamma 4 at the paper's scale with a row every step to gamma 0.01.
    runs = {r.name: r for r in studies.build_runs("paper", "paper")}
    P = studies.params("paper", "paper")
    assert P["steady_gamma_max"] == 4.0 and studies.params("paper", "v1")["steady_gamma_max"] == 2.5
    for mat in ("cem", "coh"):
        dens = [r for r in runs.values() if r.name.startswith(f"dens_{mat}_")]
        assert len(dens) == len(P["densify_sigma"]) and all(r.deps == [f"agg_{mat}"] for r in dens)
        agg = runs[f"agg_{mat}"].case["stage"][0]
        assert agg["kind"] == "aggregate" and agg["ke_ratio"] == 1e-3 and agg["max_time"] >= 10 * 200.0
    for s in P["steady_sigma"]:
        main, variant = runs[f"steady_cem_s{studies.fmt_sigma(s)}"], runs[f"steady_cem_s{studies.fmt_sigma(s)}_plastic"]
        assert "contact" not in main.case and variant.case["contact"] == {"rupture": "plastic"}
        for r in (main, variant):
            assert r.case["stage"][1]["gamma_max"] == 4.0 and r.case["output"]["every_step_to_gamma"] == 0.01
    v1 = {r.name: r for r in studies.build_runs("paper", "v1")}
    assert v1["dens_cem_s0.03"].deps == ["dens_cem_s0.01"] and v1["steady_cem_s0.02"].case["contact"] == {
        "rupture": "plastic"}
    # The convergence samples and yield tests are the same cases in both protocols.
    for n in ("conv_sample_seed1", "convy_seed1_sf0.0005_tol1e-05"):
        assert studies.to_toml(v1[n].case) == studies.to_toml(runs[n].case), n


@needs_cemcd
def test_cemcd_accepts_generated_cases(tmp_path):
    runs = {r.name: r for r in studies.build_runs("small")}
    studies.write_cases(list(runs.values()), tmp_path, "small")
    # A sample case: a few steps, on fewer disks.
    r = cemcd("run", tmp_path / "cases" / "agg_coh.toml", "--out", tmp_path / "runs" / "agg_coh",
              "--set", "sample.n=36", "--stop-after-steps", "50")
    assert r.returncode == 0, r.stderr
    # The tiny finished source as "dens_cem_s0.01", then a generated test case from it, to the end.
    (tmp_path / "src.toml").write_text(TINY_SOURCE)
    r = cemcd("run", tmp_path / "src.toml", "--out", tmp_path / "runs" / "dens_cem_s0.01")
    assert r.returncode == 0, r.stderr
    out = tmp_path / "runs" / "yield_s0.05"
    r = cemcd("run", tmp_path / "cases" / "yield_s0.05.toml", "--out", out, "--set", "stage.1.gamma_max=0.02",
              "--set", "solver.max_iter=200")
    assert r.returncode == 0, r.stderr
    # The band / yield fields as the plots read them.
    st = Study(tmp_path)
    summ = json.loads((out / "summary.json").read_text())
    shear = [s for s in summ["stages"] if s["kind"] == "shear"][0]
    for key in ("peak_q_star", "peak_p_star", "d_eps_p", "d_eps_q", "band_thickness_d", "band_void_ratio",
                "steady_ratio", "inertia_number"):
        v = st.value("yield_s0.05", "shear", key)
        assert v == shear[key]["value"] or (math.isnan(v) and shear[key]["value"] is None), key
    h, rows = plots.data_fig12(st)
    assert rows and rows[0][0] == "yield_s0.05" and rows[0][6] == shear["peak_q_star"]["value"]
    assert st.series("yield_s0.05", "shear")["gamma"].size > 0
    # A damaged source: exit 2 naming sample.from.
    (tmp_path / "runs" / "dens_cem_s0.01" / "checkpoint.bin").write_bytes(b"garbage")
    r = cemcd("run", tmp_path / "cases" / "yield_s0.1.toml", "--out", tmp_path / "runs" / "yield_s0.1")
    assert r.returncode == 2 and "sample.from" in r.stderr


@needs_cemcd
@pytest.mark.parametrize("scale", sorted(studies.SCALES))
def test_cemcd_parses_every_generated_case(scale, tmp_path):
    """Every case a study writes passes cemcd's key checks as it is (no --set): a bound tightened in the
    parser must not reject a study's run days into it. cemcd checks every key before it reads sample.from,
    so a case started without its source must fail on sample.from alone; a sample case runs one step."""
    runs = studies.build_runs(scale)
    studies.write_cases(runs, tmp_path, scale)
    for r in runs:
        case = tmp_path / "cases" / f"{r.name}.toml"
        out = tmp_path / "out" / r.name
        if r.deps:
            p = cemcd("run", case, "--out", out)
            lines = p.stderr.strip().splitlines()
            assert p.returncode == 2 and len(lines) == 1 and lines[0].startswith("cemcd: error: sample.from: "), \
                (r.name, p.stderr)
            assert not out.exists(), r.name  # nothing half-written
        else:
            p = cemcd("run", case, "--out", out, "--stop-after-steps", "1")
            assert p.returncode == 0, (r.name, p.stderr)


def _fake_study(out: Path, scale: str = "small", protocol: str = "v1"):
    """A synthetic study: every run of the scale 'finished' with made-up numbers (protocol v1: the
    committed studies')."""
    runs = studies.build_runs(scale, protocol)
    studies.write_cases(runs, out, scale, protocol)
    header = ("step,time,stage,gamma,p_star,q_star,eps_p,eps_q,void_ratio,y_wall,kappa,band_void_ratio,band_kappa,"
              "band_thickness_d,inertia_number")
    timings = {}
    for i, r in enumerate(runs):
        d = out / "runs" / r.name
        d.mkdir(parents=True)
        s = r.meta.get("sigma_star", 0.01) or 0.0
        dens = r.meta.get("densify_sigma", s)
        e = 0.6 - 0.1 * math.log10(max(dens, 1e-3) / 0.01) - (0.05 if r.meta.get("material") == "coh" else 0)
        def v(x):
            return {"value": x, "unit": "dimensionless"}
        stages = []
        if r.study == "samples" or r.study == "conv_sample":
            stages.append({"kind": r.meta.get("kind", "densify"), "void_ratio": v(e), "p_star": v(s),
                           "timed_out": False})
        else:
            stages.append({"kind": "confine", "void_ratio": v(e), "p_star": v(s + 0.01), "q_star": v(0.3 * s),
                           "eps_p": v(0.001), "y_wall": v(0.25), "timed_out": False})
            if r.study != "k0":
                stages.append({"kind": "shear", "void_ratio": v(e + 0.01), "peak_q_star": v(0.1 + s),
                               "peak_p_star": v(s + 0.01), "peak_eps_q": v(0.01), "d_eps_p": v(0.001 - 0.01 * s),
                               "d_eps_q": v(0.01), "dilatancy_angle": v(5.0), "steady_ratio": v(0.5),
                               "steady_q_star": v(0.5 * s + 0.01), "steady_p_star": v(s + 0.01),
                               "band_thickness_d": v(8 + 30 * s), "band_void_ratio": v(0.3),
                               "band_kappa": v(0.02), "inertia_number": v(5e-4), "y_wall": v(0.25),
                               "layer_height": v(0.01)})
        (d / "summary.json").write_text(json.dumps({"stages": stages}))
        lines = [header]
        for k in range(20):
            g = 0.05 * k
            lines.append(f"{k},{k},{stages[-1]['kind']},{g},{s + 0.01},{0.1 * math.sin(g) + s},{-0.01 * g},{g},"
                         f"{e},{0.25 + 0.001 * g},0.5,{0.3 + 0.01 * g},{max(0, 0.5 - g)},{10},{5e-4}")
        (d / "series.csv").write_text("\n".join(lines) + "\n")
        prof = ["stage,gamma,layer,y_lo,y_hi,y_over_ywall,x_over_xwall,void_ratio,kappa,n_disks,n_contacts,n_bonded"]
        for layer in range(10):
            y = (layer + 0.5) / 10
            prof.append(f"1,1.0,{layer},0,0,{y},{min(1, max(0, (y - 0.4) * 5))},0.3,0.1,10,10,1")
        (d / "profile.csv").write_text("\n".join(prof) + "\n")
        timings[r.name] = {"wall_s": 1.0 + i, "resumed": False}
    timings["_invocations"] = [{"started": "now", "wall_s": 99.0, "runs_done": len(runs), "jobs": 2, "failed": []}]
    (out / "timings.json").write_text(json.dumps(timings))


def test_plots_and_report_on_synthetic_study(tmp_path):
    _fake_study(tmp_path)
    figdir = plots.make_all(tmp_path)
    for name in ("fig08_void_ratio", "fig10_k0", "fig11_yield_tests", "fig12_yield_surface", "fig13_steady_state",
                 "fig14_stress_paths", "fig15_profiles", "fig16_band_thickness", "fig17_band_void_ratio",
                 "fig18_kappa", "fig19_compactness", "convergence", "convergence_yield"):
        assert (figdir / f"{name}.png").stat().st_size > 1000, name
        assert (figdir / f"{name}.csv").read_text().count("\n") >= 2, name
    text = report.write_report(tmp_path).read_text()
    for part in ("Fig. 8", "Fig. 10", "Fig. 12", "Fig. 16", "Fig. 19", "Convergence", "Wall time", "**agrees**"):
        assert part in text, part
    assert "section not written" not in text
    # Fields as read: the band thickness of the fake steady run at sigma* 0.02.
    st = Study(tmp_path)
    assert st.value("steady_cem_s0.02", "shear", "band_thickness_d") == pytest.approx(8.6)
    # q* just after the peak (the yield table's last column): the first row at or beyond that eps_q.
    assert report.q_at_eps_q(st, "yield_s0.02", 0.1) == pytest.approx(0.1 * math.sin(0.1) + 0.02)
    assert math.isnan(report.q_at_eps_q(st, "yield_s0.02", 5.0))
    assert f"q* at eps_q = {report.YIELD_ROBUST_EPS_Q:g}" in text
    for study, metrics in plots.CONV_STUDIES.items():
        h, rows = plots.data_convergence(st, study)
        table = plots.convergence_table(rows)
        C = studies.SCALES["small"][study]
        assert len(table) == len(C["settings"]) and all(t[2][0][2] == len(C["seeds"]) for t in table), study
        assert h[4:4 + len(metrics)] == metrics
    assert "the yield tests' dt" in text


def _steady_shape(out: Path, name: str, q_of_gamma, band_d: float, steady_q: float, band_kappa: float = 0.02,
                  dense: bool = False):
    """Rewrite a fake steady shear: q*(gamma) every 0.005 of gamma to 1 (dense: also every 5e-5 of gamma to
    0.01, as rows every step would be), its steady q* and band thickness; kappa in the band falls linearly
    from 1 to band_kappa."""
    d = out / "runs" / name
    lines = ["step,time,stage,gamma,p_star,q_star,eps_p,eps_q,void_ratio,y_wall,kappa,band_kappa"]
    gammas = [5e-5 * k for k in range(1, 200)] if dense else []
    gammas += [0.005 * k for k in range(2 if dense else 1, 201)]
    for k, g in enumerate(gammas):
        lines.append(f"{k},{k},shear,{g},0.05,{q_of_gamma(g)},0,{g},0.3,0.25,0.5,{1 - (1 - band_kappa) * g}")
    (d / "series.csv").write_text("\n".join(lines) + "\n")
    summ = json.loads((d / "summary.json").read_text())
    shear = summ["stages"][-1]
    shear["steady_q_star"]["value"] = steady_q
    shear["band_thickness_d"]["value"] = band_d
    shear["band_kappa"]["value"] = band_kappa
    (d / "summary.json").write_text(json.dumps(summ))


def _verdict(text: str, claim_start: str) -> str:
    """The verdict tag of the line whose claim starts with `claim_start` (a test failure if none)."""
    for line in text.splitlines():
        for tag in ("**agrees**", "**does not agree**", "**not decidable here**"):
            if line.startswith(f"- {tag}: {claim_start}"):
                return tag
    raise AssertionError(f"no verdict '{claim_start}' in the report")


def test_steady_initial_peak_is_judged_only_where_the_rows_resolve_it(tmp_path):
    # Fig. 13's initial peak is the first rigid peak (report.early_peak: measures.first_peak over gamma <=
    # report.STEADY_EARLY_GAMMA), not the largest q* of the shear; rows every 0.005 of gamma cannot show a peak
    # within ~1e-4 of eps_q, so with them the verdict is not decidable.
    _fake_study(tmp_path)
    rigid = lambda g: 0.03 if abs(g - 1e-4) < 1e-12 else (0.04 if abs(g - 0.8) < 1e-9 else 0.01)  # noqa: E731
    ramp_late = lambda g: 0.03 if abs(g - 0.6) < 1e-9 else min(0.02, 0.005 + 0.1 * g)  # noqa: E731
    for dense in (False, True):
        _steady_shape(tmp_path, "steady_cem_s0.02", rigid, 10.0, 0.01, dense=dense)
        _steady_shape(tmp_path, "steady_cem_s0.08", ramp_late, 22.0, 0.02, dense=dense)
        for n in ("steady_cem_s0.15", "steady_cem_s0.3"):
            _steady_shape(tmp_path, n, lambda g: 0.02, 24.0, 0.02, dense=dense)
        st = Study(tmp_path)
        assert report.resolves_start(st, "steady_cem_s0.02") == dense
        text = report.write_report(tmp_path).read_text()
        if not dense:
            assert _verdict(text, "an initial peak above the residual strength") == "**not decidable here**"
            assert "come every ~0.005 of gamma and miss a peak" in text
            continue
        q, g, _ = report.early_peak(st, "steady_cem_s0.02")
        assert (q, g) == (0.03, pytest.approx(1e-4))
        # At 0.08 the largest q* (0.03 at gamma 0.6) is 1.5 x the steady q*, but there is no initial peak.
        assert report.early_peak(st, "steady_cem_s0.08")[0] == pytest.approx(0.01)
        assert ("**does not agree**: an initial peak above the residual strength (ratio to the steady q* > 1 + 0.1) "
                "at sigma* 0.02, 0.08, 0.15; not at 0.08, 0.15.") in text
        assert "sigma* 0.02: 3 (q* 0.03 at gamma 0.0001)" in text
        assert _verdict(text, "no initial peak above") == "**agrees**"
        assert "[criterion (`steady_peak_then_residual_undamaged`): " in text and "tolerance 0.1 (relative)" in text


def test_localization_and_kappa_verdicts_name_where_they_fail(tmp_path):
    # Fig. 15's localization is H against the sample's height (25 <d> in the fake study), against the file's
    # 0.75; Fig. 18: kappa in the band below the file's 0.05 at the end, and its half-life shorter at higher
    # sigma*.
    _fake_study(tmp_path)
    flat = lambda g: 0.02  # noqa: E731
    _steady_shape(tmp_path, "steady_cem_s0.02", flat, 10.0, 0.02, 0.4)   # localized: 0.4 of the height
    _steady_shape(tmp_path, "steady_cem_s0.08", flat, 22.0, 0.02, 0.3)   # 0.88: homogeneous
    _steady_shape(tmp_path, "steady_cem_s0.15", flat, 24.0, 0.02, 0.2)
    _steady_shape(tmp_path, "steady_cem_s0.3", flat, 24.0, 0.02, 0.04)
    assert report.sample_height_d(Study(tmp_path), "steady_cem_s0.02") == pytest.approx(25.0)
    text = report.write_report(tmp_path).read_text()
    assert "**does not agree**: localized at sigma* = 0.02 (H / height 0.4), 0.08 (H / height 0.88); not at 0.08." in text
    assert "**agrees**: homogeneous at sigma* = 0.15 (H / height 0.96), 0.3 (H / height 0.96)." in text
    # kappa halves (from ~1) at gamma ~1 / (2 (1 - k_end)): faster at higher sigma*.
    assert _verdict(text, "kappa decays faster at higher sigma*") == "**agrees**"
    assert "0.836 at 0.02, 0.717 at 0.08, 0.627 at 0.15, 0.523 at 0.3" in text  # from the first row, gamma 0.005
    assert "**does not agree**: kappa in the band vanishes at the end; not at 0.02, 0.08, 0.15." in text
    _steady_shape(tmp_path, "steady_cem_s0.08", flat, 12.0, 0.02, 0.45)
    text = report.write_report(tmp_path).read_text()
    assert "**agrees**: localized at sigma* = 0.02 (H / height 0.4), 0.08 (H / height 0.48)." in text
    assert _verdict(text, "kappa decays faster at higher sigma*") == "**does not agree**"


def test_steady_verdicts_against_the_cohesionless_name_where_they_fail(tmp_path):
    # Figs. 14 and 17 compare each cemented steady shear with the cohesionless one (0.5 and 0.3 in the fake
    # study) with the file's tolerances (10 % relative, 0.02); a failing verdict names the sigma* where it fails.
    _fake_study(tmp_path)
    text = report.write_report(tmp_path).read_text()
    assert "**agrees**: the steady q*/p* (0.5, 0.5, 0.5, 0.5) is close to the cohesionless 0.5." in text
    assert "**agrees**: equal to the cohesionless steady-state value." in text
    d = tmp_path / "runs" / "steady_cem_s0.02"
    summ = json.loads((d / "summary.json").read_text())
    summ["stages"][-1]["steady_ratio"]["value"] = 0.56     # 12 % above 0.5
    summ["stages"][-1]["band_void_ratio"]["value"] = 0.325  # 0.025 above 0.3
    (d / "summary.json").write_text(json.dumps(summ))
    text = report.write_report(tmp_path).read_text()
    assert "**does not agree**: the steady q*/p* (0.56, 0.5, 0.5, 0.5) is close to the cohesionless 0.5; not at 0.02." in text
    assert "**does not agree**: equal to the cohesionless steady-state value; not at 0.02." in text


def _two_profiles(out: Path, name: str, lo0: float, hi0: float, lo1: float, hi1: float):
    """Profiles at gamma 1 and 2 of a fake steady shear (y_wall 0.25, <d> 0.01: 25 <d> high) whose first unit of
    gamma sheared the band [lo0, hi0] of y / y_wall and whose second shears [lo1, hi1]; the steady part from 1."""
    d = out / "runs" / name
    summ = json.loads((d / "summary.json").read_text())
    shear = summ["stages"][-1]
    shear["steady_gamma_from"] = {"value": 1.0, "unit": "dimensionless"}
    shear["band_thickness"] = {"value": 0.01 * shear["band_thickness_d"]["value"], "unit": "m"}
    (d / "summary.json").write_text(json.dumps(summ))
    lines = ["stage,gamma,layer,y_lo,y_hi,y_over_ywall,x_over_xwall,void_ratio,kappa,n_disks,n_contacts,n_bonded"]
    for g in (1.0, 2.0):
        for k in range(100):
            y = (k + 0.5) / 100
            u = (np.clip((y - lo0) / (hi0 - lo0), 0, 1) + np.clip((y - lo1) / (hi1 - lo1), 0, 1) * (g - 1)) / g
            lines.append(f"1,{g},{k},{0.0025 * k},{0.0025 * (k + 1)},{y},{u},0.3,0.1,10,10,1")
    (d / "profile.csv").write_text("\n".join(lines) + "\n")


def test_localization_verdict_from_the_increments(tmp_path):
    # The final profile sums the whole shear: a band that narrows late still reads wide there (homogeneous by
    # the cumulative rule), while the increments of the steady part show where the sample shears at the end.
    _fake_study(tmp_path)
    for n, band in (("steady_cem_s0.02", 10.0), ("steady_cem_s0.08", 12.0), ("steady_cem_s0.15", 24.0),
                    ("steady_cem_s0.3", 24.0)):
        _steady_shape(tmp_path, n, lambda g: 0.02, band, 0.02)
    _two_profiles(tmp_path, "steady_cem_s0.02", 0.3, 0.5, 0.3, 0.5)   # one thin band throughout
    _two_profiles(tmp_path, "steady_cem_s0.08", 0.3, 0.5, 0.3, 0.5)
    _two_profiles(tmp_path, "steady_cem_s0.15", 0.0, 1.0, 0.1, 0.3)   # homogeneous first, then a thin band
    _two_profiles(tmp_path, "steady_cem_s0.3", 0.0, 1.0, 0.0, 1.0)    # homogeneous throughout
    text = report.write_report(tmp_path).read_text()
    # The cumulative rule reads H / height from summary.json (24 of 25 <d>): homogeneous at 0.15 and 0.3.
    assert "**agrees**: homogeneous at sigma* = 0.15 (H / height 0.96), 0.3 (H / height 0.96)." in text
    # The increments: cemcd's 10-90 % rule gives a ramp's width (test below): 0.2 of the height, or all of it.
    loc = re.search(r"\*\*agrees\*\*: from the increments of the steady part: localized at sigma\* = "
                    r"0.02 \(H / height ([0-9.]+)\), 0.08 \(H / height ([0-9.]+)\)\.", text)
    assert loc and all(float(x) == pytest.approx(0.2, abs=0.02) for x in loc.groups()), text
    hom = re.search(r"\*\*does not agree\*\*: from the increments of the steady part: homogeneous at sigma\* = "
                    r"0.15 \(H / height ([0-9.]+)\), 0.3 \(H / height ([0-9.]+)\); not at 0.15\.", text)
    assert hom and float(hom[1]) == pytest.approx(0.2, abs=0.02) and float(hom[2]) == pytest.approx(1.0, abs=0.03)
    # Once the band at 0.15 stays wide, the increments agree with the paper there too.
    _two_profiles(tmp_path, "steady_cem_s0.15", 0.0, 1.0, 0.0, 1.0)
    text = report.write_report(tmp_path).read_text()
    assert "**agrees**: from the increments of the steady part: homogeneous at sigma* = 0.15" in text


def test_band_rule_and_incremental_band(tmp_path):
    # cemcd's 10-90 % rule on a linear ramp over [0.4, 0.6]: exactly its width.
    y = np.linspace(0.005, 0.995, 100)
    assert plots.band_10_90(y, np.clip((y - 0.4) / 0.2, 0, 1)) == pytest.approx(0.2, abs=0.011)
    # A run whose first band (gamma 0 -> 1) sheared [0.2, 0.4] and whose second (1 -> 2) shears [0.6, 0.7]:
    # the final profile spreads over both, the increment 1 -> 2 is the second band only.
    run = tmp_path / "runs" / "steady_cem_s0.02"
    run.mkdir(parents=True)
    d = 0.01
    v = lambda x: {"value": x, "unit": "-"}  # noqa: E731
    (run / "summary.json").write_text(json.dumps({"stages": [{"kind": "shear", "steady_gamma_from": v(1.0),
                                                              "band_thickness": v(0.5), "band_thickness_d": v(50.0)}]}))
    (tmp_path / "study.json").write_text(json.dumps({"scale": "small", "params": {}, "surface": {},
                                                     "runs": [{"name": "steady_cem_s0.02", "study": "steady", "meta": {}}]}))
    lines = ["stage,gamma,layer,y_lo,y_hi,y_over_ywall,x_over_xwall,void_ratio,kappa,n_disks,n_contacts,n_bonded"]
    height = 100 * d
    for g in (1.0, 2.0):
        for k, yy in enumerate(y):
            x1 = np.clip((yy - 0.2) / 0.2, 0, 1) * 1.0            # displacement of band 1 (per unit gamma: 1)
            x2 = np.clip((yy - 0.6) / 0.1, 0, 1) * (g - 1.0)      # band 2 from gamma 1
            u = (x1 + x2) / g  # <x> / x_wall, x_wall = gamma y_wall (y_wall 1)
            lines.append(f"1,{g},{k},{k * height / 100},{(k + 1) * height / 100},{yy},{u},0.3,0.1,10,10,1")
    (run / "profile.csv").write_text("\n".join(lines) + "\n")
    st = Study(tmp_path)
    m, sd, n = plots.incremental_band(st, "steady_cem_s0.02")
    assert n == 1 and m == pytest.approx(0.1 * height / d, abs=1.5)   # 10 <d>: the second band
    final = plots.band_10_90(y, st.last_profile("steady_cem_s0.02")["x_over_xwall"]) * height / d
    assert final > 3 * m                                                 # the final profile spans both bands


def test_a_run_of_an_earlier_case_is_not_done(tmp_path):
    # Stamped with its case's fingerprint when it finished: done. Its case changed since: stale, not done
    # (the report leaves it out until the runner re-runs it). A clone has no stamp: taken as it is.
    import results_io
    (tmp_path / "cases").mkdir()
    (tmp_path / "runs" / "a").mkdir(parents=True)
    (tmp_path / "study.json").write_text(json.dumps({"scale": "small", "params": {}, "surface": {},
                                                     "runs": [{"name": "a", "study": "k0", "deps": [], "meta": {}}]}))
    case = tmp_path / "cases" / "a.toml"
    case.write_text("[sample]\nn = 4\n")
    (tmp_path / "runs" / "a" / "summary.json").write_text("{}")
    assert Study(tmp_path).done("a")
    (tmp_path / "runs" / "a" / "study.fingerprint").write_text(results_io.fingerprint(tmp_path, {}, "a", {}) + "\n")
    assert Study(tmp_path).done("a") and not Study(tmp_path).stale("a")
    case.write_text("[sample]\nn = 5\n")
    assert Study(tmp_path).stale("a") and not Study(tmp_path).done("a")


def test_a_redraw_without_series_keeps_the_curves_the_figures_had(tmp_path):
    # A checkout holds of a run its summary.json only: a redraw there must keep the curves (Figs. 11, 13-18) and
    # the incremental band (Fig. 16) the previous drawing had, read back from the figures' CSVs, and say so.
    _fake_study(tmp_path)
    figdir = plots.make_all(tmp_path)
    report.write_report(tmp_path)
    names = ("fig11_yield_tests", "fig13_steady_state", "fig14_stress_paths", "fig15_profiles",
             "fig16_band_thickness", "fig17_band_void_ratio", "fig18_kappa")
    before = {n: (figdir / f"{n}.csv").read_text() for n in names}
    gone = ("yield_s0.02", "steady_cem_s0.02")
    for n in gone:
        (tmp_path / "runs" / n / "series.csv").unlink()
        (tmp_path / "runs" / n / "profile.csv").unlink()
    # The incremental band of the steady run as drawn with its profiles (the fake has one profile: nan, so
    # plant a number to see it carried).
    f16 = (figdir / "fig16_band_thickness.csv").read_text().splitlines()
    h = f16[0].split(",")
    for i, line in enumerate(f16):
        c = line.split(",")
        if c[0] == "steady_cem_s0.02":
            c[h.index("band_thickness_incremental_d")], c[h.index("band_thickness_incremental_std_d")] = "12.5", "1.5"
            # ... and the band's inertia number it implies (I of the final band scaled by H_final / H_increments)
            c[h.index("inertia_number_band")] = repr(float(c[h.index("inertia_number")]) *
                                                     float(c[h.index("band_thickness_d")]) / 12.5)
            f16[i] = ",".join(c)
    (figdir / "fig16_band_thickness.csv").write_text("\n".join(f16) + "\n")
    before["fig16_band_thickness"] = (figdir / "fig16_band_thickness.csv").read_text()
    plots.make_all(tmp_path)
    for n in names:
        old = [r for r in before[n].splitlines() if r.split(",")[0] in gone]
        new = [r for r in (figdir / f"{n}.csv").read_text().splitlines() if r.split(",")[0] in gone]
        assert old and len(new) == len(old), n
        for a, b in zip(old, new):  # same numbers (the CSV writer may print them differently)
            fa, fb = a.split(","), b.split(",")
            assert fa[0] == fb[0] and len(fa) == len(fb), n
            for x, y in zip(fa[1:], fb[1:]):
                try:
                    assert float(x) == pytest.approx(float(y), rel=1e-12, nan_ok=True), n
                except ValueError:
                    assert x == y, n
    text = report.write_report(tmp_path).read_text()
    assert "previous drawing kept in `figures/`" in text and "steady_cem_s0.02" in text and "yield_s0.02" in text
    # A run without series and without rows in the figures has no curve (nothing invented).
    st = Study(tmp_path)
    (tmp_path / "runs" / "yield_s0.05" / "series.csv").unlink()
    for n in names:
        (figdir / f"{n}.csv").write_text("run\n")
    assert Study(tmp_path).series("yield_s0.05", "shear") == {}
    assert st.series("yield_s0.02", "shear")["q_star"].size == 20


def test_the_spec_rupture_measure_beside_the_steady_shear(tmp_path):
    # Paper scale: the steady shear at sigma* 0.02 also with the paper's measure, in its own figure and table,
    # not among the steady shears (Figs. 13-18 and their verdicts are of the studies' measure only).
    _fake_study(tmp_path, "paper")
    figdir = plots.make_all(tmp_path)
    rows = (figdir / "steady_rupture_measures.csv").read_text().splitlines()
    assert rows[0].endswith(",rupture")
    assert {r.split(",")[0] for r in rows[1:]} == {"steady_cem_s0.02", "steady_cem_s0.02_displacement"}
    assert all(r.split(",")[0] != "steady_cem_s0.02_displacement"
               for r in (figdir / "fig13_steady_state.csv").read_text().splitlines())
    text = report.write_report(tmp_path).read_text()
    table = text.split("## Steady shear with the two rupture measures")[1].split("##")[0]
    assert "| steady_cem_s0.02_displacement | displacement |" in table and "| steady_cem_s0.02 | plastic |" in table
    # Not at the small scale.
    assert "two rupture measures" not in report.write_report(_small(tmp_path)).read_text()


def _small(tmp_path):
    out = tmp_path / "small"
    _fake_study(out)
    plots.make_all(out)
    return out


def test_yield_peak_dt_measure(tmp_path):
    # scripts/studies/yield_peak_dt.py reads a run's shear rows: the largest q*, q* at the first row and at
    # eps_q 1e-4 / 3e-4 (the first row at or beyond), the sweeps and the unconverged steps.
    import yield_peak_dt
    lines = ["step,stage,eps_q,q_star,iterations,converged", "0,confine,0,0.01,10,1"]
    for k, (e, q, it, c) in enumerate([(3e-5, 0.08, 3000, 0), (6e-5, 0.07, 500, 1), (1.2e-4, 0.066, 40, 1),
                                       (3.5e-4, 0.05, 20, 1)]):
        lines.append(f"{k + 1},shear,{e},{q},{it},{c}")
    (tmp_path / "series.csv").write_text("\n".join(lines) + "\n")
    m = yield_peak_dt.measure(tmp_path)
    assert m["peak_q_star"] == 0.08 and m["peak_eps_q"] == 3e-5 and m["first_row_q_star"] == 0.08
    assert m["q_star_at_eps_q_1e-4"] == 0.066 and m["q_star_at_eps_q_3e-4"] == 0.05
    assert m["max_sweeps"] == 3000 and m["unconverged_steps"] == 1 and m["shear_rows"] == 4
    # The cases it writes: the small study's conv_yield case at the asked dt, from an absolute sample path.
    small = tmp_path / "small"
    (small / "cases").mkdir(parents=True)
    studies.write_cases(studies.build_runs("small"), small, "small")
    text = yield_peak_dt.case_text(small, 2, "0.000125")
    case = tomllib.loads(text)
    assert case["sample"]["from"] == str((small / "runs" / "conv_sample_seed2").resolve())
    assert case["stage"][1]["step_fraction"] == 0.000125 and case["stage"][1]["gamma_max"] == 0.0005
