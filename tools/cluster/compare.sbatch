#!/bin/bash
# forage compare as a Slurm job (docs/cluster.md). tests/slurm_cluster_test.cpp
# submits this very file.
#
#   sbatch [sbatch options] tools/cluster/compare.sbatch OUT_DIR [forage compare options]
#
# A comparison keeps no partial results (its trials take minutes, not hours):
# a job that was cancelled or hit its time limit leaves OUT_DIR without
# report.md, and the same submission runs the comparison again into it
# (`forage compare --resume`); once report.md is there, submitting it again
# changes nothing.
#
#   sbatch --dependency=afterany:JOBID tools/cluster/compare.sbatch OUT_DIR [the same options]
#
# FORAGE is the forage binary (default: forage on PATH). Ranks are --ntasks,
# threads per rank --cpus-per-task.
#SBATCH --job-name=forage-compare
#SBATCH --ntasks=2
#SBATCH --cpus-per-task=1
#SBATCH --time=02:00:00
#SBATCH --requeue
#SBATCH --open-mode=append
set -euo pipefail
if (($# < 1)); then
  echo "usage: sbatch tools/cluster/compare.sbatch OUT_DIR [forage compare options]" >&2
  exit 2
fi
out_dir=$1
shift
forage=${FORAGE:-forage}
threads=${SLURM_CPUS_PER_TASK:-1}
echo "forage-compare: job ${SLURM_JOB_ID:-} restart ${SLURM_RESTART_COUNT:-0}: ${SLURM_NTASKS:-1} ranks x $threads threads on ${SLURM_JOB_NODELIST:-}"
exec srun --mpi=pmix --kill-on-bad-exit=1 --cpus-per-task="$threads" \
  "$forage" compare --out "$out_dir" --resume --threads "$threads" "$@"
