#!/usr/bin/python3
"""Runs the studies of the paper (Figs. 8-19) and the convergence study.

    run_studies.py --scale small|paper [--jobs 2] [--out results/SCALE] [--only NAME ...]
                   [--cemcd build/standalone/cemcd] [--no-run] [--no-report] [--keep-summaries]
                   [--status] [--interim-every MIN]

Writes the cases under OUT/cases/, runs `cemcd run` for each into OUT/runs/NAME
(in dependency order, up to --jobs at once), logs each run to OUT/logs/NAME.log,
then makes the figures (plots.py) and OUT/report.md (report.py).

Resumable: a finished run (summary.json and series.csv) is skipped when it ran
the case it has now, from the samples its sources have now (a fingerprint of
its case text and its sources' fingerprints, runs/NAME/study.fingerprint), so
a changed parameter re-runs that run and everything that starts from it; one
with a checkpoint of the same fingerprint is continued with --resume; so
re-running the same command after an interruption continues the study (with
--keep-summaries, a committed summary of the present case counts as finished;
--status shows where each run stands and changes nothing; a second runner
into the same OUT stops at once). While a steady shear runs, OUT/interim/
(interim.py: the steady shears so far) is redrawn every --interim-every
minutes (default 30). The
wall time of every run is kept in OUT/timings.json (a skipped run keeps the
time it was measured with).
"""
from __future__ import annotations

import argparse
import fcntl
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
import run_state  # noqa: E402
import status  # noqa: E402
import studies  # noqa: E402


def log(msg: str) -> None:
    print(f"[{time.strftime('%H:%M:%S')}] {msg}", flush=True)


