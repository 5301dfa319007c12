"""Where a study stands, read off its folder without changing anything
(`run_studies.py --status`): for each run one of STATES (done, summary
only, stale, running, stopped at a checkpoint, not started), and for a run in
progress its last progress line (stage, step, gamma), its CPU time so far and
the last row it wrote (gamma, p*, q*, void ratio, kappa, band thickness), so
that a multi-day study can be followed without reading its logs.

The runs are judged against the case files in OUT/cases (those the last
invocation wrote and its runs use), by their outputs and stamps
(run_state.py); `run_studies.py --dry-run` says what Snakemake will make.
"""
from __future__ import annotations

import csv
import fcntl
import io
import json
import os
from dataclasses import dataclass, field
from pathlib import Path

import run_state
import study_lock

# Columns of the last series row shown for a run in progress (series.csv names).
# The series reaches the file at each checkpoint (cli/streamed_file.hpp), so the last row can lag the
# progress line by up to checkpoint_every steps: its gamma is shown with it.
ROW_COLUMNS = ("gamma", "p_star", "q_star", "void_ratio", "kappa", "band_thickness_d")
PROGRESS_PREFIX = "cemcd: stage "  # cemcd's progress line (cli/progress.cpp); shown without its "cemcd: "
LOG_TAIL_BYTES = 16384  # the progress lines are ~150 bytes: the last one is in here
# The workflow's main process holds an exclusive flock on OUT/LOCK_NAME while it runs, with its pid in it.
LOCK_NAME = study_lock.LOCK_NAME
CEMCD_LOCK_NAME = ".cemcd.lock"  # `cemcd run` holds DIR/.cemcd.lock likewise (standalone/cli/dir_lock.hpp)


STATES = {
    "done": "finished, of the case and sources it has now",
    "summary only": "a committed summary.json without its series.csv (a clone): the workflow makes it again",
    "stale": "results of another case or sample: the workflow makes it again",
    "running": "a cemcd process is running it (holding its folder's lock, or with its case in its command line)",
    "stopped": "stopped with a checkpoint: the workflow continues it (--resume)",
    "not started": "",
}


@dataclass
class RunStatus:
    name: str
    state: str                  # one of STATES
    note: str = ""              # why a state is not the plain one (e.g. results of another case)
    progress: str = ""          # the last progress line, without its "cemcd: " prefix
    cpu_s: float | None = None  # CPU time spent on it so far (finished: in all)
    last_row: dict = field(default_factory=dict)  # ROW_COLUMNS of the last series row (in progress)


def last_progress_line(log: Path) -> str:
    """The last progress line (`cemcd: stage ...`) of a run's log, from "stage" on ('' if none)."""
    try:
        with open(log, "rb") as f:
            f.seek(max(0, f.seek(0, io.SEEK_END) - LOG_TAIL_BYTES))
            tail = f.read().decode("utf-8", "replace")
    except OSError:
        return ""
    for line in reversed(tail.replace("\r", "\n").split("\n")):
        if line.startswith(PROGRESS_PREFIX):
            return line[len("cemcd: "):].strip()
    return ""


def last_series_row(path: Path) -> dict:
    """ROW_COLUMNS of the last complete row of a series file ({} if none): a row being written is skipped."""
    try:
        with open(path, "rb") as f:
            header = f.readline().decode()
            end = f.seek(0, io.SEEK_END)
            start = max(len(header), end - LOG_TAIL_BYTES)
            f.seek(start)
            tail = f.read().decode("utf-8", "replace")
    except OSError:
        return {}
    names = next(csv.reader([header]), [])
    lines = [line for line in tail.split("\n") if line]
    if start > len(header) and lines:
        lines.pop(0)  # cut in the middle
    if tail and not tail.endswith("\n") and lines:
        lines.pop()  # still being written
    for line in reversed(lines):
        values = next(csv.reader([line]))
        if len(values) == len(names):
            row = dict(zip(names, values))
            return {k: float(row[k]) for k in ROW_COLUMNS if row.get(k) not in (None, "")}
    return {}


def lock_holder(lock: Path) -> int | None:
    """The pid written in a lock file that a live process holds (flock), None if it is not held; -1 if held
    without a readable pid. Opening the file for reading and a shared try-lock change nothing."""
    try:
        f = open(lock)
    except OSError:
        return None
    with f:
        try:
            fcntl.flock(f, fcntl.LOCK_SH | fcntl.LOCK_NB)
        except BlockingIOError:
            text = f.read().strip()
            return int(text) if text.isdigit() else -1
        fcntl.flock(f, fcntl.LOCK_UN)
        return None


def runner_pid(out: Path) -> int | None:
    """The pid of the workflow (snakemake) running into OUT (holding its lock), None if there is none."""
    return lock_holder(Path(out) / LOCK_NAME)


