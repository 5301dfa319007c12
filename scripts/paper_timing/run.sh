#!/usr/bin/env bash
# The paper-scale timing (issue: a 10,000-disk shear test to gamma = 2.5 at
# sigma* = 0.02 within 30 min on this 2-core machine): builds the sample, then
# shears it, each run in OUT/{construct,shear} with its log; resumable (re-run
# the same command: finished runs are kept, the others go on from their
# checkpoint). A time limit per run (seconds; default none) stops a run
# (SIGTERM; it can be resumed) so that the rate can be measured without the
# whole run: the summary prints steps/s and extrapolates.
#   scripts/paper_timing/run.sh [OUT=results/paper-timing] [SHEAR_LIMIT_S]
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
out="$(realpath -m "${1:-$repo/results/paper-timing}")"; limit="${2:-0}"
exe="${CEMCD:-$repo/build/standalone/cemcd}"
mkdir -p "$out"
run() { # run NAME LIMIT
  local name="$1" lim="$2" resume=()
  [ -f "$out/$name/summary.json" ] && { echo "$name: done already"; return 0; }
  [ -f "$out/$name/checkpoint.bin" ] && resume=(--resume)
  cp "$here/$name.toml" "$out/$name.toml"
  local t0; t0=$(date +%s)
  if [ "$lim" != 0 ]; then
    timeout -s TERM "$lim" "$exe" run "$out/$name.toml" --out "$out/$name" "${resume[@]}" >>"$out/$name.log" 2>&1
  else
    "$exe" run "$out/$name.toml" --out "$out/$name" "${resume[@]}" >>"$out/$name.log" 2>&1
  fi
  local rc=$?
  echo "$name: rc $rc after $(( $(date +%s) - t0 )) s wall (log $name.log beside this file)" | tee -a "$out/timing.txt"
  return $rc
}
run construct 0 || exit 1
run shear "$limit"
exit 0
