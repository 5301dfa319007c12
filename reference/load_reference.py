"""Load and validate the paper's reference values (stdlib only).

    from load_reference import load, get
    ref = load()                       # dict: id -> entry
    get("inertia_I_sigma_0p02")["value"]   # 0.0006

`python3 reference/load_reference.py [PATH]` validates the file and prints a
count per group. See reference/README.md for the meaning of the fields.
"""

import json
import math
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_PATH = os.path.join(HERE, "paper_values.json")
OPEN_PATH = os.path.join(HERE, "open_choices.json")

KINDS = ("exact", "approximate", "bound", "qualitative")
ROLES = ("input", "target", "definition", "context")
GROUPS = ("table1", "model", "construction", "densification", "shear", "k0",
          "yield", "steady", "band", "inertia", "compactness")
REQUIRED = ("id", "quantity", "value", "unit", "kind", "conditions", "source",
            "how_read", "check")
OPTIONAL = ("tolerance", "tolerance_note", "min", "max", "role", "derived",
            "notes", "verdict")
# "verdict": how report.py judges the entry: criterion (text), and where the
# criterion has a number, tolerance (in unit, or a fraction when relative)
# with a note on where it comes from.
VERDICT_FIELDS = ("criterion", "tolerance", "relative", "note")
OPEN_REQUIRED = ("id", "topic", "paper_says", "issue", "spec_choice",
                 "spec_section", "related_entries")
ID_RE = re.compile(r"^[a-z][a-z0-9]*(_[a-z0-9]+)*$")

_cache = {}


def _read_list(path):
    with open(path, encoding="utf-8") as f:
        data = json.load(f)
    if isinstance(data, dict) and "entries" in data:  # tolerate a wrapper
        data = data["entries"]
    if not isinstance(data, list):
        raise ValueError("%s: top level must be a list of entries" % path)
    return data


def load(path=None):
    """Return {id: entry} for paper_values.json (or PATH). Cached per path."""
    path = os.path.abspath(path or DEFAULT_PATH)
    if path not in _cache:
        entries = _read_list(path)
        out = {}
        for e in entries:
            out[e["id"]] = e
        _cache[path] = out
    return _cache[path]


def get(id, path=None):
    """Return the entry with this id; KeyError if absent."""
    ref = load(path)
    if id not in ref:
        raise KeyError("no reference entry %r" % id)
    return ref[id]


def load_open(path=None):
    """Return {id: item} for open_choices.json (paper inconsistencies/gaps)."""
    return {o["id"]: o for o in _read_list(path or OPEN_PATH)}


def group(id):
    return id.split("_", 1)[0]


