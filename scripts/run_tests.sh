#!/usr/bin/env bash
# Sets everything up and runs every test: GoogleTest through ctest, then the
# Python tests. Exit status non-zero if anything fails.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$here/build"
"$here/scripts/setup.sh" "$build"
export OMP_WAIT_POLICY=PASSIVE
ctest --test-dir "$build" --output-on-failure -j"$(nproc)"
/usr/bin/python3 -m pytest -q "$here/tests/python" "$here/reference"
