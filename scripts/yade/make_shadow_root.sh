#!/usr/bin/env bash
# Build/refresh the shadow YADE plugin root, INSIDE the chroot:
#   scripts/yade/make_shadow_root.sh [PREFIX]   (default /src/cemcd/build-yade/yade-prefix)
#
# Why: YADE (yade/config.py, /usr/bin/yade) takes its plugin root from
# $YADE_PREFIX/lib/x86_64-linux-gnu/yade-double and dlopen()s every lib*.so
# found under it (os.walk, symlinked dirs not followed). A tree of symlinks to
# the packaged files plus a real cemcd/ subdirectory holding our plugins lets
# YADE load them without touching the package's installed files.
set -euo pipefail
REAL=/usr/lib/x86_64-linux-gnu/yade-double
PREFIX="${1:-/src/cemcd/build-yade/yade-prefix}"
LIBDIR="$PREFIX/lib/x86_64-linux-gnu/yade-double"
[ -d "$REAL" ] || { echo "make_shadow_root: $REAL missing (not in the chroot?)" >&2; exit 1; }
mkdir -p "$LIBDIR/cemcd"
# Mirror each top-level entry (lib*.so files, py/) as a symlink.
for f in "$REAL"/*; do
    ln -sfn "$f" "$LIBDIR/$(basename "$f")"
done
# Drop mirrored links whose target vanished (e.g. after a package update).
find "$LIBDIR" -maxdepth 1 -type l ! -exec test -e {} \; -delete
echo "$PREFIX"
