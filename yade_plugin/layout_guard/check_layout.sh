#!/usr/bin/env bash
# Layout guard: do our YADE headers + flags give the same class layouts as the
# installed YADE binary? Run INSIDE the chroot, e.g.
#   scripts/yade/in_chroot.sh yade_plugin/layout_guard/check_layout.sh
#
# 1. Builds layout_probe.cpp with yade_flags.cmake (build-yade/layout_guard)
#    and reads the compile-time sizeof() records from its object file.
# 2. For each probed class X, finds yade::CreateX(), yade::CreateSharedX() and
#    yade::CreatePureCustomX() (weak dynamic symbols, checked with
#    nm -D --defined-only --demangle) in the installed plugin libraries and
#    reads, with objdump -d, the constant put in %edi for the first call to
#    operator new(unsigned long): that is sizeof(X) in Debian's build.
# 3. Prints a table; exits 1 on any mismatch, if the installed features differ
#    from yade_flags.cmake, or if fewer than CEMCD_LAYOUT_MIN (15) classes
#    could be compared.
set -euo pipefail

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd -P)"
REPO="$(cd "$HERE/../.." && pwd -P)"
YLIB="${CEMCD_YADE_LIBDIR:-/usr/lib/x86_64-linux-gnu/yade-double}"
BUILD="${CEMCD_LAYOUT_BUILD:-$REPO/build-yade/layout_guard}"
# Extra compiler flags for the probe: only for the guard's self-test (build a
# deliberately wrong probe, e.g. -UYADE_MPI, and expect a mismatch).
EXTRA="${CEMCD_LAYOUT_EXTRA_CXXFLAGS:-}"
MIN="${CEMCD_LAYOUT_MIN:-15}"

fail() { echo "LAYOUT GUARD: FAIL: $*" >&2; exit 1; }
[ -f /opt/yade-src/core/Omega.hpp ] && [ -d "$YLIB" ] \
    || fail "not inside the YADE chroot (run via scripts/yade/in_chroot.sh)"
for t in cmake c++ nm objdump strings python3; do
    command -v "$t" >/dev/null || fail "missing tool $t"
done

# ---- 1. probe sizes -----------------------------------------------------------
echo "[layout] building the probe (compiles YADE headers: about 1.5 min when not built yet)${EXTRA:+ with extra flags: $EXTRA}"
T0=$(date +%s)
mkdir -p "$(dirname "$BUILD")"
cmake -S "$HERE" -B "$BUILD" -DCMAKE_CXX_FLAGS="$EXTRA" >"$BUILD.configure.log" 2>&1 \
    || { cat "$BUILD.configure.log" >&2; fail "cmake configure failed"; }
cmake --build "$BUILD" >"$BUILD.build.log" 2>&1 \
    || { tail -n 40 "$BUILD.build.log" >&2; fail "probe compile failed"; }
echo "[layout] probe built in $(( $(date +%s) - T0 )) s"
OBJ="$(find "$BUILD" -name 'layout_probe.cpp.o' -print -quit)"
[ -n "$OBJ" ] || fail "probe object not found under $BUILD"
WORK="$(mktemp -d /tmp/cemcd-layout.XXXXXX)"
trap 'rm -rf -- "$WORK"' EXIT
strings -a "$OBJ" | awk '$1=="CEMCD_SIZEOF" && NF==3 {print $2, $3}' | sort -u >"$WORK/probe.txt"
[ -s "$WORK/probe.txt" ] || fail "no CEMCD_SIZEOF records in $OBJ"

# ---- 2. features of the installed YADE vs yade_flags.cmake -------------------
WANT_FEATS="$(sed -n 's/^features=//p' "$BUILD/cemcd_yade_flags.txt")"
GOT_FEATS="$(python3 -c '
import runpy, sys
d = runpy.run_path(sys.argv[1])
print(" ".join(d["features"]))
print(d["highPrecisionBits"], d["highPrecisionDecimalPlaces"], d["highPrecisionMpmath"])
' "$YLIB/py/yade/config.py")" || fail "cannot read $YLIB/py/yade/config.py"
GOT_PREC="$(sed -n 2p <<<"$GOT_FEATS")"; GOT_FEATS="$(sed -n 1p <<<"$GOT_FEATS")"
echo "[layout] installed features: $GOT_FEATS"
echo "[layout] installed precision: bits/decimals/mpmath = $GOT_PREC"
[ "$(tr ' ' '\n' <<<"$GOT_FEATS" | sort | xargs)" = "$(tr ' ;' '\n\n' <<<"$WANT_FEATS" | sort | xargs)" ] \
    || fail "installed features [$GOT_FEATS] differ from yade_flags.cmake [$WANT_FEATS]"
[ "$GOT_PREC" = "64 15 True" ] \
    || fail "precision $GOT_PREC != 64 15 True assumed by yade_flags.cmake (YADE_REAL_BIT/DEC, RealHP on)"
# Two facts only the running library knows: its MAX_LOG_LEVEL, and whether
# RealHP<N> is built (HP2 exists <=> YADE_DISABLE_REAL_MULTI_HP undefined).
WANT_LOG="$(sed -n 's/^defines=.*MAX_LOG_LEVEL=\([0-9]*\).*/\1/p' "$BUILD/cemcd_yade_flags.txt")"
GOT_RT="$(OMP_NUM_THREADS=1 PYTHONPATH="$YLIB/py" python3 -c '
import yade.log, yade.math
print("RUNTIME", yade.log.getMaxLevel(), hasattr(yade.math, "HP2"))' 2>&1 | awk '$1=="RUNTIME" {print $2, $3}')"
echo "[layout] installed runtime: MAX_LOG_LEVEL/RealHP = ${GOT_RT:-?}"
[ "$GOT_RT" = "$WANT_LOG True" ] \
    || fail "runtime MAX_LOG_LEVEL/RealHP '${GOT_RT:-could not import yade}' != '$WANT_LOG True' from yade_flags.cmake"

