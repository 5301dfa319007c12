"""The report's verdicts: what the paper states and the tolerance a claim is
judged with, both read from reference/paper_values.json (an entry's
"verdict": criterion, tolerance, relative, note; else its own tolerance),
and the verdict line, which prints the criterion and its tolerance beside
the numbers. A verdict is None (not decidable here) when a number it needs
is missing."""
from __future__ import annotations

import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "reference"))

from load_reference import load  # noqa: E402

TAGS = {True: "**agrees**", False: "**does not agree**", None: "**not decidable here**"}


def f(x, p=3) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "n/a"
    return f"{x:.{p}g}"


class Ref:
    """reference/paper_values.json: values, quotes and the verdicts' tolerances."""

    def __init__(self, path=None):
        self.d = load(path)

    def value(self, id):
        return self.d[id]["value"]

    def quote(self, id) -> str:
        e = self.d[id]
        v = e["value"]
        vs = "" if v is None else f" = {v}"
        return f"{e['quantity']}{vs} ({e['source']})"

    def tol(self, id) -> float:
        """The tolerance a claim is judged with: the entry's verdict tolerance, else its own; nan if none."""
        e = self.d[id]
        t = e.get("verdict", {}).get("tolerance", e.get("tolerance"))
        return float(t) if t is not None else math.nan

    def relative(self, id) -> bool:
        return bool(self.d[id].get("verdict", {}).get("relative", False))

    def criterion(self, id) -> str:
        """The criterion as printed beside a verdict: its text, tolerance and where the tolerance comes from."""
        e = self.d[id]
        v = e.get("verdict", {})
        text = v.get("criterion") or e["check"]
        t = self.tol(id)
        parts = [text]
        if t == t:
            parts.append(f"tolerance {f(t)}{' (relative)' if self.relative(id) else ''}")
        note = v.get("note") or e.get("tolerance_note")
        if note and t == t:
            parts.append(note)
        return f"criterion (`{id}`): " + "; ".join(parts)

    def within(self, id, x: float, target: float) -> bool:
        """|x - target| within the entry's tolerance (a fraction of |target| when relative)."""
        t = self.tol(id)
        return abs(x - target) <= (t * abs(target) if self.relative(id) else t)


def judge(lines: list, R: Ref, id: str, ok, claim: str) -> None:
    """A verdict line: the tag, the claim with its numbers, then the criterion it was judged by."""
    lines.append(f"- {TAGS[ok]}: {claim} [{R.criterion(id)}]")


def holds_for_all(values, test):
    """Whether `test` holds for every value, as a verdict: None (not decidable) when there is none or one is
    nan (a run without the numbers it needs)."""
    values = list(values)
    if not values or any(v != v for v in values):
        return None
    return all(test(v) for v in values)


def holds_at_each(values: dict, test):
    """`holds_for_all` over {sigma*: value}, and the text that names where it fails ("; not at 0.08, 0.15"):
    the paper's claims cover several sigma* at once, and a failing verdict should say which."""
    ok = holds_for_all(values.values(), test)
    fails = [s for s, v in values.items() if v == v and not test(v)]
    return ok, (f"; not at {', '.join(f'{s:g}' for s in fails)}" if ok is False else "")


def non_increasing(values, slack: float) -> bool | None:
    """Whether a sequence never rises by more than `slack` from one value to the next (None with < 2)."""
    values = list(values)
    if len(values) < 2 or any(v != v for v in values):
        return None
    return all(b <= a + slack for a, b in zip(values, values[1:]))
