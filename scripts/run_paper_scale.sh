#!/usr/bin/env bash
# The studies at the paper's scale (10000 disks, gamma_max 2.5 for the steady
# tests, the full sigma* lists) into results/paper-study/: many hours. Started
# in the background with nohup, logging to results/paper-study.log; follow it
# with `tail -f results/paper-study.log`, or see where each run stands with
# `/usr/bin/python3 scripts/studies/run_studies.py --scale paper --out results/paper-study --status`.
# Resumable: if it is stopped, the same command continues it (finished runs
# are skipped, unfinished ones continue from their checkpoint with --resume).
# A stopped run's checkpoint lives in the (ignored) run folder, on this
# machine; it is never committed (an unfinished run stays off main).
# It keeps the committed summaries of the present cases (--keep-summaries:
# a run whose summary.json carries its case's fingerprint is not made again
# for its series.csv, which git does not hold), so it makes only the runs
# missing or changed; to make every run again, run run_studies.py without it.
# Usage: scripts/run_paper_scale.sh [--jobs N] [other run_studies.py options]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
bash scripts/setup.sh
mkdir -p results
nohup /usr/bin/python3 scripts/studies/run_studies.py --scale paper --jobs 2 --out results/paper-study --keep-summaries "$@" \
  >> results/paper-study.log 2>&1 &
echo "run_paper_scale: started (pid $!); log: results/paper-study.log; report at the end: results/paper-study/report.md"
