"""scripts/studies/run_studies.py's Runner: what it re-runs. A fake `cemcd`
(a shell script that writes summary.json and series.csv and logs its call)
stands in for the program, so this is fast and checks only the bookkeeping:
a finished run is skipped; a changed case re-runs it and every run that starts
from it; results without series.csv (a fresh clone: only the summaries are
committed) are re-run; runs finished before fingerprints existed are adopted
unless their case is newer."""
import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts" / "studies"))

import studies  # noqa: E402
from run_studies import Runner  # noqa: E402

FAKE = """#!/bin/sh
# fake cemcd: run CASE --out DIR [--resume]
echo "$(basename "$2" .toml)" >> "$(dirname "$0")/calls.txt"
mkdir -p "$4"
echo '{}' > "$4/summary.json"
echo 'step' > "$4/series.csv"
"""


def make_study(tmp_path):
    fake = tmp_path / "cemcd"
    fake.write_text(FAKE)
    fake.chmod(0o755)
    out = tmp_path / "study"
    (out / "cases").mkdir(parents=True)
    for name, v in (("src", 1), ("test", 2), ("other", 3)):
        (out / "cases" / f"{name}.toml").write_text(f"# {name}\nx = {v}\n")
    runs = [studies.Run("src", "samples", {}), studies.Run("test", "k0", {}, ["src"]),
            studies.Run("other", "k0", {})]
    deps = {r.name: r.deps for r in runs}
    return fake, out, runs, deps


def calls(tmp_path):
    f = tmp_path / "calls.txt"
    names = f.read_text().split() if f.exists() else []
    f.unlink(missing_ok=True)
    return sorted(names)


def run(tmp_path, fake, out, runs, deps):
    """One invocation of the study: the runs it started."""
    assert Runner(fake, out, 2, deps).run_all(runs)
    return calls(tmp_path)


def test_reruns_what_changed_and_what_starts_from_it(tmp_path):
    fake, out, runs, deps = make_study(tmp_path)
    assert run(tmp_path, fake, out, runs, deps) == ["other", "src", "test"]
    assert run(tmp_path, fake, out, runs, deps) == []  # all done with the same cases
    (out / "cases" / "src.toml").write_text("# src\nx = 10\n")
    assert run(tmp_path, fake, out, runs, deps) == ["src", "test"]  # the changed one and the one that starts from it
    (out / "cases" / "test.toml").write_text("# test\nx = 20\n")
    assert run(tmp_path, fake, out, runs, deps) == ["test"]


def test_summary_without_series_is_rerun(tmp_path):
    fake, out, runs, deps = make_study(tmp_path)
    run(tmp_path, fake, out, runs, deps)
    (out / "runs" / "other" / "series.csv").unlink()
    assert run(tmp_path, fake, out, runs, deps) == ["other"]


def test_results_from_before_fingerprints(tmp_path):
    fake, out, runs, deps = make_study(tmp_path)
    run(tmp_path, fake, out, runs, deps)
    for r in runs:
        (out / "runs" / r.name / "study.fingerprint").unlink()
    # adopted: cases not newer than the summaries
    assert run(tmp_path, fake, out, runs, deps) == []
    for r in runs:
        (out / "runs" / r.name / "study.fingerprint").unlink()
    # a case edited after its run: re-run, and what starts from it
    t = (out / "runs" / "src" / "summary.json").stat().st_mtime
    os.utime(out / "cases" / "src.toml", (t + 10, t + 10))
    assert run(tmp_path, fake, out, runs, deps) == ["src", "test"]


def test_a_fresh_start_drops_the_time_of_an_earlier_case(tmp_path):
    # The time of an interrupted run is added when it continues (--resume) and ends; a run started afresh
    # (its case changed, no checkpoint of it) must not inherit it.
    import json
    fake, out, runs, deps = make_study(tmp_path)
    (out / "timings.json").write_text(json.dumps({"_partial": {"other": {"wall_s": 1000.0, "cpu_s": 900.0}}}))
    run(tmp_path, fake, out, runs, deps)
    t = json.loads((out / "timings.json").read_text())
    assert "other" not in t["_partial"] and t["other"]["cpu_s"] < 100 and not t["other"]["resumed"]


def run_keeping(tmp_path, fake, out, runs, deps):
    """One invocation with --keep-summaries: the runs it started."""
    assert Runner(fake, out, 2, deps, keep_summaries=True).run_all(runs)
    return calls(tmp_path)


