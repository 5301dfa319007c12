"""What a run folder holds, judged against its case now, reading only: what
`run_studies.py --status` (status.py) and `--resume-files` say of a run.
Whether a run is made is the workflow's decision (workflow/Snakefile:
Snakemake, from the times of the case files and the sources' summaries, and
the run's outputs: summary.json, series.csv, study.fingerprint); this reads
the same files, so a run it calls done has them all, stamped with its
present case (`run_studies.py --dry-run` lists exactly what Snakemake makes).

A run's results are of its present case when the fingerprint stamped beside
them (runs/NAME/study.fingerprint, written by run_one.py when the run
finished) is the fingerprint of its case text and sources now
(results_io.fingerprint).
"""
from __future__ import annotations

from pathlib import Path

import results_io

# results(): the states of a run's results
NONE = "none"                  # no summary.json
DONE = "done"                  # summary and series, stamped with the present fingerprint
SUMMARY_ONLY = "summary only"  # summary stamped with the present fingerprint, no series.csv (a clone): made again
UNSTAMPED = "unstamped"        # summary without a stamp: which case it is of is not known; made again
STALE = "stale"                # results of another case or sample

# checkpoint(): the states of a run's checkpoint
NO_CHECKPOINT = "none"
RESUMABLE = "resumable"        # of this very case and sources (as far as can be told: see checkpoint())
OTHER_CASE = "other case"      # of another case or sample: the run starts afresh

# What continuing a stopped run needs (cemcd run --resume, cli/run_case.cpp, and run_one.py): the
# checkpoint, the series and profile streamed so far (truncated to the checkpoint's length on resume),
# and the time spent on it so far. Everything else in the folder is remade or not needed.
RESUME_FILES = ("checkpoint.bin", "series.csv.tmp", "profile.csv.tmp", "study.timing.json")


def _read(path: Path) -> str | None:
    try:
        return path.read_text().strip()
    except OSError:
        return None


def results(out: Path, deps: dict[str, list[str]], name: str, cache: dict[str, str]) -> str:
    """The state of run `name`'s results in OUT/runs/NAME (one of the constants above; reads only)."""
    d = Path(out) / "runs" / name
    summary = d / "summary.json"
    if not summary.exists():
        return NONE
    fp = results_io.fingerprint(out, deps, name, cache)
    stamp = _read(d / "study.fingerprint")
    if stamp is not None and stamp != fp:
        return STALE
    if stamp is None:
        return UNSTAMPED
    return DONE if (d / "series.csv").exists() else SUMMARY_ONLY


def checkpoint(out: Path, deps: dict[str, list[str]], name: str, cache: dict[str, str]) -> str:
    """The state of run `name`'s checkpoint (NO_CHECKPOINT, RESUMABLE or OTHER_CASE; reads only). cemcd
    itself refuses a checkpoint of another case (exit 2), and run_one.py then starts afresh; this tells
    one only by the fingerprint of a finished run's results beside it, or the start stamp (study.started)
    that runs of the old runner left."""
    d = Path(out) / "runs" / name
    if not (d / "checkpoint.bin").exists():
        return NO_CHECKPOINT
    fp = results_io.fingerprint(out, deps, name, cache)
    stamp = _read(d / "study.started") or _read(d / "study.fingerprint")
    return RESUMABLE if stamp is None or stamp == fp else OTHER_CASE


def resume_files(out: Path, deps: dict[str, list[str]], name: str, cache: dict[str, str]) -> list[Path]:
    """The files that continue run `name` (RESUME_FILES that exist), if it is stopped with a checkpoint of
    its present case and not finished; else none. Kept (e.g. committed) with the study's summaries, they let
    a fresh clone continue a run of days where it stopped: the workflow remakes its sample first (the sample
    chain is deterministic) and resumes it."""
    if checkpoint(out, deps, name, cache) != RESUMABLE or results(out, deps, name, cache) == DONE:
        return []
    d = Path(out) / "runs" / name
    return [d / f for f in RESUME_FILES if (d / f).exists()]
