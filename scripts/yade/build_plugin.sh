#!/usr/bin/env bash
# Configure, build and install one YADE plugin directory inside the chroot.
#   scripts/yade/build_plugin.sh yade_plugin/hello [more cmake args...]
#
# DIR (relative to the repo root) holds a CMakeLists.txt that includes
# yade_plugin/yade_flags.cmake and install()s its lib*.so into ".".
# Build dir: build-yade/plugins/<DIR with / replaced by _> (out of source).
# Installed to the shadow plugin root build-yade/yade-prefix/.../yade-double/cemcd/
# so that scripts/yade/run_yade.sh loads it.
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd -P)"
REPO="$(cd "$HERE/../.." && pwd -P)"
die() { echo "build_plugin: ERROR: $*" >&2; exit 1; }
[ $# -ge 1 ] || die "usage: $0 PLUGIN_DIR [cmake args...]"
DIR="$1"; shift
case "$DIR" in /*) DIR="$(realpath -m --relative-to="$REPO" "$DIR")" ;; esac
DIR="${DIR%/}"
case "$DIR" in ..*|"") die "$DIR is not inside the repo $REPO" ;; esac
[ -f "$REPO/$DIR/CMakeLists.txt" ] || die "no CMakeLists.txt in $REPO/$DIR"
NAME="${DIR//\//_}"

T0=$(date +%s)
"$HERE/in_chroot.sh" bash -c '
    set -euo pipefail
    dir="$1"; name="$2"; shift 2
    bld="/src/cemcd/build-yade/plugins/$name"
    mkdir -p "$bld"
    prefix="$(scripts/yade/make_shadow_root.sh)"
    dest="$prefix/lib/x86_64-linux-gnu/yade-double/cemcd"
    cmake -S "/src/cemcd/$dir" -B "$bld" -DCMAKE_INSTALL_PREFIX="$dest" "$@" >"$bld.configure.log" 2>&1 \
        || { cat "$bld.configure.log" >&2; echo "build_plugin: cmake configure failed" >&2; exit 1; }
    cmake --build "$bld" -j "$(nproc)" 2>&1 | tail -n 40
    [ "${PIPESTATUS[0]}" = 0 ] || { echo "build_plugin: build failed" >&2; exit 1; }
    # Install into a staging dir first and check that YADE still starts with
    # the new libraries: a .so in the shadow root that fails to load would
    # abort every later YADE run (rc 134), so a bad one is never left there.
    stage="$bld.stage"
    rm -rf "$stage"
    cmake --install "$bld" --prefix "$stage" >/dev/null
    newlibs=()
    for so in "$stage"/lib*.so; do [ -e "$so" ] && newlibs+=("$(basename "$so")"); done
    [ ${#newlibs[@]} -gt 0 ] || { echo "build_plugin: nothing was installed" >&2; exit 1; }
    for lib in "${newlibs[@]}"; do
        [ -e "$dest/$lib" ] && mv -f "$dest/$lib" "$dest/.$lib.previous"
        cp -f "$stage/$lib" "$dest/$lib.tmp" && mv -f "$dest/$lib.tmp" "$dest/$lib"
    done
    if ! YADE_PREFIX="$prefix" OMP_NUM_THREADS=1 PYTHONPATH=/usr/lib/x86_64-linux-gnu/yade-double/py \
            timeout 120 python3 -c "import yade" >"$bld.loadcheck.log" 2>&1; then
        cat "$bld.loadcheck.log" >&2
        for lib in "${newlibs[@]}"; do
            rm -f "$dest/$lib"
            [ -e "$dest/.$lib.previous" ] && mv -f "$dest/.$lib.previous" "$dest/$lib"
        done
        echo "build_plugin: YADE does not start with the new ${newlibs[*]}: removed (previous version restored)" >&2
        exit 1
    fi
    for lib in "${newlibs[@]}"; do rm -f "$dest/.$lib.previous"; done
    rm -rf "$stage"
    for so in "$dest"/lib*.so; do
        [ -e "$so" ] || continue
        echo "installed: ${so#/src/cemcd/}"
    done
' _ "$DIR" "$NAME" "$@"
echo "build_plugin: $DIR built and installed in $(( $(date +%s) - T0 )) s"
