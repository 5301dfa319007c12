#!/usr/bin/env bash
# Run headless YADE (packaged 2025.2.0) in the chroot with cemcd's plugins.
#   scripts/yade/run_yade.sh [--python] SCRIPT.py [script args...]
# SCRIPT is a path inside the repo (relative to its root, or absolute).
# Default: `yade -n -x SCRIPT` (YADE's launcher; it listens on TCP 9000 and
# 21000 on all interfaces). --python: plain `python3 SCRIPT` with
# PYTHONPATH=<yade>/py, the script does `import yade` (no ports opened;
# __file__ is the script's real path, unlike under yade -x).
# Plugins are those installed by build_plugin.sh in the shadow plugin root
# (YADE_PREFIX); one OpenMP thread, passive waiting (on 2 cores a second
# thread gives nothing and busy-waiting is 30x slower). YADE listens on TCP
# 9000/21000, so `yade -x` runs are serialized with a lock (--python runs open
# no port and are not, unless CEMCD_YADE_LOCK=1). Exit status: YADE's.
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd -P)"
REPO="$(cd "$HERE/../.." && pwd -P)"
die() { echo "run_yade: ERROR: $*" >&2; exit 1; }
MODE=yade
if [ "${1:-}" = --python ]; then MODE=python; shift; fi
[ $# -ge 1 ] || die "usage: $0 [--python] SCRIPT.py [args...]"
SCRIPT="$1"; shift
case "$SCRIPT" in /*) SCRIPT="$(realpath -m --relative-to="$REPO" "$SCRIPT")" ;; esac
case "$SCRIPT" in ..*) die "script must be inside the repo $REPO" ;; esac
[ -f "$REPO/$SCRIPT" ] || die "no such script: $REPO/$SCRIPT"

exec "$HERE/in_chroot.sh" bash -c '
    set -euo pipefail
    prefix="$(scripts/yade/make_shadow_root.sh)"
    export YADE_PREFIX="$prefix" OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}" OMP_WAIT_POLICY=PASSIVE
    mkdir -p /var/lock
    mode="$1"; shift
    if [ "$mode" = python ]; then
        export PYTHONPATH="/usr/lib/x86_64-linux-gnu/yade-double/py${PYTHONPATH:+:$PYTHONPATH}"
        # No TCP ports in this mode: no lock (set CEMCD_YADE_LOCK=1 to serialize anyway).
        [ -n "${CEMCD_YADE_LOCK:-}" ] && exec flock /var/lock/cemcd-yade.lock python3 "$@"
        exec python3 "$@"
    fi
    exec flock /var/lock/cemcd-yade.lock yade -n -j "$OMP_NUM_THREADS" -x "$@"
' _ "$MODE" "$SCRIPT" "$@"
