#!/usr/bin/env bash
# The README's speed table: `cemcd bench` at several sizes, one line each
# (N, contacts, ns per contact update (wall clock, and CPU time of the
# process), ms per step, NLGS sweeps per step, bytes per disk, peak RSS per
# disk while stepping and including the construction).
# Usage: scripts/bench_table.sh [build-dir] [sizes...]
# Run it on one core (e.g. `taskset -c 1 scripts/bench_table.sh ...`) and note
# `uptime`: on a shared machine the wall clock also counts other processes'
# time slices on that core, the CPU time does not.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"; shift || true
sizes=("$@"); ((${#sizes[@]})) || sizes=(1000 10000 100000 1000000)
exe="$build/standalone/cemcd"
echo "| disks | contacts | ns / contact update (CPU) | ms / step (CPU) | sweeps / step | ms / sweep | bytes / disk (state + scratch) | peak RSS bytes / disk (stepping; with construction) |"
echo "|---:|---:|---:|---:|---:|---:|---:|---:|"
for n in "${sizes[@]}"; do
  steps=5; sweeps=1000; ((n >= 100000)) && { steps=2; sweeps=100; }; ((n >= 1000000)) && { steps=1; sweeps=50; }
  "$exe" bench --disks "$n" --steps "$steps" --sweeps "$sweeps" --json | /usr/bin/python3 -c '
import json, sys
j = json.loads(sys.stdin.read())
ms_sweep = j["ms_per_step"] / max(j["iterations_per_step"], 1)
print("| {disks} | {contacts} | {ns:.1f} ({cns:.1f}) | {ms:.1f} ({cms:.1f}) | {it:.0f} | {mss:.2f} | {b:.0f} | {rss:.0f}; {rssb:.0f} |".format(
    disks=j["disks"], contacts=j["contacts"], ns=j["ns_per_contact_update"], cns=j["cpu_ns_per_contact_update"],
    ms=j["ms_per_step"], cms=j["cpu_ms_per_step"], it=j["iterations_per_step"], mss=ms_sweep,
    b=j["bytes_per_disk"], rss=j["peak_rss_bytes_per_disk"], rssb=j["peak_rss_build_bytes_per_disk"]))'
done
