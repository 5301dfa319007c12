"""scripts/yade/series_csv.py writes the cells of series.csv as the standalone
program does: every cell of a real cemcd series.csv, read back as a number,
is written to the same text (shortest round trip, "0" not "0.0", NaN empty)."""
import math
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts" / "yade"))

import series_csv  # noqa: E402

CEMCD = ROOT / "build" / "standalone" / "cemcd"

CASE = """
[sample]
n = 36
seed = 2
[[stage]]
kind = "aggregate"
max_time = 0.5
[[stage]]
kind = "densify"
sigma_star = 0.02
max_time = 0.5
"""


def test_cells_by_hand():
    c = series_csv.cell
    assert [c(True), c(False), c(7), c(0.0), c(-2.0), c(0.1), c(1e-05), c(float("nan")), c("shear")] == \
        ["1", "0", "7", "0", "-2", "0.1", "1e-05", "", "shear"]


@pytest.mark.skipif(not CEMCD.exists(), reason="cemcd not built (scripts/setup.sh)")
def test_cells_as_the_standalone_writes_them(tmp_path):
    (tmp_path / "c.toml").write_text(CASE)
    subprocess.run([str(CEMCD), "run", str(tmp_path / "c.toml"), "--out", str(tmp_path / "out")], check=True,
                   capture_output=True)
    lines = (tmp_path / "out" / "series.csv").read_text().splitlines()
    assert lines[0].split(",")[:len(series_csv.SERIES_COLUMNS)] == series_csv.SERIES_COLUMNS
    checked = 0
    for line in lines[1:]:
        for text in line.split(","):
            if text in ("", "aggregate", "densify"):
                continue
            value = int(text) if text.lstrip("-").isdigit() else float(text)
            assert series_csv.cell(value) == text, (value, text)
            checked += isinstance(value, float) and not math.isnan(value)
    assert checked > 20  # numbers, not just integers


def test_writer(tmp_path):
    w = series_csv.SeriesWriter(tmp_path / "sub" / "series.csv", ["extra"])
    row = {c: 1 for c in series_csv.SERIES_COLUMNS} | {"stage": "shear", "gamma": 0.5, "extra": float("nan")}
    w.add(row)
    w.close()
    text = (tmp_path / "sub" / "series.csv").read_text().splitlines()
    assert text[0] == ",".join(series_csv.SERIES_COLUMNS + ["extra"])
    assert text[1].split(",")[2:4] == ["shear", "0.5"] and text[1].endswith(",") and len(w.rows) == 1
