"""scripts/studies/interim.py: the steady shears of a study drawn while some are in progress. A run in
progress is read from the files cemcd flushes at its checkpoints (series.csv.tmp, profile.csv.tmp): a row
being written and a profile cut by a flush are left out; a finished run is read from its results; V/V0 is
taken from the end of the confinement; nothing under runs/ changes."""
import csv
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts" / "studies"))

import interim  # noqa: E402

SERIES = "step,time,stage,gamma,p_star,q_star,void_ratio,y_wall,kappa,band_kappa,band_thickness_d,band_void_ratio\n"
PROFILE = "stage,gamma,layer,y_lo,y_hi,y_over_ywall,x_over_xwall,void_ratio,kappa\n"


def profile(gamma, y_wall, n_layers, of=None):
    """Layers of height y_wall / n_layers (the first `of` of them), x/x_wall = y/y_wall."""
    h = y_wall / n_layers
    return "".join(f"1,{gamma},{i},{i * h},{(i + 1) * h},{(i + 0.5) / n_layers},{(i + 0.5) / n_layers},0.3,0.5\n"
                   for i in range(n_layers if of is None else of))


def make_study(tmp_path):
    out = tmp_path / "study"
    runs = [{"name": "done", "study": "steady", "deps": [], "meta": {"material": "cem", "sigma_star": 0.02}},
            {"name": "going", "study": "steady", "deps": [], "meta": {"material": "cem", "sigma_star": 0.08}},
            {"name": "fresh", "study": "steady", "deps": [], "meta": {"material": "coh", "sigma_star": 0.1}},
            {"name": "coh", "study": "steady", "deps": [], "meta": {"material": "coh", "sigma_star": 0.02}},
            {"name": "other", "study": "yield", "deps": [], "meta": {"material": "cem", "sigma_star": 0.0}}]
    (out / "cases").mkdir(parents=True)
    (out / "study.json").write_text(json.dumps({"scale": "small", "runs": runs}))
    for r in runs:
        (out / "cases" / f"{r['name']}.toml").write_text(f"# {r['name']}\n")
    d = out / "runs" / "done"
    d.mkdir(parents=True)
    (d / "summary.json").write_text(json.dumps({"stages": [{"kind": "confine", "y_wall": 2.0}, {"kind": "shear"}]}))
    (d / "series.csv").write_text(SERIES + "1,0,confine,0,0.02,0,0.5,2.0,1,1,,\n"
                                  "2,1,shear,0.5,0.02,0.007,0.5,1.9,0.9,0.8,20,0.4\n"
                                  "3,2,shear,1.0,0.02,0.008,0.5,1.8,0.8,0.7,22,0.35\n")
    (d / "profile.csv").write_text(PROFILE + profile(0.5, 1.9, 4) + profile(1.0, 1.8, 4))
    g = out / "runs" / "going"
    g.mkdir()
    (g / "checkpoint.bin").write_bytes(b"x")
    (g / "series.csv.tmp").write_text(SERIES + "1,0,confine,0,0.08,0,0.5,1.0,1,1,,\n"
                                      "2,1,shear,0.1,0.08,0.02,0.45,0.9,0.7,0.6,60,0.3\n"
                                      "3,2,shear,0.2,0.08,0.03,0.44,0.8,0.6,0.5,62,0.29\n"
                                      "4,3,shear,0.3,0.0")  # being written
    (g / "profile.csv.tmp").write_text(PROFILE + profile(0.1, 0.9, 5) + profile(0.2, 0.8, 5, of=3))  # cut
    c = out / "runs" / "coh"
    c.mkdir()
    (c / "series.csv.tmp").write_text(SERIES + "1,0,confine,0,0.1,0,0.2,1.0,0.9,0.9,,\n"
                                      "2,1,shear,0.1,0.1,0.03,0.21,0.99,0.03,0.02,55,0.22\n")
    (c / "profile.csv.tmp").write_text(PROFILE + profile(0.1, 0.99, 4))
    return out


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_runs_in_progress_are_drawn_to_their_last_whole_row_and_profile(tmp_path):
    out = make_study(tmp_path)
    before = {str(p): p.read_bytes() for p in (out / "runs").rglob("*") if p.is_file()}
    pngs = interim.make(out)
    assert all(p.exists() and p.stat().st_size > 1000 for p in pngs)
    rows = read(out / "interim" / "steady_shears.csv")
    by = {}
    for r in rows:
        by.setdefault(r["run"], []).append(r)
    assert sorted(by) == ["coh", "done", "going"]  # "fresh" has written nothing yet; "other" is not a steady shear
    assert {r["state"] for r in by["done"]} == {"done"} and {r["state"] for r in by["going"]} == {"in progress"}
    assert [float(r["gamma"]) for r in by["going"]] == [0.1, 0.2]  # the half-written row left out
    assert [float(r["V_over_V0"]) for r in by["going"]] == [0.9, 0.8]  # y_wall / its value at the confinement's end
    assert [float(r["V_over_V0"]) for r in by["done"]] == [0.95, 0.9]
    assert [float(r["band_thickness_d"]) for r in by["going"]] == [60, 62]
    assert [float(r["kappa"]) for r in by["going"]] == [0.7, 0.6]
    # A cohesionless run's bonds have zero strength: its kappa is not the paper's, written empty.
    assert [(r["kappa"], r["band_kappa"], float(r["q_star"])) for r in by["coh"]] == [("", "", 0.03)]
    prof = read(out / "interim" / "steady_profiles.csv")
    going = [r for r in prof if r["run"] == "going"]
    assert {float(r["gamma"]) for r in going} == {0.1} and len(going) == 5  # the cut profile at 0.2 left out
    done = [r for r in prof if r["run"] == "done"]
    assert {float(r["gamma"]) for r in done} == {1.0} and len(done) == 4
    assert {r["kappa"] for r in done} == {"0.5"}
    coh = [r for r in prof if r["run"] == "coh"]
    assert len(coh) == 4 and {r["kappa"] for r in coh} == {""} and {r["void_ratio"] for r in coh} == {"0.3"}
    after = {str(p): p.read_bytes() for p in (out / "runs").rglob("*") if p.is_file()}
    assert after == before


def test_profile_is_whole():
    rows = list(csv.DictReader((PROFILE + profile(0.2, 0.8, 5)).splitlines()))
    assert interim.profile_is_whole(rows)
    assert not interim.profile_is_whole(rows[:4])


def test_the_command_line_wants_a_study_folder(tmp_path, capsys):
    assert interim.main([str(tmp_path)]) == 2
    assert "usage: interim.py OUT" in capsys.readouterr().err
