#!/usr/bin/env bash
# The README's test command: set up, build, run the whole GoogleTest suite.
set -euo pipefail
cd "$(dirname "$0")/.."
FORAGE_TEST_DEPS=1 bash tools/setup.sh
build_dir=${FORAGE_BUILD_DIR:-build}
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)"
