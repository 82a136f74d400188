#!/bin/bash
# forage compare as a Slurm job (docs/cluster.md). tests/slurm_cluster_test.cpp
# submits this very file.
#
#   sbatch [sbatch options] tools/cluster/compare.sbatch OUT_DIR [forage compare options]
#
# A job that was cancelled, hit its time limit or was requeued leaves its
# finished trials in OUT_DIR (compare_plan.json, finished_trials.csv), and the
# same submission finishes the comparison (`forage compare --resume OUT_DIR`,
# which reads the plan from OUT_DIR: the options given again are not used);
# once report.md is there, submitting it again changes nothing.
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
if [[ -f $out_dir/compare_plan.json ]]; then
  arguments=(compare --resume "$out_dir" --threads "$threads")
elif [[ -f $out_dir/report.md ]]; then
  echo "forage-compare: $out_dir already holds a complete comparison (report.md is written last); nothing to do"
  exit 0
else
  arguments=(compare --out "$out_dir" --threads "$threads" "$@")
fi
exec srun --mpi=pmix --kill-on-bad-exit=1 --cpus-per-task="$threads" "$forage" "${arguments[@]}"
