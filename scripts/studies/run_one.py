#!/usr/bin/python3
"""Makes one run of a study: what each job of the Snakemake workflow
(workflow/Snakefile) executes, locally or as a Slurm job.

    run_one.py --out OUT --name NAME [--cemcd build/standalone/cemcd]

Runs `cemcd run OUT/cases/NAME.toml --out OUT/runs/NAME`, continuing with
--resume from the run's checkpoint when it has one (a job re-queued by Slurm,
or restarted after its time ran out, goes on where it stopped; a checkpoint of
another case is refused by cemcd itself, exit 2, and the run starts afresh).
Logs to OUT/logs/NAME.log; keeps the run's wall and CPU time, summed over
its invocations, in OUT/runs/NAME/study.timing.json (the workflow's last rule
gathers them into OUT/timings.json); once the run is finished, stamps it with
the fingerprint of its case and sources (study.fingerprint: results_io.py),
which the report uses to tell a committed summary of an earlier case.
SIGTERM / SIGINT are passed on to cemcd, which checkpoints its step first.
Exit status: cemcd's.
"""
from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
sys.path.insert(0, str(HERE))

import results_io  # noqa: E402

TIMING_NAME = "study.timing.json"  # in the run folder: {"wall_s", "cpu_s", "resumed", "partial": {...}}
BAD_INPUT = 2  # cemcd's exit status for input it refuses (here: a checkpoint of another case)


def read_json(path: Path) -> dict:
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return {}


def write_json(path: Path, data: dict) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(data, indent=1, sort_keys=True) + "\n")
    os.replace(tmp, path)


class Child:
    """cemcd as a child process, with SIGTERM / SIGINT passed on to it."""

    def __init__(self, args: list[str], log):
        self.proc = subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT, cwd=str(ROOT))
        self.t0 = time.time()
        for sig in (signal.SIGTERM, signal.SIGINT):
            signal.signal(sig, self._forward)

    def _forward(self, signum, frame):
        self.proc.send_signal(signum)

    def wait(self) -> tuple[int, float, float]:
        """Exit status, wall s, CPU s (of cemcd itself)."""
        while True:
            try:
                _, status, ru = os.wait4(self.proc.pid, 0)
                break
            except InterruptedError:
                continue
        self.proc.returncode = os.waitstatus_to_exitcode(status)
        return self.proc.returncode, time.time() - self.t0, ru.ru_utime + ru.ru_stime


def run(cemcd: Path, out: Path, name: str) -> int:
    case = out / "cases" / f"{name}.toml"
    d = out / "runs" / name
    d.mkdir(parents=True, exist_ok=True)
    (out / "logs").mkdir(parents=True, exist_ok=True)
    timing_path = d / TIMING_NAME
    timing = read_json(timing_path)
    resume = (d / "checkpoint.bin").exists()
    partial = timing.get("partial", {"wall_s": 0.0, "cpu_s": 0.0}) if resume else {"wall_s": 0.0, "cpu_s": 0.0}
    with open(out / "logs" / f"{name}.log", "a") as log:
        while True:
            args = [str(cemcd), "run", str(case), "--out", str(d)] + (["--resume"] if resume else [])
            job = f" (Slurm job {os.environ['SLURM_JOB_ID']})" if "SLURM_JOB_ID" in os.environ else ""
            log.write(f"\n=== {time.strftime('%Y-%m-%d %H:%M:%S')}{job} {' '.join(args)}\n")
            log.flush()
            rc, wall, cpu = Child(args, log).wait()
            partial = {"wall_s": round(partial["wall_s"] + wall, 2), "cpu_s": round(partial["cpu_s"] + cpu, 2)}
            if rc == BAD_INPUT and resume:
                log.write("=== --resume refused (a checkpoint of another case): starting afresh\n")
                resume, partial = False, {"wall_s": 0.0, "cpu_s": 0.0}
                continue
            break
    finished = rc == 0 and (d / "summary.json").exists()
    if finished:
        timing = {"wall_s": partial["wall_s"], "cpu_s": partial["cpu_s"], "resumed": resume}
        manifest = read_json(out / "study.json")
        deps = {r["name"]: r.get("deps", []) for r in manifest.get("runs", [])}
        (d / "study.fingerprint").write_text(results_io.fingerprint(out, deps, name, {}) + "\n")
    else:
        timing = {"partial": partial}  # added to the time of the invocation that finishes it
    write_json(timing_path, timing)
    return rc if rc != 0 or finished else 1


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, required=True, help="the study folder (cases/, runs/)")
    ap.add_argument("--name", required=True, help="the run (cases/NAME.toml)")
    ap.add_argument("--cemcd", type=Path, default=ROOT / "build" / "standalone" / "cemcd")
    a = ap.parse_args(argv)
    if not a.cemcd.exists():
        print(f"run_one: no cemcd binary at {a.cemcd} (build first: scripts/setup.sh)", file=sys.stderr)
        return 1
    return run(a.cemcd.resolve(), a.out.resolve(), a.name)


if __name__ == "__main__":
    sys.exit(main())
