#!/usr/bin/env bash
# The reliability checks of CI (docs/reliability.md), run by run_tests.sh
# after the standard tests:
#  1. a clang build with AddressSanitizer + UndefinedBehaviorSanitizer
#     (build-asan/; -O1, aborting on the first report) of the unit, CLI and
#     fast physics tests, the fuzz corpus and regressions replayed; any
#     report fails it, also one from a child process whose exit status a
#     test would accept (reports go to build-asan/sanitizer-reports/);
#  2. a fuzz smoke run: each libFuzzer target for CEMCD_FUZZ_SECONDS
#     (default 20) from the committed corpus; a finding fails it and is left
#     in build-asan/fuzz-findings/ (keep it in tests/fuzz/regressions/TARGET/).
# Usage: scripts/reliability_checks.sh    (after scripts/setup.sh, which installs clang)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$here/build-asan"
seconds="${CEMCD_FUZZ_SECONDS:-20}"
t0=$(date +%s)

CXX=clang++ CC=clang cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only" -DCEMCD_SANITIZE=ON -DCEMCD_FUZZ=ON \
  -DCEMCD_BUILD_BENCH=OFF -DCEMCD_BUILD_PYTHON=OFF >/dev/null
cmake --build "$build" -j"$(nproc)" 2>&1 | grep -E "error|warning" || true
for f in standalone/cemcd tests/test_cli tests/fuzz/fuzz_case_file tests/fuzz/fuzz_checkpoint; do
  test -x "$build/$f" || { echo "reliability: sanitizer build failed ($f missing)" >&2; exit 1; }
done
t1=$(date +%s)
echo "reliability: sanitizer build ($(( t1 - t0 )) s)"

# 1. The tests under the sanitizers. Left out: the paper trends and the drift
# studies (minutes each at -O1 with ASan), the solver-method comparisons
# (their convergence budgets are tuned on gcc's bits) and two of the four
# whole-protocol reruns (determinism and kill -9: the other two keep the
# checkpoint and resume paths under the sanitizers; 50 s saved).
reports="$build/sanitizer-reports"
rm -rf "$reports" && mkdir -p "$reports"
export LSAN_OPTIONS="suppressions=$here/tests/fuzz/lsan.supp:print_suppressions=0"
export OMP_WAIT_POLICY=PASSIVE
ASAN_OPTIONS="detect_leaks=1:log_path=$reports/asan" UBSAN_OPTIONS="print_stacktrace=1:log_path=$reports/ubsan" \
  ctest --test-dir "$build" --output-on-failure -j"$(nproc)" \
  -E '^(PaperTrends|Drift|Solvers)\.|^cli_protocol\.(SameCaseTwiceIsByteIdentical|KillAndResumeGivesTheSameBytes)$'
if [ -n "$(ls -A "$reports")" ]; then
  cat "$reports"/* >&2
  echo "reliability: FAILED: sanitizer reports in $reports" >&2
  exit 1
fi
t2=$(date +%s)
echo "reliability: tests under ASan + UBSan passed, no report ($(( t2 - t1 )) s)"

# 2. Fuzz smoke run, from a scratch copy of the committed corpus.
findings="$build/fuzz-findings"
rm -rf "$findings" && mkdir -p "$findings"
for target in case_file checkpoint; do
  work="$build/fuzz-corpus/$target"
  rm -rf "$work" && mkdir -p "$work"
  cp "$here/tests/fuzz/corpus/$target/"* "$work/"
  if ! "$build/tests/fuzz/fuzz_$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
       -artifact_prefix="$findings/$target-" -print_final_stats=1 "$work" >"$build/fuzz-$target.log" 2>&1; then
    tail -n 40 "$build/fuzz-$target.log" >&2
    echo "reliability: FAILED: fuzz_$target found an input that fails: $(ls "$findings")" >&2
    exit 1
  fi
  echo "reliability: fuzz_$target: $(grep -m1 '^stat::number_of_executed_units' "$build/fuzz-$target.log" | \
        awk '{print $2}') inputs in $seconds s, no finding"
done
echo "reliability: all passed ($(( $(date +%s) - t0 )) s)"
