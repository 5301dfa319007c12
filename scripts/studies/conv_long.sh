#!/usr/bin/env bash
# A longer convergence study of the steady shears' dt and tol , beside the `conv` study of
# run_studies.py (400 disks to gamma 0.3, 3 seeds, where the cemented sample is still collapsing):
# the same 400-disk samples and confinement at sigma* = 0.02, sheared to gamma 2.0, 5 seeds, the steady
# measures over gamma >= 1.2 (scripts/studies/conv_long.py). About 40 min of CPU for the 20 base runs.
#   scripts/studies/conv_long.sh [OUT] [CEMCD]     (defaults: /tmp/conv-long, build/standalone/cemcd)
#   CONV_LONG_SETTINGS="0.004:1e-05 0.002:1e-05 0.001:1e-05 0.002:3e-06" CONV_LONG_SEEDS="1 2 3 4 5"
#   CONV_LONG_RUPTURE=displacement|plastic   (default: the conv case's contact.rupture, "plastic";
#                                             the committed runs were "displacement")
# then: /usr/bin/python3 scripts/studies/conv_long.py results/conv-long/runs.csv LABEL=OUT
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="${1:-/tmp/conv-long}"
cemcd="$(realpath "${2:-$here/build/standalone/cemcd}")"
settings="${CONV_LONG_SETTINGS:-0.004:1e-05 0.002:1e-05 0.001:1e-05 0.002:3e-06}"
seeds="${CONV_LONG_SEEDS:-1 2 3 4 5}"
rupture="${CONV_LONG_RUPTURE:-}"
src="$here/results/small/cases"
mkdir -p "$out/cases" "$out/runs" "$out/logs"
for s in $seeds; do
  sed "s/^seed = 1$/seed = $s/" "$src/conv_sample_seed1.toml" > "$out/cases/conv_sample_seed$s.toml"
  for st in $settings; do
    f="${st%%:*}"; t="${st##*:}"
    tmax="$(/usr/bin/python3 -c "print(100 * $t)")"
    sed -e "s|conv_sample_seed1|conv_sample_seed$s|" -e "s/^tol = 1e-05$/tol = $t/" -e "s/^tol_max = 0.001$/tol_max = $tmax/" \
        -e "s/^gamma_max = 0.3$/gamma_max = 2.0/" -e "s/^step_fraction = 0.002$/step_fraction = $f/" \
        "$src/conv_seed1_sf0.002_tol1e-05.toml" > "$out/cases/cs_seed${s}_sf${f}_tol${t}.toml"
    if [ -n "$rupture" ]; then
      c="$out/cases/cs_seed${s}_sf${f}_tol${t}.toml"
      if grep -q '^rupture = ' "$c"; then sed -i "s/^rupture = .*/rupture = \"$rupture\"/" "$c"
      else printf '\n[contact]\nrupture = "%s"\n' "$rupture" >> "$c"; fi
    fi
  done
done
run() {  # a finished run (summary.json) is kept
  local n; n="$(basename "$1" .toml)"
  [ -f "$out/runs/$n/summary.json" ] || "$cemcd" run "$1" --out "$out/runs/$n" > "$out/logs/$n.log" 2>&1
  echo "conv_long: $n done"
}
export -f run; export out cemcd
ls "$out"/cases/conv_sample_seed*.toml | xargs -P2 -I{} bash -c 'run {}'
ls "$out"/cases/cs_*.toml | xargs -P2 -I{} bash -c 'run {}'
