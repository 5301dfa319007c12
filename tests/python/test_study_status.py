"""scripts/studies/status.py (`run_studies.py --status`): each state of a run read
off a study folder, the values shown for a run in progress (its last progress
line, its CPU time so far, its last complete series row), and that reading
changes nothing."""
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts" / "studies"))

import results_io  # noqa: E402
import status  # noqa: E402

HEADER = "step,time,stage,gamma,p_star,q_star,void_ratio,kappa,band_thickness_d\n"


def make_study(tmp_path):
    out = tmp_path / "study"
    names = ["done", "clone", "stale", "stopped", "running", "fresh"]
    deps = {n: [] for n in names}
    (out / "cases").mkdir(parents=True)
    (out / "logs").mkdir()
    for n in names:
        (out / "cases" / f"{n}.toml").write_text(f"# {n}\n")
    fp = {n: results_io.fingerprint(out, deps, n, {}) for n in names}
    for n in ("done", "clone", "stale", "stopped", "running"):
        (out / "runs" / n).mkdir(parents=True)
    for n in ("done", "clone", "stale"):
        (out / "runs" / n / "summary.json").write_text("{}\n")
        (out / "runs" / n / "study.fingerprint").write_text(fp[n] + "\n")
    for n in ("done", "stale"):
        (out / "runs" / n / "series.csv").write_text(HEADER)
    (out / "runs" / "stale" / "study.fingerprint").write_text("0" * 64 + "\n")
    d = out / "runs" / "stopped"
    (d / "checkpoint.bin").write_bytes(b"x")
    (d / "study.started").write_text(fp["stopped"] + "\n")
    (d / "study.timing.json").write_text(json.dumps({"partial": {"wall_s": 20.0, "cpu_s": 10.0}}) + "\n")
    (d / "series.csv.tmp").write_text(HEADER + "10,1.0,shear,0.1,0.02,0.007,0.5,0.9,20.5\n"
                                      "20,2.0,shear,0.2,0.021,0.0075,0.49,0.88,21.5\n30,3.0,sh")  # being written
    (out / "logs" / "stopped.log").write_text(
        "\n=== 2026-12-17 12:00:00 cemcd run ...\n"
        "cemcd: stage 2/2 shear: step 19, gamma = 0.19/2.5, t = 1.9 s, 300 sweeps\n"
        "cemcd: stage 2/2 shear: step 20, gamma = 0.2/2.5, t = 2 s, 310 sweeps\n"
        "cemcd: interrupted (SIGTERM) after step 20; checkpoint in DIR, continue with --resume\n")
    (out / "timings.json").write_text(json.dumps({"_partial": {"stopped": {"wall_s": 200.0, "cpu_s": 123.4}},
                                                  "done": {"wall_s": 5.0, "cpu_s": 4.5}}))
    return out, names, deps


def snapshot(folder: Path):
    return {str(p): (p.stat().st_mtime_ns, p.read_bytes()) for p in sorted(folder.rglob("*")) if p.is_file()}


def test_each_state_and_the_values_of_a_run_in_progress(tmp_path):
    out, names, deps = make_study(tmp_path)
    # a live process running the case ("cemcd run CASE ..." in its command line)
    case = str((out / "cases" / "running.toml").resolve())
    proc = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)", "run", case, "--out", "x"])
    try:
        before = snapshot(out)
        rows = {r.name: r for r in status.study_status(out, names, deps)}
        assert snapshot(out) == before  # reads only
        text = status.format_status(list(rows.values()))
    finally:
        proc.kill()
        proc.wait()
    assert {n: r.state for n, r in rows.items()} == {
        "done": "done", "clone": "summary only", "stale": "stale", "stopped": "stopped",
        "running": "running", "fresh": "not started"}
    assert rows["done"].cpu_s == 4.5
    s = rows["stopped"]
    assert s.progress == "stage 2/2 shear: step 20, gamma = 0.2/2.5, t = 2 s, 310 sweeps"
    assert s.cpu_s == 133.4  # the old runner's 123.4 s and run_one.py's 10 s
    # the last complete row, not the one being written
    assert s.last_row == {"gamma": 0.2, "p_star": 0.021, "q_star": 0.0075, "void_ratio": 0.49, "kappa": 0.88,
                          "band_thickness_d": 21.5}
    assert 0.0 <= rows["running"].cpu_s < 30.0
    assert text.startswith("6 runs: 1 done, 1 summary only, 1 stale, 1 running, 1 stopped, 1 not started\n")
    assert "| stopped | stopped (continues from its checkpoint) | stage 2/2 shear: step 20" in text
    assert "| 133 | 0.2 | 0.021 | 0.0075 | 0.49 | 0.88 | 21.5 |" in text


