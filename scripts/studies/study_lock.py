"""The lock a study's main process holds on its folder (OUT/.run_studies.lock,
an flock with its pid in it) for its whole life: the Snakemake workflow takes
it before it writes the cases, so that a second invocation into the same
folder does not rewrite the case files under the runs of the first (it then
goes on without writing them, and Snakemake's own lock refuses a second real
run); status.py reads it (`--status`: who runs into OUT)."""
from __future__ import annotations

import fcntl
import os
from pathlib import Path

LOCK_NAME = ".run_studies.lock"


def hold(out: Path):
    """The open, locked OUT/LOCK_NAME (keep it: the lock goes with the file), or None if another process
    holds it."""
    Path(out).mkdir(parents=True, exist_ok=True)
    f = open(Path(out) / LOCK_NAME, "a+")
    try:
        fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        f.close()
        return None
    f.seek(0)
    f.truncate()
    f.write(f"{os.getpid()}\n")
    f.flush()
    return f


def holder_pid(out: Path) -> str:
    """The pid written in OUT/LOCK_NAME ('?' if none)."""
    try:
        return (Path(out) / LOCK_NAME).read_text().strip() or "?"
    except OSError:
        return "?"
