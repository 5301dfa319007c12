"""Bad input from Python raises cemcd.InputError with the one-line message
`cemcd run` prints after "cemcd: error: " (the same registry and checks), a
refused change leaves the case as it was, and nothing that Python can pass
crashes the interpreter (each call here runs in a child interpreter too, so
that a crash fails the test instead of ending pytest)."""
import subprocess
import sys

import numpy as np
import pytest

from cemcd_build import CASES, CEMCD, MODULE_DIR

import cemcd


def cli_error(args):
    r = subprocess.run([str(CEMCD), "run", *map(str, args)], capture_output=True, text=True)
    assert r.returncode == 2, r.stderr
    line = r.stderr.strip().splitlines()[-1]
    assert line.startswith("cemcd: error: ")
    return line[len("cemcd: error: "):]


def message(call):
    with pytest.raises(cemcd.InputError) as e:
        call()
    return str(e.value), e.value.key


@pytest.mark.parametrize("key, value, text", [
    ("solver.dt", -1e-4, "-0.0001"),
    ("solver.max_iter", 2.5, "2.5"),
    ("solver.dtt", 1.0, "1.0"),
    ("sample.n", "many", '"many"'),
    ("stage.1.gamma_max", 0.1, "0.1"),          # a key of another stage kind
    ("stage.9.sigma_star", 0.1, "0.1"),         # no such stage
    ("contact.rupture", "sometimes", '"sometimes"'),
])
def test_set_gives_the_message_of_cemcd_run_set(tmp_path, key, value, text):
    case = cemcd.Case.from_file(CASES / "tiny_sample.toml")
    before = case.text
    msg, k = message(lambda: case.set(key, value))
    assert msg == cli_error([CASES / "tiny_sample.toml", "--out", tmp_path / "o", "--set", f"{key}={text}"])
    assert k and key.startswith(k.replace("[", ".").replace("]", ""))
    assert case.text == before  # refused: nothing changed


def test_whole_case_and_world_errors_are_the_commands(tmp_path):
    # no stage
    case = cemcd.Case()
    case["sample.n"] = 16
    assert message(case.check)[0].startswith("stage: the case has no stage")
    # two overlapping disks: the core's check, when the world is built
    text = '[[disk]]\nx = 0.0\ny = 0.0\nr = 0.01\n[[disk]]\nx = 0.005\ny = 0.0\nr = 0.01\n' \
           '[[stage]]\nkind = "steps"\nsteps = 1\n'
    f = tmp_path / "overlap.toml"
    f.write_text(text)
    msg, _ = message(lambda: cemcd.Simulation(cemcd.Case.from_file(f)))
    assert msg == cli_error([f, "--out", tmp_path / "o"])
    # a TOML syntax error, a missing file, a folder
    bad = tmp_path / "bad.toml"
    bad.write_text("[solver\ndt = 1\n")
    assert message(lambda: cemcd.Case.from_file(bad))[0] == cli_error([bad, "--out", tmp_path / "o"])
    assert message(lambda: cemcd.Case.from_file(tmp_path / "none.toml"))[0] == \
        cli_error([tmp_path / "none.toml", "--out", tmp_path / "o"])
    assert message(lambda: cemcd.Case.from_file(tmp_path))[0] == cli_error([tmp_path, "--out", tmp_path / "o"])
    # a disk column of the wrong length, a bad radius: named by disk
    case = cemcd.Case()
    assert message(lambda: case.set_disks([0.0, 1.0], [0.0], [0.1, 0.1]))[1] == "disk.y"
    msg, key = message(lambda: case.set_disks([0.0, 1.0], [0.0, 0.0], [0.1, -0.1]))
    assert key == "disk[1].r" and "expected a number > 0 (m)" in msg
    # a value no key takes
    assert message(lambda: case.set("solver.dt", None))[1] == "solver.dt"
    assert message(lambda: case.set("solver.dt", {"a": 1}))[1] == "solver.dt"


def test_checkpoint_errors(tmp_path):
    out = tmp_path / "src"
    subprocess.run([str(CEMCD), "run", str(CASES / "tiny_sample.toml"), "--out", str(out)], check=True,
                   capture_output=True)
    other = cemcd.Case.from_file(CASES / "protocol.toml")
    assert "written by another case" in message(lambda: cemcd.Simulation.from_checkpoint(out, other))[0]
    (tmp_path / "junk.bin").write_bytes(b"not a checkpoint")
    assert message(lambda: cemcd.Simulation.from_checkpoint(tmp_path / "junk.bin"))[1] == "checkpoint"
    assert message(lambda: cemcd.Simulation.from_checkpoint(tmp_path / "nothing"))[1] == "checkpoint"
    # the same case goes on: nothing left to run after its last stage
    sim = cemcd.Simulation.from_checkpoint(out, cemcd.Case.from_file(CASES / "tiny_sample.toml"))
    assert sim.stages_done and sim.step_index > 100


BAD_CALLS = [
    "cemcd.Case().set_disks('abc', 'def', 'ghi')",
    "cemcd.Case().set_disks(np.zeros((2, 2)), [0, 0], [1, 1])",
    "cemcd.Case().set('', 1)",
    "cemcd.Case().set('...', 1)",
    "cemcd.Case().set('stage.99999999999999.kind', 'steps')",
    "cemcd.Case().remove('stage.99999999999999999999')",
    "cemcd.Case().add_stage('nonsense')",
    "cemcd.Case().add_stage('steps', steps=-1)",
    "cemcd.Case().add_stage('steps', steps=1, bogus=2)",
    "cemcd.Simulation(cemcd.Case())",
    "cemcd.Simulation.from_checkpoint('/')",
    "s = cemcd.Simulation(cemcd.Case.from_file(CASES + '/free_disk.toml')); s.step(-1)",
    "s = cemcd.Simulation(cemcd.Case.from_file(CASES + '/free_disk.toml')); s.step(3, callback=print, every=0)",
    "s = cemcd.Simulation(cemcd.Case.from_file(CASES + '/free_disk.toml')); s.stress()",
    "s = cemcd.Simulation(cemcd.Case.from_file(CASES + '/free_disk.toml')); s.step(2, callback=lambda s: 1 / 0)",
]


@pytest.mark.parametrize("call", BAD_CALLS)
def test_bad_calls_raise_and_never_crash(call):
    code = (f"import sys; sys.path.insert(0, {str(MODULE_DIR)!r}); import numpy as np, cemcd; "
            f"CASES = {str(CASES)!r}\n"
            f"try:\n    {call}\nexcept (cemcd.InputError, TypeError, ValueError, ZeroDivisionError) as e:\n"
            f"    print(type(e).__name__, e); sys.exit(3)\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.returncode == 3, (r.returncode, r.stdout, r.stderr)  # raised, caught: no crash, no silent success
    assert r.stdout.count("\n") == 1  # one line