# ---- 3. factory sizes from the installed libraries ---------------------------
# One "CLASS KIND LIB ADDR SIZE" line per factory symbol of a probed class.
# The factories are inline (weak), so every library including a header has a
# copy; reading copies in the 2 smallest libraries per class keeps this fast
# (objdump's start-up grows with the library) and still gives 2 independent
# builds as witnesses. CEMCD_LAYOUT_ALL_LIBS=1 reads every copy.
: >"$WORK/syms.txt"
for lib in $(ls -Sr "$YLIB"/lib*.so); do
    nm -D --defined-only -S --demangle "$lib" 2>/dev/null \
    | awk -v lib="$lib" -v names="$(cut -d' ' -f1 "$WORK/probe.txt" | xargs)" '
        BEGIN { n = split(names, a, " "); for (i = 1; i <= n; i++) want[a[i]] = 1 }
        NF >= 4 && $3 ~ /^[TtWw]$/ {
            s = $4; for (i = 5; i <= NF; i++) s = s " " $i
            if (s !~ /^yade::Create[A-Za-z0-9_]+\(\)$/) next
            s = substr(s, 13, length(s) - 14)          # strip "yade::Create" and "()"
            kind = "Create"
            if (substr(s, 1, 10) == "PureCustom" && (substr(s, 11) in want)) { kind = "CreatePureCustom"; s = substr(s, 11) }
            else if (substr(s, 1, 6) == "Shared" && (substr(s, 7) in want))  { kind = "CreateShared";     s = substr(s, 7) }
            if (s in want) print s, kind, lib, $1, $2
        }' >>"$WORK/syms.txt"
done
if [ -z "${CEMCD_LAYOUT_ALL_LIBS:-}" ]; then
    awk '{ k = $1 SUBSEP $3; if (!(k in rank)) rank[k] = ++nlib[$1]; if (rank[k] <= 2) print }' \
        "$WORK/syms.txt" >"$WORK/syms2.txt"
    mv "$WORK/syms2.txt" "$WORK/syms.txt"
fi

# Size operand of the first operator new call in one function.
new_size() { # LIB ADDR(hex) SIZE(hex)
    local start=$((16#$2)) len=$((16#$3))
    objdump -d --no-show-raw-insn \
        --start-address="$start" --stop-address="$((start + len))" "$1" 2>/dev/null \
    | awk '
        /\tmov[lq]? +\$0x[0-9a-f]+,%edi$/ { v = $NF; sub(/^\$/, "", v); sub(/,%edi$/, "", v); imm = v; next }
        /,%(edi|rdi)$/ { imm = "" }                     # %edi overwritten by something else
        /call.*<(operator new\(unsigned long\)|_Znwm)(@plt)?>/ {
            print (imm != "" ? imm : "?"); exit           # hex; mawk has no strtonum
        }' | { read -r v || v="?"; case "$v" in 0x*) echo $((v)) ;; *) echo "?" ;; esac; }
}

: >"$WORK/readings.txt"
while read -r cls kind lib addr size; do
    printf '%s %s %s %s\n' "$cls" "$kind" "$(basename "$lib")" "$(new_size "$lib" "$addr" "$size")" >>"$WORK/readings.txt"
done <"$WORK/syms.txt"

# ---- 4. table ---------------------------------------------------------------
compared=0; mismatches=0; nofactory=0
printf '\n%-42s %8s  %-20s %-18s %s\n' CLASS SIZEOF "FACTORY new() SIZES" LIBRARY STATUS
printf '%s\n' "--------------------------------------------------------------------------------------------------------"
while read -r cls psize; do
    vals="$(awk -v c="$cls" '$1==c && $4!="?" {print $4}' "$WORK/readings.txt" | sort -u | xargs)"
    libs="$(awk -v c="$cls" '$1==c {print $3}' "$WORK/readings.txt" | sort -u | xargs)"
    nread="$(awk -v c="$cls" '$1==c && $4!="?"' "$WORK/readings.txt" | wc -l)"
    if [ -z "$vals" ]; then
        if grep -q "^$cls " "$WORK/readings.txt"; then status="UNREADABLE (not compared)"; else status="no factory (not compared)"; fi
        nofactory=$((nofactory + 1)); vals="-"; libs="${libs:--}"
    elif [ "$vals" = "$psize" ]; then
        status="ok ($nread readings)"; compared=$((compared + 1))
    else
        status="MISMATCH"; compared=$((compared + 1)); mismatches=$((mismatches + 1))
    fi
    printf '%-42s %8s  %-20s %-18s %s\n' "$cls" "$psize" "$vals" "$libs" "$status"
done <"$WORK/probe.txt"
echo

if [ "$mismatches" -gt 0 ]; then
    echo "!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!" >&2
    echo "!! $mismatches class layout(s) DIFFER between our headers/flags and the" >&2
    echo "!! installed YADE. A plugin built like this WILL corrupt memory." >&2
    echo "!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!" >&2
    fail "$mismatches mismatch(es) among $compared compared classes"
fi
[ "$compared" -ge "$MIN" ] || fail "only $compared classes could be compared (need >= $MIN)"
echo "LAYOUT GUARD: OK: $compared classes compared, 0 mismatches ($nofactory not comparable)"
