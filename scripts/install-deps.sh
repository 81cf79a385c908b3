#!/usr/bin/env bash
# Installs the Debian 12 packages gaitopt builds against, skipping those already present.
# libblas-dev and liblapack-dev are named so that the reference BLAS, not OpenBLAS (the first
# choice of a dependency of python3-matplotlib), is the one under IPOPT's MUMPS: the fixed runs'
# record (tests/fixed_runs/) is of it, and their IPOPT results differ under OpenBLAS in the last digits.
set -euo pipefail
packages=(
  cmake make g++ git pkg-config
  libeigen3-dev libnlopt-cxx-dev libboost-dev libmujoco-dev libosmesa6-dev ffmpeg
  libcli11-dev nlohmann-json3-dev python3 python3-matplotlib
  libgtest-dev libgmock-dev libbenchmark-dev
  coinor-libipopt-dev libblas-dev liblapack-dev
  libopenmpi-dev openmpi-bin
  pybind11-dev python3-dev python3-numpy python3-pytest
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install-deps: installing ${missing[*]}" >&2
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
