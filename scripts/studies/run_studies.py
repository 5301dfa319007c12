#!/usr/bin/python3
"""Runs the studies of the paper (Figs. 8-19) and the convergence study
through the Snakemake workflow (workflow/Snakefile; docs/cluster.md).

    run_studies.py --scale small|paper [--jobs 2] [--out results/SCALE] [--only NAME ...]
                   [--cemcd build/standalone/cemcd] [--slurm] [--dry-run] [--no-run] [--no-report]
                   [--status] [--resume-files] [-- SNAKEMAKE OPTIONS ...]

Writes the cases under OUT/cases/ and OUT/study.json (studies.py), then
Snakemake makes each run that is missing or whose case or sources changed
(scripts/studies/run_one.py: `cemcd run` into OUT/runs/NAME, continued from
its checkpoint when it has one; logs in OUT/logs/NAME.log), up to --jobs at
once here or as Slurm jobs with --slurm (workflow/profiles/slurm), then the
figures and OUT/report.md. Re-running the same command after an interruption
continues the study. --status shows where each run stands and changes
nothing; --resume-files lists what continues the runs stopped with a
checkpoint (to carry them to another clone).
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
sys.path.insert(0, str(HERE))

import results_io  # noqa: E402,F401  (results_io.fingerprint: the stamps status reads)
import run_state  # noqa: E402
import status  # noqa: E402
import studies  # noqa: E402

SNAKEFILE = ROOT / "workflow" / "Snakefile"
PROFILES = ROOT / "workflow" / "profiles"


def snakemake_command(a, out: Path, extra: list[str]) -> list[str]:
    """The snakemake command line of these options."""
    out.mkdir(parents=True, exist_ok=True)
    cmd = ["snakemake", "--snakefile", str(SNAKEFILE), "--profile", str(PROFILES / ("slurm" if a.slurm else "local")),
           "--directory", str(out)]
    if not a.slurm:
        cmd += ["--cores", str(a.jobs)]
    config = [f"scale={a.scale}", f"out={out}", f"cemcd={a.cemcd.resolve()}", f"protocol={a.protocol}"]
    if a.only:
        config.append("only=" + ",".join(a.only))
    if a.no_report:
        config.append("report=false")
    cmd += ["--config", *config]
    if a.dry_run:
        cmd.append("--dry-run")
    return cmd + extra


def recorded_protocol(out: Path) -> str | None:
    """The protocol OUT/study.json says the folder was made with: its "protocol", "v1" if it has none (made
    before protocols had names), None without a study.json."""
    path = out / "study.json"
    if not path.exists():
        return None
    return json.loads(path.read_text()).get("protocol", "v1")


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    extra = argv[argv.index("--") + 1:] if "--" in argv else []
    argv = argv[:argv.index("--")] if "--" in argv else argv
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scale", choices=sorted(studies.SCALES), required=True)
    ap.add_argument("--protocol", choices=sorted(studies.PROTOCOLS), default=None,
                    help="how the samples and steady shears are made (studies.PROTOCOLS); default: the one OUT/"
                         "study.json records (v1 for a folder made before protocols had names), else the scale's")
    ap.add_argument("--jobs", type=int, default=2, help="runs at once on this machine (snakemake --cores)")
    ap.add_argument("--out", type=Path, default=None, help="default: results/SCALE")
    ap.add_argument("--only", nargs="+", default=None,
                    help=f"studies ({', '.join(studies.STUDY_OF_ONLY)}) or run names; their sources are run too")
    ap.add_argument("--cemcd", type=Path, default=ROOT / "build" / "standalone" / "cemcd")
    ap.add_argument("--slurm", action="store_true", help="each run as a Slurm job (workflow/profiles/slurm)")
    ap.add_argument("--dry-run", action="store_true", help="only say what Snakemake would make")
    ap.add_argument("--no-run", action="store_true", help="only write the cases and study.json")
    ap.add_argument("--no-report", action="store_true", help="the runs only, not the figures and the report")
    ap.add_argument("--status", action="store_true",
                    help="only print where the (selected) runs stand: done, running, stopped at a checkpoint or "
                         "not started, with the last progress line, CPU time and last row of those in progress; "
                         "changes nothing")
    ap.add_argument("--resume-files", action="store_true",
                    help="only print, one per line, the files that continue the (selected) runs stopped with a "
                         "checkpoint (run_state.RESUME_FILES), e.g. to copy them to another machine (never to "
                         "commit: an unfinished run stays off main); changes nothing")
    a = ap.parse_args(argv)
    out = (a.out or ROOT / "results" / a.scale).resolve()
    recorded = recorded_protocol(out)
    a.protocol = studies.protocol_of(a.scale, a.protocol or recorded)
    if recorded and a.protocol != recorded:
        print(f"run_studies: note: {out} was made with protocol {recorded}; its runs of other cases are remade "
              f"under {a.protocol}", flush=True)
    all_runs = studies.build_runs(a.scale, a.protocol)
    runs = studies.select(all_runs, a.only)
    deps = {r.name: r.deps for r in all_runs}
    if a.resume_files:
        cache: dict[str, str] = {}
        for r in runs:
            for path in run_state.resume_files(out, deps, r.name, cache):
                print(path)
        return 0
    if a.status:
        print(status.format_status(status.study_status(out, [r.name for r in runs], deps),
                                   status.runner_pid(out)), end="")
        return 0
    if a.no_run:
        studies.write_cases(all_runs, out, a.scale, a.protocol)
        print(f"run_studies: {len(all_runs)} cases in {out / 'cases'}")
        return 0
    if not a.cemcd.exists():
        print(f"run_studies: no cemcd binary at {a.cemcd} (build first: scripts/setup.sh)", file=sys.stderr)
        return 1
    cmd = snakemake_command(a, out, extra)
    print("run_studies: " + " ".join(cmd), flush=True)
    return subprocess.run(cmd, cwd=str(ROOT), env=dict(os.environ)).returncode


if __name__ == "__main__":
    sys.exit(main())
