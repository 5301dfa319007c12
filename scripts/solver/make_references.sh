#!/usr/bin/env bash
# The reference solution of each fixture's next step (reference/solver/README.md):
# the proximal problem (solver.proximal_stiffness, default 1e6) solved from
# the step's warm start and again from zero impulses, as far as SWEEPS allow,
# by METHOD: nlgs_proximal (the default: proximal sweeps) or admm (6,000 ADMM
# iterations at its default settings, then proximal sweeps);
# `cemcd bench --make-reference` writes reference.bin (the warm-started
# solution) and reference.json (both residuals, the velocity agreement of
# the two, whether they met 1e-10 and 1e-8).
#   [METHOD=admm] scripts/solver/make_references.sh [BUILD] [FIXTURE_DIR ...]
# SWEEPS_400, SWEEPS_2500, SWEEPS_10000: sweep budgets per size (default
# 4e6, 1e6, 2.5e5; admm: 1e6, 3e5, 1e5).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$here/build}"
shift || true
dirs=("$@")
method="${METHOD:-nlgs_proximal}"
extra=()
[ "$method" = admm ] && extra=(--set solver.admm_iterations=6000 --set solver.check_every=100)
((${#dirs[@]})) || dirs=("$here"/reference/solver/fixtures/*/)
for d in "${dirs[@]}"; do
  d="${d%/}"
  n="${d##*_}"
  case "$n" in
    400) sweeps="${SWEEPS_400:-4000000}"; [ "$method" = admm ] && sweeps="${SWEEPS_400:-1000000}" ;;
    2500) sweeps="${SWEEPS_2500:-1000000}"; [ "$method" = admm ] && sweeps="${SWEEPS_2500:-300000}" ;;
    *) sweeps="${SWEEPS_10000:-250000}"; [ "$method" = admm ] && sweeps="${SWEEPS_10000:-100000}" ;;
  esac
  echo "make_references: $(basename "$d") ($method, $sweeps sweeps each, $(date +%T))"
  # the folder relative to the repository: reference.json names it so, whatever the checkout's path
  (cd "$here" && "$build/standalone/cemcd" bench --state "${d#"$here"/}" --make-reference --method "$method" \
    --set solver.tol=1e-13 --set solver.tol_max=1e-11 --set "solver.max_iter=$sweeps" \
    --set solver.check_every=1000 "${extra[@]}" --force-reference --record-ratio 1e9 --json >/dev/null)
  /usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print('  residual %.2e / %.2e, velocity agreement %.2e, stress agreement %.2e, ok %s' % (d['a']['residual'], d['b']['residual'], d['velocity_agreement'], d['stress_agreement'], d['ok']))" "$d/reference.json"
done
