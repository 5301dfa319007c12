"""The studies' Snakemake workflow (workflow/Snakefile) on a tiny study of the
real cemcd (tiny_study.py: a 64-disk sample, three tests from it): a changed
case makes that run again and the runs that start from it, and nothing else;
a run missing an output is made again; a stopped run continues from its
checkpoint to the bytes of an uninterrupted one; the runs' times are
gathered; --status says of each run what Snakemake does with it."""
import json
import shutil
import subprocess
import sys

from cemcd_build import CASES, CEMCD, ROOT

import tiny_study

sys.path.insert(0, str(ROOT / "scripts" / "studies"))
import gather_timings  # noqa: E402
import status  # noqa: E402

ALL = ["k0_a", "shear_b", "shear_c", "src"]


def deps():
    return {n: d for n, _, d in tiny_study.RUNS}


def run_workflow(out, extra=()):
    r = tiny_study.snakemake(out, extra=extra)
    assert r.returncode == 0, r.stderr[-3000:]
    return tiny_study.made(r)


def test_a_changed_case_remakes_that_run_and_what_starts_from_it(tmp_path):
    out = tiny_study.write_study(tmp_path / "study")
    assert run_workflow(out) == ALL
    assert run_workflow(out) == []  # all done with the same cases
    tiny_study.write_study(out, {"shear_b": 0.06})
    assert run_workflow(out) == ["shear_b"]
    tiny_study.write_study(out, {"shear_b": 0.06, "src": 0.02})
    assert run_workflow(out) == ALL  # the sample and every test that starts from it
    (out / "runs" / "k0_a" / "series.csv").unlink()  # a clone: the summary without its series
    assert run_workflow(out) == ["k0_a"]
    # what --status says: every run done, stamped with its present case
    rows = status.study_status(out, ALL, deps())
    assert {r.name: r.state for r in rows} == {n: "done" for n in ALL}
    tiny_study.write_study(out, {"shear_b": 0.07, "src": 0.02})
    rows = {r.name: r.state for r in status.study_status(out, ALL, deps())}
    assert rows == {"src": "done", "k0_a": "done", "shear_c": "done", "shear_b": "stale"}
    dry = tiny_study.snakemake(out, extra=["--dry-run"])
    assert tiny_study.made(dry) == ["shear_b"]


def test_the_runs_times_are_gathered(tmp_path):
    out = tiny_study.write_study(tmp_path / "study")
    run_workflow(out)
    (out / "timings.json").write_text(json.dumps({"old_run": {"wall_s": 5.0, "cpu_s": 4.0}}))
    t = gather_timings.gather(out, ALL + ["old_run"])
    assert t["old_run"] == {"wall_s": 5.0, "cpu_s": 4.0}  # a run not made here keeps its time
    assert all(0.0 < t[n]["cpu_s"] < 60.0 and not t[n]["resumed"] for n in ALL)
    assert json.loads((out / "timings.json").read_text()) == t


def test_a_stopped_run_continues_from_its_checkpoint(tmp_path):
    # an uninterrupted run, and one stopped half way (as a job that ran out of time or was preempted:
    # cemcd checkpoints the step it is in on SIGTERM) that the workflow then continues
    whole = tiny_study.write_study(tmp_path / "whole")
    run_workflow(whole)
    out = tiny_study.write_study(tmp_path / "stopped")
    shutil.copytree(whole / "runs" / "src", out / "runs" / "src")
    d = out / "runs" / "shear_b"
    steps = [json.loads((whole / "runs" / n / "summary.json").read_text())["steps"]["value"] for n in ("src", "shear_b")]
    assert steps[1] - steps[0] > 50  # the world's steps go on from the sample's
    r = subprocess.run([str(CEMCD), "run", str(out / "cases" / "shear_b.toml"), "--out", str(d),
                        "--stop-after-steps", str((steps[0] + steps[1]) // 2)], capture_output=True, text=True)
    assert r.returncode == 0 and (d / "checkpoint.bin").exists() and not (d / "summary.json").exists()
    assert run_workflow(out, ["--allowed-rules", "test"]) == ["k0_a", "shear_b", "shear_c"]
    log = (out / "logs" / "shear_b.log").read_text()
    assert "--resume" in log and "refused" not in log
    for name in ("summary.json", "series.csv", "profile.csv", "checkpoint.bin", "study.fingerprint"):
        assert (d / name).read_bytes() == (whole / "runs" / "shear_b" / name).read_bytes(), name
    assert json.loads((d / "study.timing.json").read_text())["resumed"]


def test_a_checkpoint_of_another_case_is_not_resumed(tmp_path):
    out = tiny_study.write_study(tmp_path / "study")
    run_workflow(out)
    before = (out / "runs" / "shear_c" / "summary.json").read_bytes()
    # shear_b's folder holds a checkpoint of shear_c's case: cemcd refuses it, run_one.py starts afresh
    d = out / "runs" / "shear_b"
    shutil.copy(out / "runs" / "shear_c" / "checkpoint.bin", d / "checkpoint.bin")
    tiny_study.write_study(out, {"shear_b": 0.06})
    assert run_workflow(out) == ["shear_b"]
    log = (out / "logs" / "shear_b.log").read_text()
    assert "--resume refused" in log
    assert (out / "runs" / "shear_c" / "summary.json").read_bytes() == before


def test_the_workflow_writes_the_small_studys_cases_and_dry_runs(tmp_path):
    # the real study definitions: cases written by the Snakefile, every run of them a job
    out = tmp_path / "small"
    r = subprocess.run(["/usr/bin/python3", str(ROOT / "scripts" / "studies" / "run_studies.py"), "--scale", "small",
                        "--out", str(out), "--only", "k0", "--dry-run"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    manifest = json.loads((out / "study.json").read_text())
    k0 = [m["name"] for m in manifest["runs"] if m["study"] == "k0"]
    made = tiny_study.made(r)
    assert set(k0) <= set(made) and "dens_cem_s0.01" in made and "steady_cem_s0.02" not in made
    assert all((out / "cases" / f"{n}.toml").exists() for n in made)
    assert not (out / "runs").exists()  # a dry run makes nothing
    assert CASES.exists()


def test_a_study_folder_keeps_the_protocol_it_was_made_with(tmp_path):
    import run_studies  # noqa: E402 (scripts/studies)
    out = tmp_path / "study"
    assert run_studies.main(["--scale", "small", "--out", str(out), "--no-run", "--protocol", "paper"]) == 0
    assert json.loads((out / "study.json").read_text())["protocol"] == "paper"
    assert run_studies.recorded_protocol(out) == "paper"
    # Without --protocol the folder's own is kept, and handed to the workflow.
    assert run_studies.main(["--scale", "small", "--out", str(out), "--no-run"]) == 0
    assert json.loads((out / "study.json").read_text())["protocol"] == "paper"
    parser_args = type("A", (), {"slurm": False, "jobs": 1, "scale": "small", "cemcd": CEMCD, "only": None,
                                 "no_report": False, "dry_run": True, "protocol": "paper"})()
    assert "protocol=paper" in run_studies.snakemake_command(parser_args, out, [])
    # A folder made before protocols had names reads as v1; a new folder has none.
    manifest = json.loads((out / "study.json").read_text())
    del manifest["protocol"]
    (out / "study.json").write_text(json.dumps(manifest))
    assert run_studies.recorded_protocol(out) == "v1"
    assert run_studies.recorded_protocol(tmp_path / "none") is None
