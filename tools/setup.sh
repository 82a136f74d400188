#!/usr/bin/env bash
# Installs what forage needs from Debian's packages (only what is missing) and
# builds it in Release into build/. Safe to run again: it does nothing twice.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libyaml-cpp-dev libnlopt-cxx-dev libcli11-dev libfmt-dev nlohmann-json3-dev
  libboost-dev libcairo2-dev libxxhash-dev libgtest-dev libgmock-dev libbenchmark-dev
  libopenmpi-dev openmpi-bin libpugixml-dev
  libpagmo-dev
  pybind11-dev python3-dev python3-numpy python3-pytest python3-deap python3-matplotlib
)
missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if ((${#missing[@]})); then
  echo "forage setup: installing ${missing[*]}"
  sudo_prefix=""
  [[ $(id -u) -ne 0 ]] && sudo_prefix="sudo"
  $sudo_prefix apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_prefix apt-get -o DPkg::Lock::Timeout=600 install -y -qq --no-install-recommends "${missing[@]}"
fi

build_dir=${FORAGE_BUILD_DIR:-build}
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release ${FORAGE_CMAKE_ARGS:-} > /dev/null
cmake --build "$build_dir" -j "$(nproc)"
