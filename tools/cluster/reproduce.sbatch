#!/bin/bash
# One job of `forage reproduce` on Slurm, as tools/cluster/reproduce.sh submits
# it (docs/cluster.md): as a task of a job array, the evolution of the
# distribution at its index (0 uniform, 1 clustered, 2 powerlaw, 3 jumble,
# 4 mystery); as a plain job, the rest of the study: whatever is unfinished,
# a cut-off evolution included, then the library, the calibrations, the
# comparisons and report.md.
#
#   sbatch [sbatch options] tools/cluster/reproduce.sbatch STUDY_DIR SCALE SEED
#
# Every stage saves its state as it goes, so a job cancelled, cut at its time
# limit or requeued is continued by the same submission. FORAGE is the forage
# binary (default: forage on PATH); threads are --cpus-per-task.
#SBATCH --job-name=forage-reproduce
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=2
#SBATCH --time=12:00:00
#SBATCH --requeue
#SBATCH --open-mode=append
set -euo pipefail
if (($# != 3)); then
  echo "usage: sbatch tools/cluster/reproduce.sbatch STUDY_DIR SCALE SEED" >&2
  exit 2
fi
study=$1
scale=$2
seed=$3
forage=${FORAGE:-forage}
threads=${SLURM_CPUS_PER_TASK:-1}
distributions=(uniform clustered powerlaw jumble mystery)
only=()
if [[ -n ${SLURM_ARRAY_TASK_ID:-} ]]; then
  only=(--evolve-only "${distributions[$SLURM_ARRAY_TASK_ID]}")
fi
echo "forage-reproduce: job ${SLURM_JOB_ID:-} task ${SLURM_ARRAY_TASK_ID:-none} restart ${SLURM_RESTART_COUNT:-0}: $threads threads on ${SLURM_JOB_NODELIST:-}"
exec "$forage" reproduce --out "$study" --scale "$scale" --seed "$seed" --threads "$threads" "${only[@]}"
