#!/usr/bin/env bash
# Installs what cemcd needs from Debian's archive (idempotent: packages that
# are already there are not fetched again), then configures and builds, and
# puts the Python module (build/python/cemcd) on /usr/bin/python3's path.
# Usage: scripts/setup.sh [build-dir]     (default: build)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"

packages=(cmake g++ make pkg-config libeigen3-dev libtomlplusplus-dev libcli11-dev libfmt-dev
          nlohmann-json3-dev libbenchmark-dev libgtest-dev python3-numpy python3-matplotlib
          python3-pytest python3-dev pybind11-dev python3-pybind11 snakemake slurm-wlm munge
          clang libclang-rt-14-dev)  # the sanitizer and libFuzzer build (scripts/reliability_checks.sh)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

echo "setup: building in $build"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j"$(nproc)" 2>&1 | grep -E "error|warning|Error" || true
test -x "$build/standalone/cemcd" || { echo "setup: build failed" >&2; exit 1; }

# `import cemcd` for /usr/bin/python3: a .pth file in its site-packages (the
# user's when not root) naming this build's python folder; the last set-up
# run names its own checkout.
pydir="$(cd "$build" && pwd)/python"
site="$(/usr/bin/python3 -c 'import site, os; print(site.getsitepackages()[0] if os.geteuid() == 0 else site.getusersitepackages())')"
mkdir -p "$site"
echo "$pydir" > "$site/cemcd.pth"
(cd / && /usr/bin/python3 -c "import cemcd, sys; assert cemcd.__file__.startswith('$pydir'), cemcd.__file__") \
  || { echo "setup: the Python module does not import from $pydir" >&2; exit 1; }
echo "setup: done ($build/standalone/cemcd; import cemcd from $pydir)"
