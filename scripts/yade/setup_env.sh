#!/usr/bin/env bash
# Idempotent set-up of the Debian 13 (trixie) chroot used to build and run
# cemcd's YADE plugin against Debian's packaged YADE 2025.2.0 and the
# matching upstream headers (docs/yade.md says why this route).
#
#   scripts/yade/setup_env.sh            # CEMCD_YADE_ROOT overrides the location
#
# Location: ${CEMCD_YADE_ROOT:-/var/lib/cemcd/yade-trixie}, outside the repo
# so every clone reuses it. Each step leaves a stamp in
# $ROOT/var/lib/cemcd-setup/ and is skipped when its stamp is there; an
# interrupted run is completed by running this again.
#
# No package mirror is named anywhere: debootstrap's and apt's defaults are
# used, and the deb-src line is derived from the chroot's own apt sources.
set -euo pipefail

ROOT="${CEMCD_YADE_ROOT:-/var/lib/cemcd/yade-trixie}"
SUITE=trixie
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd -P)"
IN_CHROOT="$HERE/in_chroot.sh"
STAMPS_REL=/var/lib/cemcd-setup
SRC_DIR_REL=/opt/yade-src
# Packages inside the chroot. binutils: objdump/nm for the layout guard;
# bzip2: to unpack the .orig.tar.bz2; file: handy for diagnosing .so files.
PKGS=(yade g++ cmake make binutils bzip2 file libeigen3-dev
      libboost-python-dev libboost-serialization-dev libboost-log-dev
      libboost-system-dev python3-dev libopenmpi-dev libmpfr-dev libmpc-dev
      python3-numpy)
# Top-level parts of the YADE source we keep: the headers (core lib pkg) and
# CMakeLists.txt / cMake, which map feature names to -D defines (used to
# verify yade_plugin/yade_flags.cmake).
SRC_PARTS=(core lib pkg CMakeLists.txt cMake)

T0=$(date +%s)
say()  { printf '[setup %3ds] %s\n' "$(( $(date +%s) - T0 ))" "$*"; }
die()  { echo "setup_env: ERROR: $*" >&2; exit 1; }
trap 'rc=$?; [ $rc = 0 ] || echo "setup_env: FAILED (rc=$rc); re-run to resume where it stopped" >&2' EXIT

