"""OUT/timings.json from the runs' own timings (run_one.py writes
OUT/runs/NAME/study.timing.json when a run finishes): each run's wall and CPU
time, summed over the invocations that made it. A run without one (not made
here: a clone keeps only what git holds) keeps the entry it had."""
from __future__ import annotations

import json
import os
from pathlib import Path

TIMING_NAME = "study.timing.json"


def gather(out: Path, names: list[str]) -> dict:
    out = Path(out)
    path = out / "timings.json"
    timings = json.loads(path.read_text()) if path.exists() else {}
    timings.pop("_partial", None)  # the old runner's interrupted runs: run_one.py keeps them per run now
    for name in names:
        f = out / "runs" / name / TIMING_NAME
        try:
            t = json.loads(f.read_text())
        except (OSError, ValueError):
            continue
        if "wall_s" in t:
            timings[name] = {"wall_s": t["wall_s"], "cpu_s": t["cpu_s"], "resumed": t.get("resumed", False)}
    tmp = path.with_name("timings.json.tmp")
    tmp.write_text(json.dumps(timings, indent=1, sort_keys=True) + "\n")
    os.replace(tmp, path)
    return timings