class Runner:
    def __init__(self, cemcd: Path, out: Path, jobs: int, deps: dict[str, list[str]] | None = None,
                 keep_summaries: bool = False, interim_every_s: float = 0.0):
        self.cemcd, self.out, self.jobs = cemcd, out, jobs
        self.keep_summaries = keep_summaries
        # While a steady shear runs, OUT/interim/ is redrawn this often (s; 0: never): see redraw_interim.
        self.interim_every_s = interim_every_s
        self._interim_at = time.time()
        self.dependents: dict[str, list[str]] = {}  # run name -> the selected runs that start from it
        self.deps = deps or {}  # run name -> the runs it starts from (all runs of the study, selected or not)
        self.timings_path = out / "timings.json"
        self.timings = json.loads(self.timings_path.read_text()) if self.timings_path.exists() else {}
        self.partial = self.timings.setdefault("_partial", {})  # time of interrupted runs, added when they end
        (out / "logs").mkdir(parents=True, exist_ok=True)
        (out / "runs").mkdir(parents=True, exist_ok=True)
        self._fp: dict[str, str] = {}

    def fingerprint(self, name: str) -> str:
        """sha256 of the run's case text and of its sources' fingerprints: what its results depend on."""
        return results_io.fingerprint(self.out, self.deps, name, self._fp)

    def state(self, name: str) -> str:
        """The state of the run's results (run_state.results: the judgement --status shares)."""
        return run_state.results(self.out, self.deps, name, self._fp)

    def done(self, name: str) -> bool:
        """The run need not be made: its results are of its present case. A run finished before fingerprints
        were kept and adopted is stamped here. With keep_summaries, a summary.json stamped with the present
        fingerprint is enough without its series.csv (a clone has only the committed summaries), unless a
        selected run that is not done starts from it (that one needs its final state)."""
        state = self.state(name)
        if state == run_state.ADOPTABLE:
            (self.out / "runs" / name / "study.fingerprint").write_text(self.fingerprint(name) + "\n")
            return True
        if state == run_state.SUMMARY_ONLY and self.keep_summaries:
            return all(self.done(r) for r in self.dependents.get(name, []))
        return state == run_state.DONE

    def resumable(self, name: str) -> bool:
        """A checkpoint of this very case and sources (started with the same fingerprint)."""
        return run_state.checkpoint(self.out, self.deps, name, self._fp) == run_state.RESUMABLE

    def start(self, name: str, resume: bool) -> subprocess.Popen:
        d = self.out / "runs" / name
        args = [str(self.cemcd), "run", str(self.out / "cases" / f"{name}.toml"), "--out", str(d)]
        if resume:
            args.append("--resume")
        else:
            for stale in ("study.fingerprint", "summary.json"):  # results of another case or sample
                (d / stale).unlink(missing_ok=True)
            self.partial.pop(name, None)  # the time of an interrupted run of another case: not this run's
        d.mkdir(parents=True, exist_ok=True)
        (d / "study.started").write_text(self.fingerprint(name) + "\n")
        logf = open(self.out / "logs" / f"{name}.log", "a")
        logf.write(f"\n=== {time.strftime('%Y-%m-%d %H:%M:%S')} {' '.join(args)}\n")
        logf.flush()
        p = subprocess.Popen(args, stdout=logf, stderr=subprocess.STDOUT, cwd=str(ROOT))
        p.logf = logf  # type: ignore[attr-defined]
        return p

    def finished(self, name: str) -> bool:
        """After a run exited 0: its results are complete (then they carry its fingerprint)."""
        d = self.out / "runs" / name
        if not ((d / "summary.json").exists() and (d / "series.csv").exists()):
            return False
        (d / "study.fingerprint").write_text(self.fingerprint(name) + "\n")
        return True

    def redraw_interim(self, running: dict, studies_of: dict[str, str]) -> None:
        """Every interim_every_s while a steady shear runs, redraw OUT/interim/ (interim.py: the steady shears
        so far, those in progress to their last checkpoint), so that a study of days can be looked at without
        a command. A drawing that fails is logged and the study goes on."""
        if self.interim_every_s <= 0 or time.time() - self._interim_at < self.interim_every_s:
            return
        if not any(studies_of.get(n) == "steady" for n in running):
            return
        self._interim_at = time.time()
        try:
            import interim
            interim.make(self.out)
            log(f"interim figures redrawn: {self.out / 'interim' / 'steady_shears.png'}")
        except Exception as e:  # a figure must not stop the runs
            log(f"note  interim figures not drawn: {type(e).__name__}: {e}")

    def save_timings(self) -> None:
        # whole or not at all (--status may read it meanwhile; a stop must not leave half a file)
        tmp = self.timings_path.with_suffix(".json.tmp")
        tmp.write_text(json.dumps(self.timings, indent=1, sort_keys=True) + "\n")
        os.replace(tmp, self.timings_path)

    def run_all(self, runs: list[studies.Run]) -> bool:
        self.running: dict = {}
        self.dependents = {}
        for r in runs:
            for d in r.deps:
                self.dependents.setdefault(d, []).append(r.name)
        try:
            return self._run_all(runs)
        except KeyboardInterrupt:
            # Stopped (Ctrl-C, SIGTERM): stop the runs (on SIGTERM cemcd checkpoints its last step
            # first), keep their time so far; they continue with --resume.
            for name, (p, t0, _) in self.running.items():
                p.terminate()
                _, _, ru = os.wait4(p.pid, 0)
                prev = self.partial.get(name, {"wall_s": 0.0, "cpu_s": 0.0})
                self.partial[name] = {"wall_s": round(prev["wall_s"] + time.time() - t0, 2),
                                      "cpu_s": round(prev["cpu_s"] + ru.ru_utime + ru.ru_stime, 2)}
                p.returncode = -15
            self.save_timings()
            log("study: interrupted; run the same command again to continue")
            raise

    def _run_all(self, runs: list[studies.Run]) -> bool:
        names = {r.name for r in runs}
        studies_of = {r.name: r.study for r in runs}
        pending = [r for r in runs]
        running: dict[str, tuple[subprocess.Popen, float, bool]] = self.running
        failed: set[str] = set()
        t_study = time.time()
        n_total, n_done = len(runs), 0
        for r in runs:
            if self.done(r.name):
                n_done += 1
        pending = [r for r in runs if not self.done(r.name)]
        n_skipped = n_done
        if n_done:
            log(f"{n_done} of {n_total} runs already done (results of the same case and sources): skipped")
        while pending or running:
            # start what can start
            for r in list(pending):
                if len(running) >= self.jobs:
                    break
                if any(d in failed for d in r.deps):
                    log(f"skip  {r.name}: it starts from a failed run ({', '.join(d for d in r.deps if d in failed)})")
                    failed.add(r.name)
                    pending.remove(r)
                    continue
                if any(d in names and not self.done(d) for d in r.deps) or any(
                        d not in names and not self.done(d) for d in r.deps):
                    if any(d not in names and not self.done(d) for d in r.deps):
                        log(f"skip  {r.name}: needs {r.deps} (not selected, not done)")
                        failed.add(r.name)
                        pending.remove(r)
                    continue
                resume = self.resumable(r.name)
                p = self.start(r.name, resume)
                running[r.name] = (p, time.time(), resume)
                pending.remove(r)
                log(f"start {r.name}{' (--resume)' if resume else ''}  [{len(running)} running, "
                    f"{len(pending)} waiting]")
            time.sleep(0.5)
            self.redraw_interim(running, studies_of)
            for name, (p, t0, resume) in list(running.items()):
                pid, status, ru = os.wait4(p.pid, os.WNOHANG)  # the child's own CPU time too
                if pid == 0:
                    continue
                rc = os.waitstatus_to_exitcode(status)
                p.returncode = rc
                cpu = ru.ru_utime + ru.ru_stime
                p.logf.close()  # type: ignore[attr-defined]
                wall = time.time() - t0
                del running[name]
                if rc == 2 and resume:
                    # The checkpoint belongs to another version of the case: start it afresh.
                    log(f"note  {name}: --resume refused (see logs/{name}.log); starting it afresh")
                    p = self.start(name, False)
                    running[name] = (p, time.time(), False)
                    continue
                if rc == 0 and self.finished(name):
                    prev = self.partial.pop(name, {"wall_s": 0.0, "cpu_s": 0.0}) if resume else {"wall_s": 0.0,
                                                                                                 "cpu_s": 0.0}
                    self.timings[name] = {"wall_s": round(prev["wall_s"] + wall, 2),
                                          "cpu_s": round(prev["cpu_s"] + cpu, 2), "resumed": resume}
                    self.save_timings()
                    n_done += 1
                    log(f"end   {name}: ok in {wall:.1f} s wall, {cpu:.1f} s CPU  ({n_done}/{n_total} done)")
                elif rc == 0:  # stopped early (--stop-after-steps): keep the time so far
                    self.partial[name] = {"wall_s": wall, "cpu_s": cpu}
                    failed.add(name)
                else:
                    failed.add(name)
                    log(f"FAIL  {name}: exit {rc} after {wall:.1f} s (see {self.out / 'logs' / (name + '.log')})")
        total = time.time() - t_study
        inv = self.timings.setdefault("_invocations", [])
        inv.append({"started": time.strftime("%Y-%m-%d %H:%M:%S", time.localtime(t_study)),
                    "wall_s": round(total, 1), "runs_done": n_done - n_skipped, "jobs": self.jobs,
                    "failed": sorted(failed)})
        self.save_timings()
        log(f"study: {n_done}/{n_total} runs done, {len(failed)} failed; this invocation took {total:.1f} s")
        return not failed