def test_a_checkpoint_of_another_case_is_flagged(tmp_path):
    out, names, deps = make_study(tmp_path)
    (out / "cases" / "stopped.toml").write_text("# stopped, changed\n")
    r = status.run_status(out, deps, "stopped", {}, {})
    assert r.state == "stopped" and "another case" in r.note


def test_the_files_that_continue_a_stopped_run(tmp_path):
    # run_studies.py --resume-files: what a clone needs to continue a run where it stopped
    import run_state
    out, names, deps = make_study(tmp_path)
    d = out / "runs" / "stopped"
    got = {n: run_state.resume_files(out, deps, n, {}) for n in names}
    assert got["stopped"] == [d / "checkpoint.bin", d / "series.csv.tmp", d / "study.timing.json"]
    assert all(not v for n, v in got.items() if n != "stopped")  # nothing to continue
    (d / "profile.csv.tmp").write_text("y,u\n")
    assert d / "profile.csv.tmp" in run_state.resume_files(out, deps, "stopped", {})
    (out / "cases" / "stopped.toml").write_text("# stopped, changed\n")  # the checkpoint is of another case
    assert run_state.resume_files(out, deps, "stopped", {}) == []


def test_the_command_line_prints_it(tmp_path):
    # on a folder the runner never wrote: every run of the small study not started, nothing written
    out = tmp_path / "empty"
    p = subprocess.run(["/usr/bin/python3", str(ROOT / "scripts" / "studies" / "run_studies.py"), "--scale", "small",
                        "--out", str(out), "--status", "--only", "k0"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    first = p.stdout.splitlines()[0]
    n = int(first.split()[0])
    assert n > 1 and first == f"{n} runs: {n} not started"
    assert not out.exists()


HOLD = ("import fcntl, os, sys, time\n"
        "f = open(sys.argv[1], 'a+'); fcntl.flock(f, fcntl.LOCK_EX)\n"
        "f.write(f'{os.getpid()}\\n'); f.flush(); print('locked', flush=True); time.sleep(60)\n")


def test_a_second_workflow_into_the_same_folder_writes_nothing(tmp_path):
    out = tmp_path / "study"
    out.mkdir()
    assert status.runner_pid(out) is None
    holder = subprocess.Popen([sys.executable, "-c", HOLD, str(out / status.LOCK_NAME)], stdout=subprocess.PIPE,
                              text=True)
    try:
        assert holder.stdout.readline().strip() == "locked"
        assert status.runner_pid(out) == holder.pid
        p = subprocess.run(["/usr/bin/python3", str(ROOT / "scripts" / "studies" / "run_studies.py"), "--scale",
                            "small", "--out", str(out), "--only", "k0", "--cemcd", "/bin/true"],
                           capture_output=True, text=True)
        assert p.returncode == 1
        assert f"pid {holder.pid} runs into {out.resolve()}" in p.stderr
        assert not (out / "cases").exists()  # nothing written
        s = subprocess.run(["/usr/bin/python3", str(ROOT / "scripts" / "studies" / "run_studies.py"), "--scale",
                            "small", "--out", str(out), "--status"], capture_output=True, text=True)
        assert f"- runner: snakemake pid {holder.pid} is running into this folder" in s.stdout
    finally:
        holder.kill()
        holder.wait()
    assert status.runner_pid(out) is None  # released with its process


def test_a_run_holding_its_folder_lock_is_running(tmp_path):
    # cemcd's DIR/.cemcd.lock, held by a process whose command line does not name the case (started by hand
    # with a relative path, say)
    out, names, deps = make_study(tmp_path)
    lock = out / "runs" / "stopped" / status.CEMCD_LOCK_NAME
    holder = subprocess.Popen([sys.executable, "-c", HOLD, str(lock)], stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "locked"
        r = status.run_status(out, deps, "stopped", {"_partial": {"stopped": {"cpu_s": 100.0}}}, {})
        assert r.state == "running" and 100.0 <= r.cpu_s < 130.0 and r.note == ""
    finally:
        holder.kill()
        holder.wait()
    assert status.run_status(out, deps, "stopped", {}, {}).state == "stopped"  # the lock file left, not held
