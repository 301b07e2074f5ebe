#!/usr/bin/env bash
# Installs every build, test and run dependency of kirchhoff from Debian 12's packages.
# Idempotent; must run as root (or through sudo). Usage: scripts/setup.sh
set -euo pipefail
packages=(
  build-essential cmake pkg-config git python3
  libboost-dev libmpfr-dev libgmp-dev libgsl-dev
  libeigen3-dev libceres-dev libgoogle-glog-dev libgflags-dev
  nlohmann-json3-dev libcli11-dev
  libplplot-dev plplot-driver-cairo
  libflint-arb-dev libflint-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libopenmpi-dev openmpi-bin
  doxygen
  python3-vtk9
  clang libclang-rt-14-dev libomp-dev valgrind
  universal-ctags
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: installed ${missing[*]}"
