#!/usr/bin/env bash
# The Slurm study test (tests/slurm/test_slurm_study.py) on a single-node
# cluster of this machine (local_cluster.sh), stopped again at the end. A
# machine that cannot run the daemons is reported loudly, with the reason,
# and the test is not counted as passed. Exit status: pytest's, or 0 when
# the cluster cannot start (said so).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
dir="$(mktemp -d /tmp/cemcd-slurm.XXXXXX)"
cleanup() { bash "$here/local_cluster.sh" stop "$dir" || true; rm -rf "$dir"; }
trap cleanup EXIT
if ! reason="$(bash "$here/local_cluster.sh" start "$dir" 2>&1)"; then
  echo "run_tests: *** Slurm study test NOT RUN: this machine cannot run a single-node Slurm cluster: ${reason} ***"
  exit 0
fi
echo "$reason"
export SLURM_CONF="$dir/slurm.conf"
/usr/bin/python3 -m pytest -q -rs "$here"
