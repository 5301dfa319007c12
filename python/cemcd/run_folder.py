"""A run folder written by `cemcd run` (or cemcd.run_case) read as numpy arrays:
summary.json as a dict, series.csv and profile.csv as columns (float arrays,
empty cells NaN; the stage column as strings), bodies.csv and contacts.csv
likewise. Units are those of the files (docs/model.md: SI, per unit
thickness)."""
from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np

TEXT_COLUMNS = {"stage"}  # columns kept as strings


def read_columns(path: Path) -> dict[str, np.ndarray]:
    """A CSV file with a header as {column: array}: floats (empty cells NaN), TEXT_COLUMNS as str arrays."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader, [])
        rows = [r for r in reader if len(r) == len(header)]
    out: dict[str, np.ndarray] = {}
    for k, name in enumerate(header):
        cells = [r[k] for r in rows]
        if name in TEXT_COLUMNS:
            out[name] = np.array(cells, dtype=str)
        else:
            out[name] = np.array([float(c) if c != "" else np.nan for c in cells], dtype=float)
    return out


class RunFolder:
    """A finished run: `summary` (dict), `series`, `profile`, `bodies`, `contacts` (column dicts; {} when the
    folder has no such file). value(key) reads a number of the summary ({"value": v, "unit": u})."""

    def __init__(self, folder: str | Path):
        self.folder = Path(folder)
        summary = self.folder / "summary.json"
        if not summary.is_file():
            raise FileNotFoundError(f"{summary}: no summary.json (the run is not finished, or this is no run "
                                    "folder)")
        self.summary: dict = json.loads(summary.read_text())
        self._columns: dict[str, dict] = {}

    def _file(self, name: str) -> dict[str, np.ndarray]:
        if name not in self._columns:
            path = self.folder / name
            self._columns[name] = read_columns(path) if path.is_file() else {}
        return self._columns[name]

    @property
    def series(self) -> dict[str, np.ndarray]:
        """series.csv: one row per recorded step (step, time s, stage, sxx..syy Pa, p_star, q_star, gamma, ...)."""
        return self._file("series.csv")

    @property
    def profile(self) -> dict[str, np.ndarray]:
        """profile.csv: the layers of each displacement profile of the shear stages (gamma, y m, dx m, ...)."""
        return self._file("profile.csv")

    @property
    def bodies(self) -> dict[str, np.ndarray]:
        """bodies.csv: the disks at the end (id, x, y m, theta rad, velocities, r m)."""
        return self._file("bodies.csv")

    @property
    def contacts(self) -> dict[str, np.ndarray]:
        """contacts.csv: the contacts at the end (i, j, normal, point m, forces N/m, bonded)."""
        return self._file("contacts.csv")

    def stage_rows(self, kind: str) -> dict[str, np.ndarray]:
        """The series rows of the stages of this kind ("shear", "confine", ...)."""
        s = self.series
        if not s:
            return {}
        keep = s["stage"] == kind
        return {k: v[keep] for k, v in s.items()}

    def value(self, key: str, stage: int | None = None) -> float:
        """A number of summary.json (of stage entry `stage` when given); NaN when missing or null."""
        src = self.summary if stage is None else self.summary["stages"][stage]
        v = src.get(key)
        if isinstance(v, dict):
            v = v.get("value")
        return float("nan") if v is None else float(v)


def read_run(folder: str | Path) -> RunFolder:
    """The finished run in `folder` (FileNotFoundError if it has no summary.json)."""
    return RunFolder(folder)
