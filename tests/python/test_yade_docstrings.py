"""The YADE attributes' docstrings quote the solver bounds as string literals
(YADE's attribute macro takes a literal, so they cannot be built from the
core's table, standalone/include/cemcd/types.hpp solver_bounds). This check
keeps them honest: every interval a CemcdEngine attribute's docstring quotes
("in (0, 2)", "in [0, 1]") must be the interval that `cemcd run --help`
prints for the same [solver] key, which the core's table writes. Host only:
reads yade_plugin/src/CemcdYade.hpp as text, needs no YADE."""
import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
CEMCD = ROOT / "build" / "standalone" / "cemcd"
HEADER = ROOT / "yade_plugin" / "src" / "CemcdYade.hpp"

# ((Type,name,default,,"docstring")) of YADE's attribute list.
ATTRIBUTE = re.compile(r'\(\((?:[\w:<>]+),(\w+),[^,]*,,"((?:[^"\\]|\\.)*)"\)\)')
INTERVAL = r"[\[(]-?[\d.e+]+, -?[\d.e+]+[\])]"


def snake(name: str) -> str:
    return re.sub(r"(?<!^)([A-Z])", lambda m: "_" + m.group(1).lower(), name)


def quoted_intervals() -> dict[str, str]:
    """YADE attribute -> the interval its docstring quotes after 'in '."""
    out = {}
    for name, doc in ATTRIBUTE.findall(HEADER.read_text()):
        m = re.search(r"\bin (" + INTERVAL + ")", doc)
        if m:
            out[name] = m.group(1)
    return out


def solver_help() -> dict[str, str]:
    """[solver] key -> the interval `cemcd run --help` prints, '' if none."""
    text = subprocess.run([str(CEMCD), "run", "--help"], capture_output=True, text=True, check=True,
                          timeout=60).stdout
    section = text[text.index("[solver]"):]
    section = section[:section.index("\n\n")]
    out = {}
    for line in section.splitlines()[1:]:
        key = line.split()[0]
        m = re.search(r"\(in (" + INTERVAL + r")\)\s*$", line)
        out[key] = m.group(1) if m else ""
    return out


def test_the_docstring_pattern_reads_the_header():
    # The regex must see the solver attributes at all, or the check below passes on nothing.
    names = [name for name, _ in ATTRIBUTE.findall(HEADER.read_text())]
    assert {"relax", "warmStart", "tol", "maxIter", "threads"} <= set(names), names
    assert {"relax", "warmStart"} <= set(quoted_intervals())


@pytest.mark.skipif(not CEMCD.exists(), reason="cemcd not built (scripts/setup.sh)")
def test_quoted_intervals_are_the_cores():
    help_bounds = solver_help()
    assert help_bounds.get("relax") == "(0, 2)", help_bounds  # the help's format, as this test reads it
    for name, quoted in quoted_intervals().items():
        key = snake(name)
        assert key in help_bounds, f"CemcdEngine.{name} quotes {quoted}, but there is no solver.{key}"
        assert quoted == help_bounds[key], (
            f"CemcdEngine.{name}'s docstring says in {quoted}; solver.{key} is in {help_bounds[key]} "
            "(yade_plugin/src/CemcdYade.hpp against types.hpp solver_bounds)")
