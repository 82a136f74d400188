#!/usr/bin/env bash
# The README's main job: set up, build, then a short evolution of the CPFA on
# the embedded default scenario (uniform resources, 30-minute trials), which
# prints the best genome and where its fitness plot is.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
./build/tools/forage evolve --distribution uniform --out runs/quickstart --force --seed 1 \
  --set population=40 --set generations=20 --set trials=4 --set duration=1800
