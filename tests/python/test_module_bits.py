"""The Python module runs a case to the same bits as `cemcd run`: the state
after the stages (every disk and contact field, impulses and bonds included)
equals the state in the command's final checkpoint bit for bit, the observed
final state equals summary.json's numbers, and cemcd.run_case writes the same
bytes as the command. Cases: the 64-disk protocol (aggregate, densify,
confine, shear), a [sample] from case, and disks given from Python."""
import json
import subprocess

import numpy as np
import pytest

from cemcd_build import CASES, CEMCD

import cemcd

SHORT_SHEAR = ["stage.3.gamma_max=0.05"]  # the protocol case's shear cut to ~0.5 s


def cli_run(case, out, sets=()):
    args = [str(CEMCD), "run", str(case), "--out", str(out)]
    for s in sets:
        args += ["--set", s]
    r = subprocess.run(args, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return out


def same_bits(a, b):
    """Equal arrays, compared as raw bytes (so -0.0 != 0.0 and NaN == NaN of the same bits)."""
    a, b = np.ascontiguousarray(a), np.ascontiguousarray(b)
    return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()


def assert_same_state(s1, s2):
    for part in ("disks", "contacts"):
        assert s1[part].keys() == s2[part].keys()
        for k in s1[part]:
            assert same_bits(s1[part][k], s2[part][k]), f"{part}.{k} differs"
    assert s1["walls"] == s2["walls"] and s1["counters"] == s2["counters"]


def test_python_run_gives_the_bits_of_cemcd_run(tmp_path):
    out = cli_run(CASES / "protocol.toml", tmp_path / "cli", SHORT_SHEAR)
    case = cemcd.Case.from_file(CASES / "protocol.toml", set=SHORT_SHEAR)
    sim = cemcd.Simulation(case)
    assert sim.run()
    from_cli = cemcd.Simulation.from_checkpoint(out)  # the final checkpoint: the state at the end
    mine, theirs = sim.state(), from_cli.state()
    assert mine["step"] == theirs["step"] > 500
    assert len(mine["contacts"]["impulse"]) > 50 and np.any(mine["contacts"]["bonded"])
    assert_same_state(mine, theirs)
    # the final observation is summary.json's (its numbers are written in the shortest form that reads back)
    summary = json.loads((out / "summary.json").read_text())
    o = sim.observe()
    for key in ("p_star", "q_star", "void_ratio", "kappa", "coordination", "kinetic_energy", "y_wall"):
        assert o[key] == summary[key]["value"], key
    assert o["step"] == summary["steps"]["value"] and sim.time == summary["time"]["value"]
    assert sim.unconverged_steps == summary["unconverged_steps"]["value"]


def test_stage_by_stage_with_a_callback_gives_the_same_bits(tmp_path):
    out = cli_run(CASES / "protocol.toml", tmp_path / "cli", SHORT_SHEAR)
    sim = cemcd.Simulation(cemcd.Case.from_file(CASES / "protocol.toml", set=SHORT_SHEAR))
    seen = []
    # stop in the middle of the densification, then go on: a pause changes nothing
    assert sim.run_stage() and sim.stage_kind == "densify"
    assert not sim.run_stage(callback=lambda s: seen.append(s.stage_steps) or s.stage_steps < 30, every=10)
    assert seen == [10, 20, 30] and sim.stage_kind == "densify" and sim.stage_steps == 30
    sim.step(7)
    assert sim.stage_steps == 37
    gammas = []
    assert sim.run(callback=lambda s: gammas.append(s.gamma), every=50)
    assert gammas[-1] >= 0.05 and all(g is not None for g in gammas)
    assert_same_state(sim.state(), cemcd.Simulation.from_checkpoint(out).state())


def test_sample_from_case_gives_the_same_bits(tmp_path):
    src = cli_run(CASES / "tiny_sample.toml", tmp_path / "runs" / "src")
    case_text = (f'[sample]\nfrom = "runs/src"\n[solver]\nmax_iter = 300\n'
                 '[[stage]]\nkind = "confine"\nsigma_star = 0.05\nstep_fraction = 0.05\nspeed_tol = 1e-2\n'
                 'window_steps = 10\nmax_time = 5.0\n'
                 '[[stage]]\nkind = "shear"\nsigma_star = 0.05\ngamma_max = 0.02\nstep_fraction = 0.002\n')
    case_file = tmp_path / "test.toml"
    case_file.write_text(case_text)
    out = cli_run(case_file, tmp_path / "cli")
    assert src.exists()
    sim = cemcd.Simulation(cemcd.Case.from_file(case_file))
    sim.run()
    assert_same_state(sim.state(), cemcd.Simulation.from_checkpoint(out).state())
    # a case built in Python from the same text, named as the file (sample.from is relative to its folder)
    again = cemcd.Simulation(cemcd.Case.from_text(case_text, str(case_file)))
    again.run()
    assert_same_state(again.state(), sim.state())


def test_disks_given_from_python_run_as_the_case_file(tmp_path):
    # examples/two_disks.toml built from Python: disk columns and a steps stage
    case = cemcd.Case()
    case.set_disks(x=np.array([0.0, 0.011]), y=[0.0, 0.0], r=[0.005, 0.005], vx=[0.0, -0.1])
    case.add_stage("steps", steps=200)
    case_file = tmp_path / "two.toml"
    case_file.write_text(case.text)
    out = cli_run(case_file, tmp_path / "cli")
    sim = cemcd.Simulation(case)
    sim.run()
    assert_same_state(sim.state(), cemcd.Simulation.from_checkpoint(out).state())
    d = sim.disks()
    assert d["vx"] == pytest.approx([-0.05, -0.05], rel=1e-6)  # they move on together after the impact (NLGS tol 1e-6)


def test_run_case_writes_the_bytes_of_cemcd_run(tmp_path):
    out = cli_run(CASES / "protocol.toml", tmp_path / "cli", SHORT_SHEAR)
    r = cemcd.run_case(cemcd.Case.from_file(CASES / "protocol.toml", set=SHORT_SHEAR), tmp_path / "py")
    assert not r["stopped"] and r["steps"] > 500
    names = sorted(p.name for p in out.iterdir() if p.is_file())
    assert names == sorted(p.name for p in (tmp_path / "py").iterdir() if p.is_file())
    assert {"summary.json", "series.csv", "profile.csv", "checkpoint.bin", "bodies.csv"} <= set(names)
    for name in names:
        assert (out / name).read_bytes() == (tmp_path / "py" / name).read_bytes(), name
