"""What a run folder holds, judged against its case now, reading only: the one
judgement behind both the runner (run_studies.py: skip, continue or make a
run) and `--status` (status.py), so that what --status says is what the
runner will do.

A run's results are of its present case when the fingerprint stamped beside
them (runs/NAME/study.fingerprint, written when the run finished) is the
fingerprint of its case text and sources now (results_io.fingerprint). A run
finished before fingerprints were kept has no stamp; it is adopted when its
case file is not newer than its summary and its sources are of their cases
and not newer either (the runner then stamps it: `Runner.done`).
"""
from __future__ import annotations

from pathlib import Path

import results_io

# results(): the states of a run's results
NONE = "none"                  # no summary.json
DONE = "done"                  # summary and series, stamped with the present fingerprint
SUMMARY_ONLY = "summary only"  # summary stamped with the present fingerprint, no series.csv (a clone)
UNSTAMPED = "unstamped"        # summary only, without a stamp: which case it is of is not known
ADOPTABLE = "adoptable"        # summary and series from before fingerprints, passing the adoption rule
STALE = "stale"                # results of another case or sample

# checkpoint(): the states of a run's checkpoint
NO_CHECKPOINT = "none"
RESUMABLE = "resumable"        # of this very case and sources (started with the present fingerprint)
OTHER_CASE = "other case"      # of another case or sample: the runner starts the run afresh

# What continuing a stopped run needs (cemcd run --resume, cli/run_case.cpp, and the runner): the
# checkpoint, the series and profile streamed so far (truncated to the checkpoint's length on resume),
# and the fingerprint the run started with. Everything else in the folder is remade or not needed.
RESUME_FILES = ("checkpoint.bin", "series.csv.tmp", "profile.csv.tmp", "study.started")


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
    has_series = (d / "series.csv").exists()
    if stamp is not None:
        return DONE if has_series else SUMMARY_ONLY
    if not has_series:
        return UNSTAMPED
    t = summary.stat().st_mtime
    if (Path(out) / "cases" / f"{name}.toml").stat().st_mtime > t:
        return STALE
    for dep in deps.get(name, []):
        if results(out, deps, dep, cache) not in (DONE, SUMMARY_ONLY, ADOPTABLE):
            return STALE
        if (Path(out) / "runs" / dep / "summary.json").stat().st_mtime > t:
            return STALE
    return ADOPTABLE


def checkpoint(out: Path, deps: dict[str, list[str]], name: str, cache: dict[str, str]) -> str:
    """The state of run `name`'s checkpoint (NO_CHECKPOINT, RESUMABLE or OTHER_CASE; reads only). A
    checkpoint without the fingerprint it started with (study.started) is taken as this case's: cemcd
    itself refuses a checkpoint of another case (exit 2), and the runner then starts afresh."""
    d = Path(out) / "runs" / name
    if not (d / "checkpoint.bin").exists():
        return NO_CHECKPOINT
    started = _read(d / "study.started")
    if started is None or started == results_io.fingerprint(out, deps, name, cache):
        return RESUMABLE
    return OTHER_CASE


def resume_files(out: Path, deps: dict[str, list[str]], name: str, cache: dict[str, str]) -> list[Path]:
    """The files that continue run `name` (RESUME_FILES that exist), if it is stopped with a checkpoint of
    its present case and not finished; else none. Kept (e.g. committed) with the study's summaries, they let
    a fresh clone continue a run of days where it stopped: the runner remakes its sample first (the sample
    chain is deterministic) and resumes it."""
    if checkpoint(out, deps, name, cache) != RESUMABLE or results(out, deps, name, cache) == DONE:
        return []
    d = Path(out) / "runs" / name
    return [d / f for f in RESUME_FILES if (d / f).exists()]
