"""The tiny study (tests/python/tiny_study.py) through the Slurm profile on a
single-node cluster of this machine (tests/slurm/run.sh starts it and sets
SLURM_CONF): every run is a Slurm job with the CPU, memory and time its rule
asks for, one job is re-queued while it runs and continues from its
checkpoint, and every output is the same bytes as the local run's."""
import os
import re
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "python"))
import tiny_study  # noqa: E402

pytestmark = pytest.mark.skipif("SLURM_CONF" not in os.environ,
                                reason="no Slurm cluster: run through tests/slurm/run.sh")

OUTPUTS = ("summary.json", "series.csv", "profile.csv", "checkpoint.bin", "bodies.csv", "contacts.csv",
           "case_resolved.toml", "study.fingerprint")
NAMES = sorted(n for n, _, _ in tiny_study.RUNS + [tiny_study.LONG])


def scontrol_job(job_id: str) -> dict:
    text = subprocess.run(["scontrol", "show", "job", "-o", job_id], capture_output=True, text=True).stdout
    return dict(f.split("=", 1) for f in text.split() if "=" in f)


def requeue_when_running(log: Path, checkpoint: Path, timeout_s: float, result: dict) -> None:
    """Re-queues the Slurm job running the run of `log` once it has written a checkpoint."""
    t0 = time.time()
    while time.time() - t0 < timeout_s:
        m = re.search(r"\(Slurm job (\d+)\)", log.read_text()) if log.exists() else None
        if m and checkpoint.exists():
            r = subprocess.run(["scontrol", "requeue", m.group(1)], capture_output=True, text=True)
            if r.returncode != 0 and "pending execution" in r.stderr:  # still launching: a moment later
                time.sleep(0.2)
                continue
            result.update(job=m.group(1), rc=r.returncode, err=r.stderr)
            # Slurm holds a re-queued job for two minutes once it is pending again (its BeginTime): let it
            # start again at once
            while time.time() - t0 < timeout_s and scontrol_job(m.group(1)).get("JobState") != "PENDING":
                time.sleep(0.1)
            subprocess.run(["scontrol", "update", f"JobId={m.group(1)}", "StartTime=now"], capture_output=True)
            return
        time.sleep(0.05)


def test_tiny_study_on_slurm_matches_the_local_run(tmp_path):
    local = tiny_study.write_study(tmp_path / "local", long=True)
    r = tiny_study.snakemake(local)
    assert r.returncode == 0, r.stderr[-3000:]
    out = tiny_study.write_study(tmp_path / "slurm", long=True)
    env = dict(os.environ, USER=os.environ.get("USER", "root"))  # snakemake's Slurm executor reads $USER
    requeued: dict = {}
    watcher = threading.Thread(target=requeue_when_running, daemon=True, args=(
        out / "logs" / "shear_long.log", out / "runs" / "shear_long" / "checkpoint.bin", 240.0, requeued))
    watcher.start()
    t0 = time.time()
    r = tiny_study.snakemake(out, profile="slurm", extra=["--jobs", "4"], env=env, timeout=480)
    watcher.join(1.0)
    print(f"slurm study: {time.time() - t0:.1f} s wall; requeued {requeued}")
    assert r.returncode == 0, r.stderr[-3000:]
    jobs = dict(re.findall(r"Job \d+ has been submitted with SLURM jobid (\d+)", r.stderr) and
                [(j, j) for j in re.findall(r"with SLURM jobid (\d+)", r.stderr)])
    assert len(jobs) == len(NAMES)  # one Slurm job per run, none failed and resubmitted
    # each job asked for its rule's CPU, memory and time (workflow/resources.py: a scale not listed)
    for job in jobs:
        info = scontrol_job(job)
        assert info["NumCPUs"] == "1" and info["MinMemoryNode"] == "1000M" and info["TimeLimit"] == "01:00:00"
        assert info["JobState"] == "COMPLETED" and info["Requeue"] == "1"
    # the re-queued job ran twice and continued from its checkpoint
    assert requeued.get("rc") == 0, requeued
    log = (out / "logs" / "shear_long.log").read_text()
    starts = re.findall(r"=== .* \(Slurm job (\d+)\) (.*)", log)
    assert [j for j, _ in starts] == [requeued["job"]] * 2 and starts[1][1].endswith("--resume"), starts
    assert scontrol_job(requeued["job"])["Restarts"] == "1"
    # and every run's outputs are the local run's, byte for byte
    for name in NAMES:
        for f in OUTPUTS:
            a, b = local / "runs" / name / f, out / "runs" / name / f
            assert a.exists() == b.exists(), (name, f)
            if a.exists():
                assert a.read_bytes() == b.read_bytes(), (name, f)
