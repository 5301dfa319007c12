#!/usr/bin/env bash
# The main command: installs what is needed and builds (scripts/setup.sh), then
# runs the small-scale studies of the paper (Figs. 8-19 and a convergence
# study) through the Snakemake workflow (workflow/Snakefile, 2 runs at once)
# into results/small/, with the figures and results/small/report.md.
# Resumable: run it again after an interruption (finished runs are kept,
# unfinished ones continue from their checkpoint).
# Usage: scripts/run_main.sh [extra run_studies.py options, e.g. --jobs 4, or -- SNAKEMAKE OPTIONS]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
bash scripts/setup.sh
start=$(date +%s)
/usr/bin/python3 scripts/studies/run_studies.py --scale small --jobs 2 --out results/small "$@"
echo "run_main: study took $(( $(date +%s) - start )) s (wall clock)"
echo "run_main: report: $here/results/small/report.md (figures in results/small/figures/)"