def test_keep_summaries_runs_only_what_is_missing_or_changed(tmp_path):
    fake, out, runs, deps = make_study(tmp_path)
    run(tmp_path, fake, out, runs, deps)
    for r in runs:  # a clone: the committed summaries and fingerprints, no series
        (out / "runs" / r.name / "series.csv").unlink()
    assert run_keeping(tmp_path, fake, out, runs, deps) == []
    # without the option every run is made again for its series
    assert run(tmp_path, fake, out, runs, deps) == ["other", "src", "test"]
    for r in runs:
        (out / "runs" / r.name / "series.csv").unlink()
    # a changed case runs again; so does its source, whose final state it starts from
    (out / "cases" / "test.toml").write_text("# test\nx = 21\n")
    assert run_keeping(tmp_path, fake, out, runs, deps) == ["src", "test"]
    # a summary of another case (fingerprint mismatch) is not kept
    assert not (out / "runs" / "other" / "series.csv").exists()  # kept above, not run
    (out / "runs" / "other" / "study.fingerprint").write_text("0" * 64 + "\n")
    assert run_keeping(tmp_path, fake, out, runs, deps) == ["other"]
    # nor one without a fingerprint
    (out / "runs" / "other" / "series.csv").unlink()
    (out / "runs" / "other" / "study.fingerprint").unlink()
    assert run_keeping(tmp_path, fake, out, runs, deps) == ["other"]


def test_status_says_what_the_runner_will_do(tmp_path):
    # --status and the runner share one judgement (run_state.py): for each run, "done" (or a kept "summary
    # only") is exactly what the runner skips. The case that once split them: results from before
    # fingerprints, adopted by the runner only if the case is not newer than the summary.
    import status
    fake, out, runs, deps = make_study(tmp_path)
    run(tmp_path, fake, out, runs, deps)
    for r in runs:
        (out / "runs" / r.name / "study.fingerprint").unlink()
    t = (out / "runs" / "src" / "summary.json").stat().st_mtime
    os.utime(out / "cases" / "src.toml", (t + 10, t + 10))  # edited after its run
    states = {s.name: (s.state, s.note) for s in status.study_status(out, [r.name for r in runs], deps)}
    assert states == {"src": ("stale", ""), "test": ("stale", ""), "other": ("done", "from before fingerprints")}
    assert not (out / "runs" / "other" / "study.fingerprint").exists()  # --status adopts nothing
    assert run(tmp_path, fake, out, runs, deps) == ["src", "test"]
    assert (out / "runs" / "other" / "study.fingerprint").exists()  # the runner adopted it
    # a clone's summary without series: kept with --keep-summaries only if it carries its fingerprint
    for r in runs:
        (out / "runs" / r.name / "series.csv").unlink()
    (out / "runs" / "other" / "study.fingerprint").unlink()
    states = {s.name: s for s in status.study_status(out, [r.name for r in runs], deps)}
    assert {n: s.state for n, s in states.items()} == {n: "summary only" for n in ("src", "test", "other")}
    assert states["other"].note.startswith("without its fingerprint") and states["src"].note == ""
    assert run_keeping(tmp_path, fake, out, runs, deps) == ["other"]


SLOW_FAKE = FAKE.replace("mkdir -p", "sleep 1.5\nmkdir -p")


def test_interim_figures_are_redrawn_while_a_steady_shear_runs(tmp_path, capsys):
    import json
    fake, out, runs, deps = make_study(tmp_path)
    fake.write_text(SLOW_FAKE)
    runs = [studies.Run("src", "samples", {}), studies.Run("test", "steady", {}, ["src"]),
            studies.Run("other", "k0", {})]
    # no study.json yet: the drawing fails, is logged, and the runs go on
    assert Runner(fake, out, 2, deps, interim_every_s=0.2).run_all(runs)
    assert "interim figures not drawn" in capsys.readouterr().out
    assert not (out / "interim").exists()
    (out / "study.json").write_text(json.dumps({"scale": "small", "runs": [
        {"name": r.name, "study": r.study, "deps": r.deps, "meta": {"material": "cem", "sigma_star": 0.02}}
        for r in runs]}))
    (out / "cases" / "test.toml").write_text("# test\nx = 22\n")  # so that the steady shear runs again
    assert Runner(fake, out, 2, deps, interim_every_s=0.2).run_all(runs)
    assert "interim figures redrawn" in capsys.readouterr().out
    assert (out / "interim" / "steady_shears.png").stat().st_size > 1000
    # never while no steady shear runs, nor with 0
    (out / "interim" / "steady_shears.png").unlink()
    (out / "cases" / "other.toml").write_text("# other\nx = 23\n")
    assert Runner(fake, out, 2, deps, interim_every_s=0.2).run_all(runs)
    (out / "cases" / "test.toml").write_text("# test\nx = 24\n")
    assert Runner(fake, out, 2, deps, interim_every_s=0.0).run_all(runs)
    assert not (out / "interim" / "steady_shears.png").exists()
    assert calls(tmp_path) == ["other", "other", "src", "test", "test", "test"]