[ "$(id -u)" = 0 ] || die "must run as root (debootstrap/chroot need it)"
[ "$(uname -m)" = x86_64 ] || die "only x86_64 is supported (flags hard-code x86_64-linux-gnu)"
case "$ROOT" in /*) ;; *) die "CEMCD_YADE_ROOT must be an absolute path" ;; esac
ROOT="${ROOT%/}"
[ -n "$ROOT" ] && [ "$ROOT" != / ] || die "refusing to use / as chroot"
[ -x "$IN_CHROOT" ] || die "missing $IN_CHROOT"

has_stamp() { [ -f "$ROOT$STAMPS_REL/$1.done" ] && { [ $# -lt 2 ] || [ "$(cat "$ROOT$STAMPS_REL/$1.done")" = "$2" ]; }; }
put_stamp() { mkdir -p "$ROOT$STAMPS_REL" && printf '%s\n' "${2:-done}" >"$ROOT$STAMPS_REL/$1.done.tmp" \
              && mv -f "$ROOT$STAMPS_REL/$1.done.tmp" "$ROOT$STAMPS_REL/$1.done"; }

# Delete a directory tree only if nothing is mounted at or below it, and
# never cross into another file system (so a stray bind cannot be followed).
safe_rm() {
    local d="$1"
    [ -e "$d" ] || return 0
    d="$(cd "$d" && pwd -P)"
    case "$d" in /|/usr|/var|/etc|/dev|/proc|/sys|/home|/root|/src) die "safe_rm: refusing $d" ;; esac
    if awk -v d="$d" '$5==d || index($5, d"/")==1 {found=1} END {exit !found}' /proc/self/mountinfo; then
        die "something is mounted under $d; unmount it first (see: findmnt -R $d)"
    fi
    rm -rf --one-file-system -- "$d"
}

mkdir -p "$(dirname "$ROOT")"
# One set-up at a time (two would fight over dpkg and the partial dirs).
exec 8>"$ROOT.lock"
flock -n 8 || { say "another setup_env.sh is running; waiting for it"; flock 8; }

# ---- step 1: debootstrap on the host ---------------------------------------
if command -v debootstrap >/dev/null 2>&1; then
    say "host debootstrap: present"
else
    say "host debootstrap: installing"
    DEBIAN_FRONTEND=noninteractive apt-get install -y debootstrap >/dev/null 2>&1 \
        || { apt-get update >/dev/null && DEBIAN_FRONTEND=noninteractive apt-get install -y debootstrap >/dev/null; } \
        || die "apt-get install debootstrap failed"
fi
[ -e "/usr/share/debootstrap/scripts/$SUITE" ] || die "this debootstrap does not know '$SUITE'"

# ---- step 2: the base system -----------------------------------------------
# Built in $ROOT.partial and renamed when complete, so a half-done tree is
# never mistaken for a good one; the stamp is written before the rename.
if has_stamp debootstrap; then
    say "debootstrap $SUITE: done already"
else
    if [ -e "$ROOT" ]; then
        if [ -d "$ROOT" ] && [ -z "$(ls -A "$ROOT")" ]; then rmdir "$ROOT"
        else die "$ROOT exists but was not made by this script (no stamp); move it away"; fi
    fi
    PART="$ROOT.partial"
    [ -e "$PART" ] && { say "removing an interrupted debootstrap in $PART"; safe_rm "$PART"; }
    say "debootstrap --variant=minbase $SUITE (about 30 s)"
    # Own mount namespace: debootstrap mounts /proc and /sys in the target;
    # if it is killed those mounts vanish with it instead of lingering.
    LOG="$(mktemp /tmp/cemcd-debootstrap.XXXXXX.log)"
    if ! unshare --mount --propagation private -- \
            debootstrap --variant=minbase "$SUITE" "$PART" >"$LOG" 2>&1; then
        tail -n 20 "$LOG" >&2
        die "debootstrap failed (full log: $LOG)"
    fi
    rm -f "$LOG"
    mkdir -p "$PART$STAMPS_REL"
    echo done >"$PART$STAMPS_REL/debootstrap.done"
    mv "$PART" "$ROOT"
fi

# ---- step 3: chroot configuration (cheap, always refreshed) -----------------
# DNS for apt inside; no daemons may start from package scripts; the host's
# archive may be a frozen snapshot whose Release files are "expired".
cp -L /etc/resolv.conf "$ROOT/etc/resolv.conf" 2>/dev/null || true
printf '#!/bin/sh\nexit 101\n' >"$ROOT/usr/sbin/policy-rc.d"; chmod 755 "$ROOT/usr/sbin/policy-rc.d"
cat >"$ROOT/etc/apt/apt.conf.d/90cemcd" <<'EOF'
// written by cemcd scripts/yade/setup_env.sh
APT::Install-Recommends "false";
APT::Install-Suggests "false";
Acquire::Check-Valid-Until "false";
Acquire::Retries "3";
EOF
mkdir -p "$ROOT/src/cemcd"

# ---- step 4: packages ------------------------------------------------------
# The stamp holds the package list, so adding a package re-runs this step.
PKG_KEY="${PKGS[*]}"
if has_stamp packages "$PKG_KEY"; then
    say "packages: installed already"
else
    say "packages: apt-get update + install ${#PKGS[@]} packages (about 2 min)"
    LOG="$(mktemp /tmp/cemcd-apt.XXXXXX.log)"
    # dpkg --configure -a / install -f finish whatever an interrupted run left.
    if ! "$IN_CHROOT" bash -c '
            set -euo pipefail
            apt-get update
            dpkg --configure -a
            apt-get install -y -f
            apt-get install -y --no-install-recommends "$@"
            apt-get clean' _ "${PKGS[@]}" >"$LOG" 2>&1; then
        tail -n 30 "$LOG" >&2
        die "package installation failed (full log: $LOG)"
    fi
    rm -f "$LOG"
    put_stamp packages "$PKG_KEY"
fi

# ---- step 5: the YADE source headers ----------------------------------------
# The source version must be the one the installed binary was built from.
YADE_SRCVER="$("$IN_CHROOT" dpkg-query -W -f='${source:Version}' yade)" || die "yade is not installed in the chroot"
YADE_UPVER="${YADE_SRCVER#*:}"; YADE_UPVER="${YADE_UPVER%-*}"
SRC_KEY="$YADE_SRCVER ${SRC_PARTS[*]}"
if has_stamp yade-src "$SRC_KEY" && [ -f "$ROOT$SRC_DIR_REL/core/Omega.hpp" ]; then
    say "yade source $YADE_UPVER: unpacked already in $SRC_DIR_REL"
else
    say "yade source $YADE_SRCVER: fetching orig tarball and unpacking ${SRC_PARTS[*]}"
    LOG="$(mktemp /tmp/cemcd-src.XXXXXX.log)"
    if ! "$IN_CHROOT" bash -c '
            set -euo pipefail
            srcver="$1"; upver="$2"; dest="$3"; shift 3
            # deb-src lines derived from the chroots own "deb" lines (one-line
            # format as debootstrap writes it, plus any deb822 .sources files).
            list=/etc/apt/sources.list.d/cemcd-deb-src.list
            { [ -f /etc/apt/sources.list ] && sed -n "s/^[[:space:]]*deb[[:space:]]/deb-src /p" /etc/apt/sources.list || true; } >"$list.tmp"
            for f in /etc/apt/sources.list.d/*.sources; do
                [ -e "$f" ] || continue
                grep -q "^Types:.*deb-src" "$f" && continue
                sed "s/^Types:.*/Types: deb-src/" "$f" >"/etc/apt/sources.list.d/cemcd-src-$(basename "$f")"
            done
            [ -s "$list.tmp" ] || ls /etc/apt/sources.list.d/cemcd-src-*.sources >/dev/null 2>&1 \
                || { echo "no deb lines to derive deb-src from"; exit 1; }
            mv "$list.tmp" "$list"
            apt-get update
            dl=/var/cache/cemcd-yade-src; mkdir -p "$dl"; cd "$dl"
            orig="yade_${upver}.orig.tar.bz2"
            if [ ! -s "$orig" ]; then
                # The packaging tarball 404s; the orig tarball still arrives.
                apt-get source --download-only "yade=$srcver" || echo "(apt-get source failed, as expected for the debian tarball)"
            fi
            ls -l "$dl"
            [ -s "$orig" ] || { echo "orig tarball $orig did not arrive"; exit 1; }
            # The .dsc 404s too, so take the expected hash from apt (the
            # signed Sources index) and check the file ourselves. (Run from /:
            # apt lists no URI for a file already present in the cwd.)
            want="$(cd / && apt-get source --print-uris -qq "yade=$srcver" | awk -v f="$orig" "\$2==f {sub(/^SHA256:/, \"\", \$4); print \$4}")"
            got="$(sha256sum "$orig" | cut -d" " -f1)"
            [ -n "$want" ] && [ "$want" = "$got" ] || { echo "checksum mismatch for $orig (want $want, got $got)"; rm -f "$orig"; exit 1; }
            echo "sha256 of $orig matches the Sources index"
            top="$(set +o pipefail; tar -tjf "$orig" | head -n 1 | cut -d/ -f1)"   # head closes the pipe early
            [ -n "$top" ] || { echo "empty tarball?"; exit 1; }
            rm -rf --one-file-system "$dest.partial"; mkdir -p "$dest.partial"
            members=(); for p in "$@"; do members+=("$top/$p"); done
            tar -xjf "$orig" -C "$dest.partial" --strip-components=1 "${members[@]}"
            echo "$srcver" >"$dest.partial/.cemcd-yade-version"
            rm -rf --one-file-system "$dest"; mv "$dest.partial" "$dest"
        ' _ "$YADE_SRCVER" "$YADE_UPVER" "$SRC_DIR_REL" "${SRC_PARTS[@]}" >"$LOG" 2>&1; then
        tail -n 30 "$LOG" >&2
        die "fetching/unpacking the yade source failed (full log: $LOG)"
    fi
    rm -f "$LOG"
    put_stamp yade-src "$SRC_KEY"
fi

# ---- step 6: sanity check ---------------------------------------------------
"$IN_CHROOT" bash -c '
    set -e
    for f in /usr/bin/yade /opt/yade-src/core/Scene.hpp /opt/yade-src/lib/base/Math.hpp /usr/include/eigen3/Eigen/Core; do
        [ -e "$f" ] || { echo "missing $f"; exit 1; }
    done
    ls /usr/lib/x86_64-linux-gnu/yade-double/lib*.so* /usr/lib/x86_64-linux-gnu/yade-double/*/lib*.so* >/dev/null 2>&1 \
        || ls -R /usr/lib/x86_64-linux-gnu/yade-double | grep -q "\.so" || { echo "no yade .so files"; exit 1; }
' || die "sanity check failed inside the chroot"
put_stamp complete "yade $YADE_SRCVER"
say "ready: $ROOT (yade $YADE_SRCVER, headers in $SRC_DIR_REL)"
