"""The Python module's interface: the registry it checks keys against is the
command's, arrays are read-only views that share one buffer and stay valid
after later steps, callbacks run every N steps and can stop a stage, a
finished run folder reads back as numpy arrays, `import cemcd` works for
/usr/bin/python3 after the set-up, and the example script draws q*(gamma)."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

from cemcd_build import CASES, CEMCD, MODULE_DIR, ROOT

import cemcd


def test_import_after_setup_from_anywhere(tmp_path):
    # scripts/setup.sh names this build in a .pth file: a plain /usr/bin/python3 finds it
    r = subprocess.run(["/usr/bin/python3", "-c", "import cemcd; print(cemcd.__file__, cemcd.__version__)"],
                       cwd=tmp_path, capture_output=True, text=True, env={"PATH": os.environ.get("PATH", "")})
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith(str(MODULE_DIR / "cemcd")), (r.stdout, "run scripts/setup.sh of this checkout")


def test_the_registry_is_the_commands():
    keys = {(k["table"], k["key"]): k for k in cemcd.keys()}
    help_text = subprocess.run([str(CEMCD), "run", "--help"], capture_output=True, text=True).stdout
    assert cemcd.help_text() in help_text
    assert keys[("solver", "dt")]["unit"] == "s" and keys[("solver", "dt")]["range"] == "> 0"
    assert keys[("stage", "gamma_max")]["stage_kinds"] == ["shear"]
    assert len(keys) > 60


def test_case_get_set_remove():
    case = cemcd.Case.from_file(CASES / "tiny_sample.toml")
    assert case["sample.n"] == 64 and case.get("solver.dt") is None
    case["solver.dt"] = 2e-4
    case.set("stage[1].max_time", 10)
    assert case["solver.dt"] == 2e-4 and case["stage.1.max_time"] == 10
    case.remove("stage.1")
    assert case.check()["stages"] == ["aggregate"]
    with pytest.raises(KeyError):
        case["stage.1.kind"]
    case.add_stage("steps", steps=3)
    assert "steps = 3" in case.text and case.check()["n_disks"] == 64


def small_sim():
    return cemcd.Simulation(cemcd.Case.from_file(CASES / "tiny_sample.toml"))


def test_arrays_are_read_only_views_valid_after_steps():
    sim = small_sim()
    sim.run_stage()
    d = sim.disks()
    x0 = d["x"].copy()
    assert d["x"].shape == (64,) and d["id"].tolist() == list(range(64))
    assert d["x"].base is d["y"].base  # one buffer (the core's vector of disk views), no copy per array
    assert d["x"].strides[0] > 8  # a field inside the struct of each disk: strided, not copied
    with pytest.raises(ValueError):
        d["x"][0] = 1.0
    sim.step(20)
    assert np.array_equal(d["x"], x0)  # still valid, still what it was at the call
    assert not np.array_equal(sim.disks()["x"], x0)
    st = sim.state()
    c = st["contacts"]
    assert c["impulse"].shape == (len(c["i"]), 3) and c["impulse"].strides == (64, 8)  # inside the Contact struct
    assert c["impulse"].base is c["bonded"].base is st["disks"]["x"].base  # one copy of the state
    bonded = c["bonded"] == 1
    assert bonded.sum() == sim.observe()["n_bonded"] > 0
    assert set(c["id_i"][bonded]) <= set(st["disks"]["id"])
    b = sim.bonds()
    assert len(b["id_i"]) == bonded.sum() and b["ref_a"].shape == (bonded.sum(), 2)
    ct = sim.contacts()
    assert ct["n"].shape == (len(ct["fn"]), 2)
    assert np.allclose(np.hypot(ct["n"][:, 0], ct["n"][:, 1]), 1.0)


def test_stress_is_the_observed_one():
    sim = small_sim()
    sim.run()
    s, o = sim.stress(), sim.observe()
    assert s["sigma"][0, 0] == o["sxx"] and s["sigma"][1, 1] == o["syy"] and s["sigma"][0, 1] == o["sxy"]
    assert s["p_star"] == o["p_star"] and s["q_star"] == o["q_star"] and s["void_ratio"] == o["void_ratio"]
    assert s["s1"] >= s["s3"]
    # densified at sigma* = 0.01: the wall's stress, 30 Pa, within the criterion's force_tol
    assert s["sigma"][1, 1] == pytest.approx(30.0, rel=0.05)
    h = sim.stress(slab=(0.0, 0.5 * o["y_wall"]))
    assert h["sigma"].shape == (2, 2) and h["sigma"][1, 1] > 0


def test_callbacks_every_n_steps_stop_and_raise():
    sim = small_sim()
    calls = []
    sim.step(25, callback=lambda s: calls.append(s.step_index), every=10)
    assert calls == [10, 20]
    assert not sim.run_stage(callback=lambda s: s.step_index < 60, every=5)  # False stops
    assert sim.step_index == 60
    with pytest.raises(ZeroDivisionError):
        sim.step(5, callback=lambda s: 1 / 0)
    assert sim.step_index == 61  # stopped after the step whose callback raised; the world is usable
    assert sim.run() and sim.stages_done


def test_read_run_gives_the_files_as_arrays(tmp_path):
    out = tmp_path / "run"
    subprocess.run([str(CEMCD), "run", str(CASES / "protocol.toml"), "--out", str(out), "--set",
                    "stage.3.gamma_max=0.03"], check=True, capture_output=True)
    run = cemcd.read_run(out)
    summary = json.loads((out / "summary.json").read_text())
    assert run.summary == summary and run.value("q_star") == summary["q_star"]["value"]
    s = run.series
    lines = (out / "series.csv").read_text().splitlines()
    assert len(s["step"]) == len(lines) - 1 and s["step"].dtype == float
    assert set(s["stage"]) == {"aggregate", "densify", "confine", "shear"}
    shear = run.stage_rows("shear")
    assert shear["gamma"][-1] >= 0.03 and np.all(np.diff(shear["gamma"]) > 0)
    last = lines[-1].split(",")
    assert shear["q_star"][-1] == float(last[lines[0].split(",").index("q_star")])
    assert np.isnan(s["gamma"][0]) or s["gamma"][0] == 0.0  # empty cells read as NaN
    assert len(run.profile["gamma"]) > 0 and len(run.bodies["id"]) == 64
    assert run.value("peak_q_star", stage=3) > 0
    with pytest.raises(FileNotFoundError):
        cemcd.read_run(tmp_path)


def test_example_script_plots_q_of_gamma(tmp_path):
    env = dict(os.environ, PYTHONPATH=str(MODULE_DIR))
    png = tmp_path / "shear.png"
    r = subprocess.run([sys.executable, str(ROOT / "python" / "examples" / "shear_sample.py"), "--disks", "64",
                        "--gamma", "0.02", "--out", str(png)], capture_output=True, text=True, env=env, timeout=300)
    assert r.returncode == 0, r.stderr
    assert png.stat().st_size > 10000 and png.read_bytes()[:4] == b"\x89PNG"
    points = int(r.stdout.split(": ")[1].split(" points")[0])
    assert points >= 5
