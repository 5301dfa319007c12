"""Reading a study's results: OUT/study.json (the runs and their metadata),
OUT/runs/NAME/{summary.json, series.csv, profile.csv}. Used by plots.py and
report.py; stdlib + numpy.

A checkout holds of a run only what git holds: its summary.json, not its
series.csv or profile.csv (hundreds of MB at the paper's scale). So that a
redraw there keeps the curves the figures had, a done run without them is
read from the rows the previous drawing wrote for it in OUT/figures/ (the
CSV beside each figure, snapshotted when the Study is opened, before a redraw
overwrites it); `carried` lists the runs read that way."""
from __future__ import annotations

import csv
import hashlib
import json
import math
from pathlib import Path

import numpy as np


def fingerprint(out: Path, deps: dict[str, list[str]], name: str, cache: dict[str, str]) -> str:
    """sha256 of a run's case text (OUT/cases/NAME.toml) and of its sources' fingerprints: what its results
    depend on (run_one.py stamps it into runs/NAME/study.fingerprint when the run finishes)."""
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
        # The figure CSVs as they are now (see the module's doc): raw text, parsed when first needed.
        self._figure_text = {f: (self.out / "figures" / f"{f}.csv").read_text()
                             for f in CARRIED_FIGURES if (self.out / "figures" / f"{f}.csv").exists()}
        self._figure_rows: dict = {}
        self.carried: set[str] = set()

    # --- rows of the previous drawing (runs whose series.csv / profile.csv this checkout lacks) ---
    def figure_rows(self, figure: str, name: str) -> list[dict]:
        """The rows of run `name` in OUT/figures/`figure`.csv as it was when the Study was opened."""
        if figure not in self._figure_rows:
            by_run: dict = {}
            text = self._figure_text.get(figure)
            if text:
                for r in csv.DictReader(text.splitlines()):
                    by_run.setdefault(r["run"], []).append(r)
            self._figure_rows[figure] = by_run
        return self._figure_rows[figure].get(name, [])

    def carried_rows(self, figures, name: str) -> list[dict]:
        """The rows of a done run `name` in the first of `figures` that has any (marked carried)."""
        if not self.done(name):
            return []
        for fig in figures:
            rows = self.figure_rows(fig, name)
            if rows:
                self.carried.add(name)
                return rows
        return []

    def _carried_columns(self, figures, name: str) -> dict:
        """Columns (float arrays) of carried_rows()."""
        rows = self.carried_rows(figures, name)
        return {k: np.array([_num(r[k]) for r in rows]) for k in rows[0]
                if k not in ("run", "material", "rupture")} if rows else {}

    def has_file(self, name: str, file: str) -> bool:
        return (self.out / "runs" / name / file).exists()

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
        case's now (a case changed and the run not yet re-run). git holds the stamps beside the summaries, so a
        clone tells them too; a run without a stamp (none is committed without one) is taken
        as it is."""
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
                        cols[k] = np.array([_num(r[k]) for r in rows])
        elif stage_kind in (None, "shear"):
            # The figures keep the shear rows only (of the yield and steady tests).
            cols = self._carried_columns(SHEAR_CURVE_FIGURES, name)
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
                out[g] = {k: np.array([_num(r[k]) for r in sel]) for k in sel[0].keys()}
        else:
            # Fig. 15 keeps the last profile only.
            last = self._carried_columns(["fig15_profiles"], name)
            if last:
                last["layer"] = np.arange(len(last["gamma"]), dtype=float)
                out[float(last["gamma"][-1])] = last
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


# The figure CSVs a run's curves can be read back from (plots.py writes them): the shear rows of the yield
# tests (Fig. 11), of the steady shears (Fig. 13) and of the rupture-measure comparison, the last profile
# (Fig. 15), and the band thickness of the displacement increments (Fig. 16), which needs every profile.
SHEAR_CURVE_FIGURES = ["fig11_yield_tests", "fig13_steady_state", "steady_rupture_measures"]
CARRIED_FIGURES = SHEAR_CURVE_FIGURES + ["fig15_profiles", "fig16_band_thickness"]


def _num(x) -> float:
    """A CSV cell as a number (empty: nan)."""
    return float(x) if x not in ("", None) else math.nan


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
