#!/usr/bin/env bash
# Installs the Debian 12 packages evenmesh builds with, if any is missing, then configures and builds, and
# installs the Python module for Debian's python3.
# Idempotent and quiet when everything is already there. Usage: tools/setup.sh [--peers] [build-dir] [cmake args...]
# --peers also installs the other remeshers bench/peers/compare.sh compares against (CGAL); never needed otherwise.
# --packages-only [package...] installs what is missing, with the packages named, and stops (tools/fuzz.sh
# and tools/sanitize.sh configure their own builds).
set -euo pipefail
cd "$(dirname "$0")/.."
peers=0
packages_only=0
if [ "${1:-}" = "--peers" ]; then
  peers=1
  shift
elif [ "${1:-}" = "--packages-only" ]; then
  packages_only=1
  shift
fi

packages=(
  g++ cmake make pkg-config
  libtbb-dev libembree-dev libeigen3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev libfast-float-dev libstb-dev
  libsuitesparse-dev
  libopenmpi-dev openmpi-bin
  python3-dev pybind11-dev python3-numpy python3-pytest python3-meshio
)
[ "$peers" -eq 1 ] && packages+=(libcgal-dev)
[ "$packages_only" -eq 1 ] && packages+=("$@")
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo_cmd apt-get update -qq
  $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

[ "$packages_only" -eq 1 ] && exit 0

build_dir="${1:-build}"
shift || true
if [ ! -f "$build_dir/CMakeCache.txt" ]; then
  # EVENMESH_WERROR=ON in the environment (CI sets it) makes every warning an error.
  cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release ${EVENMESH_WERROR:+-DEVENMESH_WERROR=$EVENMESH_WERROR} "$@" \
    >/dev/null
fi
cmake --build "$build_dir" -j"$(nproc)" 2>&1 | grep -E "error|warning|Error" || true
# The grep above only filters the build log; fail if the build itself failed.
cmake --build "$build_dir" -j"$(nproc)" >/dev/null
# The Python module goes where Debian's python3 finds it (/usr/local/lib/python3.X/dist-packages).
if grep -q "^EVENMESH_PYTHON_SITE:" "$build_dir/CMakeCache.txt" 2>/dev/null; then
  site=$(sed -n 's/^EVENMESH_PYTHON_SITE:PATH=//p' "$build_dir/CMakeCache.txt")
  sudo_cmd=""
  [ -w "$(dirname "$site")" ] || [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd cmake --install "$build_dir" --component python >/dev/null
fi
