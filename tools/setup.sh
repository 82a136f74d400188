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
  libavcodec-dev libavformat-dev libavutil-dev libswscale-dev
)
# The browser viewer's tests (tools/run_tests.sh sets FORAGE_TEST_DEPS=1):
# Debian's chromium, driven by playwright-core from tests/viewer/package-lock.json.
# qemu-user runs the build on an emulated CPU without AVX (tests/cpu_without_avx_test.cpp).
if [[ ${FORAGE_TEST_DEPS:-0} == 1 ]]; then
  packages+=(chromium qemu-user)
  # A Node.js from elsewhere (nodesource's bundles npm) conflicts with Debian's npm package.
  command -v npm > /dev/null || packages+=(nodejs npm)
fi
missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if ((${#missing[@]})); then
  echo "forage setup: installing ${missing[*]}"
  sudo_prefix=""
  [[ $(id -u) -ne 0 ]] && sudo_prefix="sudo"
  $sudo_prefix apt-get -o DPkg::Lock::Timeout=600 update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_prefix apt-get -o DPkg::Lock::Timeout=600 install -y -qq --no-install-recommends "${missing[@]}"
fi

stamp=tests/viewer/node_modules/.forage-lock
if [[ ${FORAGE_TEST_DEPS:-0} == 1 ]] && ! cmp -s tests/viewer/package-lock.json "$stamp"; then
  echo "forage setup: installing the viewer test driver (npm ci in tests/viewer)"
  (cd tests/viewer && npm ci --no-audit --no-fund --loglevel=error)
  cp tests/viewer/package-lock.json "$stamp"
fi

build_dir=${FORAGE_BUILD_DIR:-build}
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release ${FORAGE_CMAKE_ARGS:-} > /dev/null
cmake --build "$build_dir" -j "$(nproc)"