def cpu_s_of(pid: int) -> float | None:
    """CPU time (s) of a live process (Linux /proc), None if it is gone."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    fields = stat[stat.rindex(")") + 2:].split()  # after "pid (comm) "
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def running_cpu_s(case: Path, run_dir: Path) -> float | None:
    """CPU time (s) of a live cemcd run of the case, None if there is none: the process holding the run
    folder's lock (cemcd's DIR/.cemcd.lock), or one with `run CASE` in its command line (the case path
    resolved, as the runner passes it; a cemcd from before the lock)."""
    pid = lock_holder(run_dir / CEMCD_LOCK_NAME)
    if pid is not None and pid > 0:
        cpu = cpu_s_of(pid)
        if cpu is not None:
            return cpu
    case_s = str(case.resolve()).encode()
    try:
        pids = [p for p in os.listdir("/proc") if p.isdigit()]
    except OSError:
        return None
    for p in pids:
        try:
            args = Path(f"/proc/{p}/cmdline").read_bytes().split(b"\0")
        except OSError:
            continue
        if b"run" in args and case_s in args:
            cpu = cpu_s_of(int(p))
            if cpu is not None:
                return cpu
    return None


def run_status(out: Path, deps: dict[str, list[str]], name: str, timings: dict, fp_cache: dict) -> RunStatus:
    d = out / "runs" / name
    case = out / "cases" / f"{name}.toml"
    if not case.exists():
        return RunStatus(name, "not started", "no case file yet")
    cpu_live = running_cpu_s(case, d)
    if cpu_live is None:
        results = run_state.results(out, deps, name, fp_cache)
        if results == run_state.DONE:
            return RunStatus(name, "done", cpu_s=timings.get(name, {}).get("cpu_s"))
        if results == run_state.SUMMARY_ONLY:
            return RunStatus(name, "summary only")
        if results == run_state.UNSTAMPED:
            return RunStatus(name, "summary only", "without its fingerprint")
        if results == run_state.STALE:
            return RunStatus(name, "stale")
    checkpoint = run_state.checkpoint(out, deps, name, fp_cache)
    if cpu_live is None and checkpoint == run_state.NO_CHECKPOINT:
        return RunStatus(name, "not started")
    prev = timings.get("_partial", {}).get(name, {}).get("cpu_s", 0.0) + _partial_cpu_s(d)
    st = RunStatus(name, "running" if cpu_live is not None else "stopped",
                   progress=last_progress_line(out / "logs" / f"{name}.log"),
                   cpu_s=prev + (cpu_live or 0.0),
                   last_row=last_series_row(d / "series.csv.tmp"))
    if cpu_live is None and checkpoint == run_state.OTHER_CASE:
        st.note = "its checkpoint is of another case or sample (it will start afresh)"
    elif cpu_live is None:
        st.note = "continues from its checkpoint"
    return st


def _partial_cpu_s(run_dir: Path) -> float:
    """CPU time of the stopped invocations of an unfinished run (run_one.py's study.timing.json), s."""
    try:
        return float(json.loads((run_dir / "study.timing.json").read_text()).get("partial", {}).get("cpu_s", 0.0))
    except (OSError, ValueError, AttributeError):
        return 0.0


def study_status(out: Path, names: list[str], deps: dict[str, list[str]]) -> list[RunStatus]:
    out = Path(out)
    timings_path = out / "timings.json"
    try:
        timings = json.loads(timings_path.read_text()) if timings_path.exists() else {}
    except ValueError:  # written by a runner of before its writes were atomic: no CPU times then
        timings = {}
    cache: dict[str, str] = {}
    return [run_status(out, deps, n, timings, cache) for n in names]


def _g(x, fmt: str = ".4g") -> str:
    return "" if x is None else format(x, fmt)


def format_status(rows: list[RunStatus], runner: int | None = None) -> str:
    """A count of each state, the runner holding the folder, the finished runs by name, and a Markdown
    table of the others."""
    by_state: dict[str, list[RunStatus]] = {}
    for r in rows:
        by_state.setdefault(r.state, []).append(r)
    lines = [f"{len(rows)} runs: " + ", ".join(f"{len(by_state[s])} {s}" for s in STATES if s in by_state),
             "- runner: " + ("none" if runner is None else f"snakemake pid {runner} is running into this folder")]
    for s in ("done", "summary only", "stale"):
        if s in by_state:
            lines.append(f"- {s} ({STATES[s]}): " + ", ".join(r.name for r in by_state[s]))
    left = [r for s in ("running", "stopped", "not started") for r in by_state.get(s, [])]
    if left:
        lines += ["", "| run | state | last progress line | CPU s so far | " + " | ".join(ROW_COLUMNS) + " |",
                  "|---|---|---|---:|" + "---:|" * len(ROW_COLUMNS)]
        for r in left:
            state = r.state + (f" ({r.note})" if r.note else "")
            lines.append(f"| {r.name} | {state} | {r.progress} | {_g(r.cpu_s, '.0f')} | "
                         + " | ".join(_g(r.last_row.get(k)) for k in ROW_COLUMNS) + " |")
    return "\n".join(lines) + "\n"
