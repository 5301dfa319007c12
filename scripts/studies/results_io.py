"""Reading a study's results: OUT/study.json (the runs and their metadata),
OUT/runs/NAME/{summary.json, series.csv, profile.csv}. Used by plots.py and
report.py; stdlib + numpy."""
from __future__ import annotations

import csv
import hashlib
import json
import math
from pathlib import Path

import numpy as np


def fingerprint(out: Path, deps: dict[str, list[str]], name: str, cache: dict[str, str]) -> str:
    """sha256 of a run's case text (OUT/cases/NAME.toml) and of its sources' fingerprints: what its results
    depend on (run_studies.py stamps it into runs/NAME/study.fingerprint when the run finishes)."""
    if name not in cache:
        h = hashlib.sha256((Path(out) / "cases" / f"{name}.toml").read_bytes())
        for d in deps.get(name, []):
            h.update(fingerprint(out, deps, d, cache).encode())
        cache[name] = h.hexdigest()
    return cache[name]


class Study:
    def __init__(self, out: Path):
        self.out = Path(out)
        self.manifest = json.loads((self.out / "study.json").read_text())
        self.runs = {r["name"]: r for r in self.manifest["runs"]}
        self._summaries: dict = {}
        self._series: dict = {}
        self._profiles: dict = {}
        self._fp: dict[str, str] = {}
        self._deps = {r["name"]: r.get("deps", []) for r in self.manifest["runs"]}
        timings = self.out / "timings.json"
        self.timings = json.loads(timings.read_text()) if timings.exists() else {}

    # --- the runs ---
    def names(self, study: str, **meta) -> list[str]:
        """Runs of `study` whose metadata match `meta`, sorted by sigma*."""
        out = [n for n, r in self.runs.items() if r["study"] == study and
               all(r["meta"].get(k) == v for k, v in meta.items())]
        return sorted(out, key=lambda n: (self.runs[n]["meta"].get("sigma_star", 0.0), n))

    def meta(self, name: str) -> dict:
        return self.runs[name]["meta"]

    def stale(self, name: str) -> bool:
        """Results of another case or sample: the fingerprint stamped when the run finished differs from its
        case's now (a case changed and the run not yet re-run). A clone has no stamps: its summaries are taken
        as they are (the committed ones are those of the committed cases)."""
        stamp = self.out / "runs" / name / "study.fingerprint"
        if not stamp.exists() or not (self.out / "cases" / f"{name}.toml").exists():
            return False
        return stamp.read_text().strip() != fingerprint(self.out, self._deps, name, self._fp)

    def done(self, name: str) -> bool:
        return (self.out / "runs" / name / "summary.json").exists() and not self.stale(name)

    # --- summary.json ---
    def summary(self, name: str):
        if name not in self._summaries:
            p = self.out / "runs" / name / "summary.json"
            self._summaries[name] = json.loads(p.read_text()) if p.exists() else None
        return self._summaries[name]

    def stage(self, name: str, kind: str):
        """The last stage entry of `kind` of run `name` (None if the run is not done)."""
        s = self.summary(name)
        if not s:
            return None
        st = [x for x in s.get("stages", []) if x.get("kind") == kind]
        return st[-1] if st else None

    def value(self, name: str, kind: str, key: str) -> float:
        """A number of a stage entry ({"value": v, "unit": u}); nan when missing or null."""
        st = self.stage(name, kind)
        if not st or key not in st:
            return math.nan
        v = st[key]
        if isinstance(v, dict):
            v = v.get("value")
        return math.nan if v is None else float(v)

    def torn(self, name: str, kind: str) -> bool:
        """Whether that stage's sample tore apart under tension: flagged by cemcd (max_height_ratio), or, in
        runs made before the flag, a void ratio over 5 at its end."""
        st = self.stage(name, kind)
        if not st:
            return False
        return bool(st.get("torn", False)) or self.value(name, kind, "void_ratio") > 5

    # --- series.csv ---
    def series(self, name: str, stage_kind: str | None = None) -> dict:
        """Columns of series.csv as float arrays (empty cells: nan), 'stage' as strings;
        only the rows of `stage_kind` when given."""
        key = (name, stage_kind)
        if key in self._series:
            return self._series[key]
        p = self.out / "runs" / name / "series.csv"
        cols: dict = {}
        if p.exists():
            with open(p, newline="") as f:
                rows = list(csv.DictReader(f))
            if stage_kind:
                rows = [r for r in rows if r.get("stage") == stage_kind]
            if rows:
                for k in rows[0].keys():
                    if k == "stage":
                        cols[k] = [r[k] for r in rows]
                    else:
                        cols[k] = np.array([float(r[k]) if r[k] not in ("", None) else math.nan for r in rows])
        self._series[key] = cols
        return cols

    # --- profile.csv ---
    def profiles(self, name: str) -> dict:
        """Every profile of profile.csv: {gamma: {column: array over the layers}}, by increasing gamma."""
        if name in self._profiles:
            return self._profiles[name]
        p = self.out / "runs" / name / "profile.csv"
        out = {}
        if p.exists():
            with open(p, newline="") as f:
                rows = list(csv.DictReader(f))
            for g in sorted({float(r["gamma"]) for r in rows}):
                sel = [r for r in rows if float(r["gamma"]) == g]
                out[g] = {k: np.array([float(r[k]) if r[k] != "" else math.nan for r in sel]) for k in sel[0].keys()}
        self._profiles[name] = out
        return out

    def last_profile(self, name: str) -> dict:
        """The layers of the last profile of profile.csv (largest gamma)."""
        prof = self.profiles(name)
        if not prof:
            return {}
        last = max(prof)
        return prof[last] | {"gamma_end": last}

    def wall_s(self, name: str) -> float:
        t = self.timings.get(name)
        return float(t["wall_s"]) if isinstance(t, dict) else math.nan


def write_csv(path: Path, header: list[str], rows: list) -> None:
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for r in rows:
            w.writerow(["" if (isinstance(x, float) and math.isnan(x)) else x for x in r])


def mean_std(values) -> tuple[float, float, int]:
    v = np.array([x for x in values if not math.isnan(x)], dtype=float)
    if v.size == 0:
        return math.nan, math.nan, 0
    return float(v.mean()), float(v.std(ddof=1)) if v.size > 1 else 0.0, int(v.size)
