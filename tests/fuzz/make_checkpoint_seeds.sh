#!/usr/bin/env bash
# Remakes the seeds of tests/fuzz/corpus/checkpoint from small runs (the
# committed corpus also holds what fuzzing added to them). A seed is one
# byte then a checkpoint: 0x00 and the file as written (the CRC checked),
# 0x01 and the file without its CRC (sealed by the target: the decoder
# fuzzed behind the CRC), 0x00 and the file as written before the CRC.
#   tests/fuzz/make_checkpoint_seeds.sh BUILD_DIR
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cemcd="${1:?usage: make_checkpoint_seeds.sh BUILD_DIR}/standalone/cemcd"
out="$here/tests/fuzz/corpus/checkpoint"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cat >"$work/sample9.toml" <<'CASE'
[sample]
n = 9
seed = 2
[[stage]]
kind = "aggregate"
max_time = 0.05
CASE
for c in "$here/examples/two_disks.toml" "$here/tests/cli/cases/stack.toml" "$here/tests/cli/cases/column.toml" \
         "$work/sample9.toml"; do
  name="$(basename "$c" .toml)"
  "$cemcd" run "$c" --out "$work/$name" >/dev/null 2>&1
  /usr/bin/python3 - "$work/$name/checkpoint.bin" "$out" "$name" <<'PY'
import sys
data = open(sys.argv[1], "rb").read()
out, name = sys.argv[2], sys.argv[3]
open(f"{out}/seed_{name}_raw", "wb").write(b"\x00" + data)
open(f"{out}/seed_{name}_sealed", "wb").write(b"\x01" + data[:-8])
open(f"{out}/seed_{name}_before_crc", "wb").write(b"\x00" + b"CEMCDCKP" + data[8:-8])
PY
done
ls -l "$out" | tail -n +2 | wc -l
