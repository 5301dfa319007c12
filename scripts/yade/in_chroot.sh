#!/usr/bin/env bash
# Run a command inside the cemcd YADE chroot (Debian trixie + packaged YADE).
#
#   scripts/yade/in_chroot.sh CMD [ARGS...]
#   scripts/yade/in_chroot.sh bash -c 'cd yade_plugin && ls'
#
# The checkout that contains this script is bind-mounted at /src/cemcd and is
# the working directory. /proc, /sys, /dev, /dev/pts, /dev/shm are mounted.
#
# Why a private mount namespace (unshare -m): every mount made here exists
# only for this process tree and disappears with it, even on SIGKILL, so a
# failed unmount can never leave the host's /dev or the checkout mounted under
# the chroot, and concurrent calls cannot unmount each other's /proc. The EXIT
# trap still unmounts explicitly (belt and braces). If unshare is unavailable
# we fall back to host-namespace mounts serialized by a lock.
set -euo pipefail

ROOT="${CEMCD_YADE_ROOT:-/var/lib/cemcd/yade-trixie}"
SELF="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd -P)/$(basename "${BASH_SOURCE[0]}")"
REPO="$(cd "$(dirname "$SELF")/../.." && pwd -P)"
MNT_REPO=/src/cemcd

die() { echo "in_chroot: ERROR: $*" >&2; exit 1; }

[ $# -ge 1 ] || die "usage: $0 CMD [ARGS...]"
[ "$(id -u)" = 0 ] || die "must run as root (chroot and mount need it)"
[ -x "$ROOT/bin/sh" ] || die "no chroot at $ROOT; run scripts/yade/setup_env.sh first"
[ -f "$REPO/scripts/yade/in_chroot.sh" ] || die "cannot locate repo root (got $REPO)"
case "$ROOT" in /*) ;; *) die "CEMCD_YADE_ROOT must be an absolute path" ;; esac
ROOT="$(cd "$ROOT" && pwd -P)"
[ "$ROOT" != / ] || die "refusing to use / as chroot"

# Step 1: re-exec ourselves in a private mount namespace.
if [ "${_CEMCD_IN_NS:-}" != "$$-ns" ] && [ -z "${CEMCD_NO_UNSHARE:-}" ]; then
    if command -v unshare >/dev/null 2>&1 && unshare --mount --propagation private true 2>/dev/null; then
        # $$ is preserved by exec, so the marker identifies exactly this call.
        export _CEMCD_IN_NS="$$-ns"
        exec unshare --mount --propagation private -- "$SELF" "$@"
    fi
    echo "in_chroot: note: unshare -m unavailable, using host mounts + lock" >&2
fi
unset _CEMCD_IN_NS

MOUNTED=()   # what we mounted, in mount order; unmounted in reverse

is_mountpoint() { mountpoint -q -- "$1" 2>/dev/null; }

do_mount() { # do_mount TARGET MOUNT-ARGS...
    local tgt="$1"; shift
    mkdir -p -- "$tgt"
    mount "$@" "$tgt" || return 1   # explicit: set -e is off inside `a || b`
    MOUNTED+=("$tgt")
    # Never let events under the chroot propagate to the host's mounts.
    mount --make-private "$tgt" 2>/dev/null || true
}

cleanup() {
    local rc=$? i t
    trap - EXIT INT TERM HUP
    for ((i=${#MOUNTED[@]}-1; i>=0; i--)); do
        t="${MOUNTED[$i]}"
        is_mountpoint "$t" || continue
        # Lazy unmount only detaches the chroot's view; with private
        # propagation it cannot touch the host's own /dev or /proc.
        umount -- "$t" 2>/dev/null || umount -l -- "$t" 2>/dev/null \
            || echo "in_chroot: WARNING: could not unmount $t" >&2
    done
    exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
trap 'exit 129' HUP

if [ "$(readlink /proc/1/ns/mnt 2>/dev/null)" = "$(readlink /proc/self/ns/mnt)" ]; then
    # Host namespace fallback: serialize whole runs so one call's cleanup
    # cannot unmount /proc under another call.
    exec 9>"$ROOT/.cemcd-in-chroot.lock"
    flock 9
fi

# Mount only what is not mounted already (keeps nested/odd setups sane).
is_mountpoint "$ROOT/proc"    || do_mount "$ROOT/proc" -t proc proc
is_mountpoint "$ROOT/sys"     || do_mount "$ROOT/sys" -t sysfs sysfs 2>/dev/null \
                              || do_mount "$ROOT/sys" --rbind /sys
is_mountpoint "$ROOT/dev"     || do_mount "$ROOT/dev" --bind /dev
is_mountpoint "$ROOT/dev/pts" || do_mount "$ROOT/dev/pts" --bind /dev/pts
if [ -d /dev/shm ] && ! is_mountpoint "$ROOT/dev/shm"; then
    do_mount "$ROOT/dev/shm" --bind /dev/shm
fi
is_mountpoint "$ROOT$MNT_REPO" || do_mount "$ROOT$MNT_REPO" --bind "$REPO"
# The bind must show *this* checkout (a stale bind from elsewhere would not).
[ -f "$ROOT$MNT_REPO/scripts/yade/in_chroot.sh" ] \
    && [ "$(stat -c %d:%i "$ROOT$MNT_REPO")" = "$(stat -c %d:%i "$REPO")" ] \
    || die "$ROOT$MNT_REPO is not a bind of $REPO"

# A clean environment for the chroot; pass through only what matters.
ENVV=(
    PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin
    HOME=/root
    LANG=C.UTF-8
    TERM="${TERM:-dumb}"
    DEBIAN_FRONTEND=noninteractive
    OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-PASSIVE}"  # busy-waiting OpenMP is 30x slower on 2 cores
    CEMCD_IN_CHROOT=1
)
while IFS='=' read -r name _; do
    case "$name" in
        OMP_WAIT_POLICY|CEMCD_YADE_ROOT) ;;
        OMP_*|CEMCD_*|YADE_*|CI|MAKEFLAGS|CMAKE_BUILD_PARALLEL_LEVEL|http_proxy|https_proxy|no_proxy|HTTP_PROXY|HTTPS_PROXY|NO_PROXY)
            ENVV+=("$name=${!name}") ;;
    esac
done < <(env)

rc=0
chroot "$ROOT" /usr/bin/env -i "${ENVV[@]}" /bin/bash -c \
    'cd "$0" && exec "$@"' "$MNT_REPO" "$@" || rc=$?
exit "$rc"