def _is_number(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def _numbers(x):
    """Yield every leaf of a number or (nested) list; raise on other types."""
    if isinstance(x, list):
        for y in x:
            yield from _numbers(y)
    elif _is_number(x):
        yield x
    else:
        raise TypeError("not a number or list of numbers: %r" % (x,))


def validate(path=None, open_path=None):
    """Return a list of error strings (empty when the files are valid)."""
    errors = []
    entries = _read_list(os.path.abspath(path or DEFAULT_PATH))
    seen = set()
    for i, e in enumerate(entries):
        where = "entry %d (%s)" % (i, e.get("id", "?") if isinstance(e, dict) else "?")
        if not isinstance(e, dict):
            errors.append("%s: not an object" % where)
            continue
        for k in REQUIRED:
            if k not in e:
                errors.append("%s: missing field %r" % (where, k))
        for k in e:
            if k not in REQUIRED and k not in OPTIONAL:
                errors.append("%s: unknown field %r" % (where, k))
        id_ = e.get("id")
        if not isinstance(id_, str) or not ID_RE.match(id_):
            errors.append("%s: id not snake_case" % where)
        else:
            if id_ in seen:
                errors.append("%s: duplicate id" % where)
            seen.add(id_)
            if group(id_) not in GROUPS:
                errors.append("%s: unknown group prefix %r" % (where, group(id_)))
        kind = e.get("kind")
        if kind not in KINDS:
            errors.append("%s: kind %r not in %s" % (where, kind, KINDS))
        if "role" in e and e["role"] not in ROLES:
            errors.append("%s: role %r not in %s" % (where, e["role"], ROLES))
        for k in ("quantity", "source", "how_read", "check"):
            if k in e and (not isinstance(e[k], str) or not e[k].strip()):
                errors.append("%s: %s must be a non-empty string" % (where, k))
        if not isinstance(e.get("conditions", {}), dict):
            errors.append("%s: conditions must be an object" % where)
        for k in ("value", "tolerance", "min", "max"):
            if k not in e or (k == "value" and e[k] is None):
                continue
            try:
                for x in _numbers(e[k]):
                    if not math.isfinite(x):
                        errors.append("%s: %s not finite" % (where, k))
            except TypeError as exc:
                errors.append("%s: %s: %s" % (where, k, exc))
        value = e.get("value")
        if kind == "qualitative":
            if value is not None:
                errors.append("%s: qualitative entry must have value null" % where)
        elif kind in KINDS:
            if value is None:
                errors.append("%s: %s entry needs a value" % (where, kind))
            if not isinstance(e.get("unit"), str) or not e.get("unit"):
                errors.append("%s: %s entry needs a unit" % (where, kind))
        if kind == "bound" and "min" not in e and "max" not in e:
            errors.append("%s: bound entry needs min and/or max" % where)
        if kind == "approximate" and not any(k in e for k in ("tolerance", "min", "max")):
            errors.append("%s: approximate entry needs tolerance or min/max" % where)
        v = e.get("verdict")
        if v is not None:
            if not isinstance(v, dict) or not isinstance(v.get("criterion"), str) or not v["criterion"].strip():
                errors.append("%s: verdict needs a criterion (text)" % where)
            else:
                for k in v:
                    if k not in VERDICT_FIELDS:
                        errors.append("%s: verdict: unknown field %r" % (where, k))
                if "tolerance" in v and not (_is_number(v["tolerance"]) and v["tolerance"] >= 0):
                    errors.append("%s: verdict tolerance must be a number >= 0" % where)
                if "relative" in v and not isinstance(v["relative"], bool):
                    errors.append("%s: verdict relative must be true or false" % where)
        if "tolerance" in e and _is_number(e["tolerance"]) and e["tolerance"] < 0:
            errors.append("%s: negative tolerance" % where)
        if _is_number(e.get("min")) and _is_number(e.get("max")) and e["min"] > e["max"]:
            errors.append("%s: min > max" % where)
        if _is_number(value):
            if _is_number(e.get("min")) and value < e["min"]:
                errors.append("%s: value below min" % where)
            if _is_number(e.get("max")) and value > e["max"]:
                errors.append("%s: value above max" % where)
    # open choices: fields present, ids unique, related entries exist
    op = open_path or OPEN_PATH
    if os.path.exists(op):
        oseen = set()
        for i, o in enumerate(_read_list(op)):
            where = "open item %d (%s)" % (i, o.get("id", "?"))
            for k in OPEN_REQUIRED:
                if k not in o:
                    errors.append("%s: missing field %r" % (where, k))
            if o.get("id") in oseen:
                errors.append("%s: duplicate id" % where)
            oseen.add(o.get("id"))
            for r in o.get("related_entries", []):
                if r not in seen:
                    errors.append("%s: related entry %r does not exist" % (where, r))
    return errors


def main(argv):
    path = argv[1] if len(argv) > 1 else None
    errors = validate(path)
    if errors:
        for msg in errors:
            print("error:", msg, file=sys.stderr)
        print("%d error(s)" % len(errors), file=sys.stderr)
        return 1
    ref = load(path)
    counts = {}
    for id_ in ref:
        counts[group(id_)] = counts.get(group(id_), 0) + 1
    kinds = {}
    for e in ref.values():
        kinds[e["kind"]] = kinds.get(e["kind"], 0) + 1
    print("%d entries valid (%s)" % (len(ref), os.path.relpath(path or DEFAULT_PATH)))
    print("  groups: " + ", ".join("%s=%d" % (g, counts[g]) for g in GROUPS if g in counts))
    print("  kinds:  " + ", ".join("%s=%d" % (k, kinds[k]) for k in KINDS if k in kinds))
    if os.path.exists(OPEN_PATH):
        print("%d open choices / inconsistencies (%s)" % (len(load_open()), os.path.relpath(OPEN_PATH)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
