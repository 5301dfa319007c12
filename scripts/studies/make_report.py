#!/usr/bin/python3
"""The figures (OUT/figures/, plots.py) and the report (OUT/report.md,
report.py) of a study folder: the workflow's final rule (workflow/Snakefile).

    make_report.py OUT
"""
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import plots  # noqa: E402
import report  # noqa: E402


def main(argv=None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    out = Path(args[0])
    plots.make_all(out)
    print(f"make_report: {report.write_report(out)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
