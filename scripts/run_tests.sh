#!/usr/bin/env bash
# Sets everything up and runs every test: GoogleTest through ctest, the Python
# tests (the module cemcd, the study workflow on a tiny study), the Slurm
# study test (tests/slurm/run.sh: a single-node Slurm cluster on this
# machine, or a loud note why it cannot run one), the reliability checks
# (scripts/reliability_checks.sh: an ASan + UBSan build of the unit, CLI and
# fast physics tests, a fuzz smoke run), then the YADE tests
# (tests/yade/run_all.sh: the Debian 13 chroot with
# packaged YADE 2025.2.0 is set up idempotently, the plugin built, layout
# guard, plugin checks and the three cross-checks). Exit status non-zero if
# anything fails.
#   CEMCD_SKIP_YADE=1         skip the YADE part (said loudly; for a quick local run)
#   CEMCD_SKIP_RELIABILITY=1  skip the sanitizer build and the fuzz run (said loudly)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$here/build"
t0=$(date +%s)
"$here/scripts/setup.sh" "$build"
export OMP_WAIT_POLICY=PASSIVE
ctest --test-dir "$build" --output-on-failure -j"$(nproc)"
tp=$(date +%s)
/usr/bin/python3 -m pytest -q "$here/tests/python" "$here/reference"
ts=$(date +%s)
echo "run_tests: Python tests passed ($(( ts - tp )) s)"
bash "$here/tests/slurm/run.sh"
t1=$(date +%s)
echo "run_tests: Slurm study test done ($(( t1 - ts )) s)"
echo "run_tests: standalone tests passed ($(( t1 - t0 )) s)"
if [ -n "${CEMCD_SKIP_RELIABILITY:-}" ]; then
  echo "run_tests: *** sanitizer build and fuzz run SKIPPED (CEMCD_SKIP_RELIABILITY is set) ***"
else
  bash "$here/scripts/reliability_checks.sh"
  echo "run_tests: reliability checks passed ($(( $(date +%s) - t1 )) s)"
fi

if [ -n "${CEMCD_SKIP_YADE:-}" ]; then
  echo "run_tests: *** YADE tests SKIPPED (CEMCD_SKIP_YADE is set) ***"
  exit 0
fi
# The YADE chroot needs root, mount namespaces and bind mounts. Probe exactly
# that, and nothing else, before starting: a machine that cannot do it (an
# unprivileged container) is reported, not mistaken for a failing plugin.
probe="$(mktemp -d)"
if [ "$(id -u)" != 0 ] || ! unshare --mount --propagation private -- \
     sh -c "mkdir -p '$probe/a' '$probe/b' && mount --bind '$probe/a' '$probe/b'" 2>/dev/null; then
  rm -rf "$probe"
  echo "run_tests: *** YADE tests NOT RUN: this machine does not allow root bind mounts in a mount namespace ***"
  exit 0
fi
rm -rf "$probe"
bash "$here/tests/yade/run_all.sh"
echo "run_tests: all tests passed ($(( $(date +%s) - t0 )) s)"