def lock_out(out: Path):
    """Hold OUT/.run_studies.lock (flock, released when this process ends) so that a second runner into
    the same folder stops at once instead of running the same runs into the same run folders. Returns the
    open file (keep it), or None with a message if another runner holds it."""
    f = open(out / status.LOCK_NAME, "a+")
    try:
        fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        f.seek(0)
        pid = f.read().strip() or "?"
        f.close()
        print(f"run_studies: another run_studies.py (pid {pid}) is running into {out}; wait for it to end or "
              f"stop it (kill -TERM {pid}: its runs keep a checkpoint), then run this again", file=sys.stderr)
        return None
    f.seek(0)
    f.truncate()
    f.write(f"{os.getpid()}\n")
    f.flush()
    return f


def recorded_protocol(out: Path) -> str | None:
    """The protocol OUT/study.json says the folder was made with: its "protocol", "v1" if it has none (made
    before protocols had names), None without a study.json."""
    path = out / "study.json"
    if not path.exists():
        return None
    return json.loads(path.read_text()).get("protocol", "v1")


def _sigterm(signum, frame):
    raise KeyboardInterrupt


def main(argv=None) -> int:
    signal.signal(signal.SIGTERM, _sigterm)
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scale", choices=sorted(studies.SCALES), required=True)
    ap.add_argument("--protocol", choices=sorted(studies.PROTOCOLS), default=None,
                    help="how the samples and steady shears are made (studies.PROTOCOLS); default: the one OUT/"
                         "study.json records (v1 for a folder made before protocols had names), else the scale's")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", type=Path, default=None, help="default: results/SCALE")
    ap.add_argument("--only", nargs="+", default=None,
                    help=f"studies ({', '.join(studies.STUDY_OF_ONLY)}) or run names; their sources are run too")
    ap.add_argument("--cemcd", type=Path, default=ROOT / "build" / "standalone" / "cemcd")
    ap.add_argument("--no-run", action="store_true", help="only write the cases (and plots/report of what exists)")
    ap.add_argument("--no-report", action="store_true", help="skip the plots and the report")
    ap.add_argument("--keep-summaries", action="store_true",
                    help="count a run whose summary.json carries its present fingerprint as done even without its "
                         "series.csv (a clone, or a folder whose series were not kept): it is not run again unless a "
                         "run to be made starts from it")
    ap.add_argument("--interim-every", type=float, default=30.0, metavar="MIN",
                    help="while a steady shear runs, redraw OUT/interim/ (the steady shears so far: interim.py) every "
                         "MIN minutes; 0: never (default 30)")
    ap.add_argument("--status", action="store_true",
                    help="only print where the (selected) runs stand: done, running, stopped at a checkpoint or "
                         "not started, with the last progress line, CPU time and last row of those in progress; "
                         "changes nothing")
    ap.add_argument("--resume-files", action="store_true",
                    help="only print, one per line, the files that continue the (selected) runs stopped with a "
                         "checkpoint (run_state.RESUME_FILES), e.g. to commit them: a fresh clone then continues "
                         "those runs where they stopped; changes nothing")
    a = ap.parse_args(argv)
    out = (a.out or ROOT / "results" / a.scale).resolve()
    recorded = recorded_protocol(out)
    protocol = studies.protocol_of(a.scale, a.protocol or recorded)
    if recorded and protocol != recorded:
        log(f"note  {out} was made with protocol {recorded}; its runs of other cases are remade under {protocol}")
    all_runs = studies.build_runs(a.scale, protocol)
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
    out.mkdir(parents=True, exist_ok=True)
    if not a.no_run:
        lock = lock_out(out)  # noqa: F841 (held until the process ends)
        if lock is None:
            return 1
    studies.write_cases(all_runs, out, a.scale, protocol)  # all cases and the full manifest
    log(f"study '{a.scale}' (protocol {protocol}): {len(runs)} runs, cases in {out / 'cases'}, --jobs {a.jobs}")
    ok = True
    if not a.no_run:
        if not a.cemcd.exists():
            print(f"run_studies: no cemcd binary at {a.cemcd} (build first: scripts/setup.sh)", file=sys.stderr)
            return 1
        t0 = time.time()
        try:
            ok = Runner(a.cemcd, out, a.jobs, deps,
                        keep_summaries=a.keep_summaries, interim_every_s=60.0 * a.interim_every).run_all(runs)
        except KeyboardInterrupt:  # the runs are stopped and their time kept (run_all)
            return 130
        log(f"runs finished in {time.time() - t0:.1f} s")
    if not a.no_report:
        import plots
        import report
        plots.make_all(out)
        report.write_report(out)
        log(f"report: {out / 'report.md'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
