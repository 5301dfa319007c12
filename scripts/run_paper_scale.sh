#!/usr/bin/env bash
# The studies at the paper's scale (10000 disks, gamma_max 2.5 for the steady
# tests, the full sigma* lists) into results/paper-study/: many hours. Started
# in the background with nohup, logging to results/paper-study.log; follow it
# with `tail -f results/paper-study.log`. Resumable: if it is stopped, the
# same command continues it (finished runs are skipped, unfinished ones
# continue from their checkpoint with --resume).
# Usage: scripts/run_paper_scale.sh [--jobs N] [other run_studies.py options]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
bash scripts/setup.sh
mkdir -p results
nohup /usr/bin/python3 scripts/studies/run_studies.py --scale paper --jobs 2 --out results/paper-study "$@" \
  >> results/paper-study.log 2>&1 &
echo "run_paper_scale: started (pid $!); log: results/paper-study.log; report at the end: results/paper-study/report.md"
