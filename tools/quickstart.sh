#!/usr/bin/env bash
# The README's main job: set up, build, then evaluate the published CPFA_u set
# on the default scenario.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
./build/tools/forage evaluate CPFA_u --distribution uniform --trials 20
