#!/usr/bin/env bash
# Evolve CPFA parameters with pagmo's CMA-ES from the command line, at the
# budget of forage's GA, then evaluate the result on fresh seeds.
#   bash examples/pagmo_cmaes.sh [OUT_DIR] [--quick]
set -euo pipefail
forage=${FORAGE:-build/tools/forage}
out=${1:-runs/pagmo_cmaes}
settings=(--set population=20 --set generations=10 --set trials=4 --set duration=900)
if [[ ${2:-} == --quick ]]; then
  settings=(--set population=8 --set generations=3 --set trials=2 --set duration=120 --set robots=6
            --set resources=200 --set arena_size=10)
fi
"$forage" evolve -d clustered --out "$out" --optimizer pagmo:cmaes --seed 1 "${settings[@]}"
"$forage" evaluate "$out/best.yaml" -d clustered --trials 10 --seed 99 "${settings[@]:6}"
