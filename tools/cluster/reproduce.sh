#!/bin/bash
# forage reproduce on a Slurm cluster (docs/cluster.md): the five evolutions
# as the tasks of one job array, then the rest of the study as one job that
# starts when every task has ended (however it ended: what is unfinished, it
# finishes). One study directory, the same report.md as on one machine.
#
#   bash tools/cluster/reproduce.sh STUDY_DIR [--scale quick|paper] [--seed S] [-- sbatch options]
#
# Prints the two job ids ("array ID" and "rest ID"); the jobs' output goes to
# STUDY_DIR.logs/. The same command again
# continues an interrupted study (finished stages are skipped). FORAGE is the
# forage binary the jobs run; sbatch options after "--" go to both jobs (a
# partition, an account, --time, --cpus-per-task).
set -euo pipefail
usage="usage: bash tools/cluster/reproduce.sh STUDY_DIR [--scale quick|paper] [--seed S] [-- sbatch options]"
(($# >= 1)) || { echo "$usage" >&2; exit 2; }
study=$(realpath -m "$1")
shift
scale=quick
seed=1
while (($#)); do
  case $1 in
    --scale) scale=${2:?$usage}; shift 2 ;;
    --seed) seed=${2:?$usage}; shift 2 ;;
    --) shift; break ;;
    *) echo "reproduce.sh: unknown option '$1'; $usage" >&2; exit 2 ;;
  esac
done
script="$(dirname "$(realpath "$0")")/reproduce.sbatch"
# The jobs' output beside the study, not in it (the study directory holds
# the study alone).
logs="$study.logs"
mkdir -p "$logs"
array=$(sbatch --parsable --array=0-4 --output="$logs/evolve-%A_%a.out" "$@" "$script" "$study" "$scale" "$seed")
array=${array%%;*}
rest=$(sbatch --parsable --dependency=afterany:"$array" --output="$logs/rest-%j.out" "$@" \
  "$script" "$study" "$scale" "$seed")
rest=${rest%%;*}
echo "array $array"
echo "rest $rest"
