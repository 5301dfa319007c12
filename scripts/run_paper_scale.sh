#!/usr/bin/env bash
# The studies at the paper's scale (10000 disks, gamma_max 2.5 for the steady
# tests, the full sigma* lists) into results/paper-study/ through the
# Snakemake workflow (docs/cluster.md): ~107 CPU-hours. Started in the
# background with nohup, logging to results/paper-study.log; follow it with
# `tail -f results/paper-study.log`, or see where each run stands with
# `/usr/bin/python3 scripts/studies/run_studies.py --scale paper --out results/paper-study --status`.
# Resumable: if it is stopped, the same command continues it (finished runs
# are kept, unfinished ones continue from their checkpoint).
# A run is made when one of its outputs (summary.json, series.csv,
# study.fingerprint) is missing or older than its case or sources: a clone,
# which holds only the summaries, would make every run again. So this first
# asks Snakemake what it would make and, if that is more than the report,
# says so and stops unless given --yes.
# On a Slurm cluster: add --slurm (one job per run; workflow/profiles/slurm).
# Usage: scripts/run_paper_scale.sh [--yes] [--jobs N] [--slurm] [other run_studies.py options]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
yes=0
args=()
for a in "$@"; do
  if [ "$a" = "--yes" ]; then yes=1; else args+=("$a"); fi
done
bash scripts/setup.sh
mkdir -p results
study=(/usr/bin/python3 scripts/studies/run_studies.py --scale paper --jobs 2 --out results/paper-study)
runs="$("${study[@]}" "${args[@]}" --dry-run 2>&1 | awk '$1 == "total" {exit} $1 ~ /^(sample|test|steady|convergence)$/ {n += $2} END {print n + 0}')"
if [ "$runs" -gt 0 ] && [ "$yes" != 1 ]; then
  echo "run_paper_scale: $runs runs would be made (see: ${study[*]} --dry-run); run again with --yes to start them" >&2
  exit 1
fi
nohup "${study[@]}" "${args[@]}" >> results/paper-study.log 2>&1 &
echo "run_paper_scale: started (pid $!, $runs runs to make); log: results/paper-study.log; report at the end: results/paper-study/report.md"
