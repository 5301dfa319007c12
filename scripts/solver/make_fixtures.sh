#!/usr/bin/env bash
# Makes the solver fixtures (reference/solver/README.md): for each number of
# disks N, the cemented and the cohesionless sample (aggregated, densified at
# sigma* = 0.01), then three runs from them, each stopped where a solver
# meets a different problem: cem_peak (gamma 0.004, before the peak), cem_break
# (gamma 0.03, bonds breaking), coh_steady (cohesionless, gamma 0.3). Each
# fixture is the final checkpoint of its run: `cemcd bench --state` solves
# the step that follows it. The same binary gives the same bytes (the runs
# pin their solver settings). Work folders go to WORK.
# At 10,000 disks the cohesionless shear to gamma 0.3 runs at tol 1e-4 /
# tol_max 1e-2 (about 20 min instead of ~3 h at the studies' 1e-5; the
# fixture is a state of that run, and its reference is computed from it).
#   scripts/solver/make_fixtures.sh [BUILD] [N ...]      (default: build, 400 2500)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="$(cd "${1:-$here/build}" && pwd)"
shift || true
sizes=("$@")
((${#sizes[@]})) || sizes=(400 2500)
cemcd="$build/standalone/cemcd"
cases="$here/reference/solver/cases"
work="${WORK:-$build/solver-fixtures}"
mkdir -p "$work"
work="$(cd "$work" && pwd)"
dest="$here/reference/solver/fixtures"
mkdir -p "$work" "$dest"
run() {  # NAME CASE [--set ...]: skipped if its output is complete
  local out="$1" case="$2"
  shift 2
  if [ -f "$out/summary.json" ]; then echo "make_fixtures: $(basename "$out") done already"; return; fi
  echo "make_fixtures: $(basename "$(dirname "$out")")/$(basename "$out") ($(date +%T))"
  local resume=()
  [ -f "$out/checkpoint.bin" ] && resume=(--resume)
  "$cemcd" run "$case" --out "$out" "$@" "${resume[@]}"
}
for n in "${sizes[@]}"; do
  w="$work/N$n"
  mkdir -p "$w"
  for mat in cem coh; do
    run "$w/sample_$mat" "$cases/sample_$mat.toml" --set "sample.n=$n"
  done
  for f in cem_peak cem_break coh_steady; do
    mat="${f%%_*}"
    loose=()
    [ "$f" = coh_steady ] && [ "$n" -ge 10000 ] && loose=(--set solver.tol=1e-4 --set solver.tol_max=1e-2)
    run "$w/$f" "$cases/$f.toml" --set "sample.from=$w/sample_$mat" "${loose[@]}"
    mkdir -p "$dest/${f}_$n"
    cp "$w/$f/checkpoint.bin" "$dest/${f}_$n/state.bin"
  done
done
echo "make_fixtures: done (${sizes[*]})"
