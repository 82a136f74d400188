#!/bin/bash
# forage evolve as a Slurm job (docs/cluster.md). tests/slurm_cluster_test.cpp
# submits this very file.
#
#   sbatch [sbatch options] tools/cluster/evolve.sbatch RUN_DIR DISTRIBUTION [forage evolve options]
#
# The job starts the run in RUN_DIR, or continues the one already there
# (`forage evolve --resume`), so a job that hit its time limit, was cancelled,
# preempted or requeued is continued by the same submission, for example
# chained after it:
#
#   sbatch --dependency=afterany:JOBID tools/cluster/evolve.sbatch RUN_DIR DISTRIBUTION [the same options]
#
# On SIGTERM (time limit, scancel, requeue) forage abandons the generation in
# progress within about a second, keeping every finished one; on the warning
# of `sbatch --signal=USR1@SECONDS` it finishes the generation in progress and
# saves it. Either way it exits with status 130.
#
# FORAGE is the forage binary (default: forage on PATH); every node must run
# the same build. Ranks are --ntasks, threads per rank --cpus-per-task.
#SBATCH --job-name=forage-evolve
#SBATCH --ntasks=2
#SBATCH --cpus-per-task=1
#SBATCH --time=02:00:00
#SBATCH --requeue
#SBATCH --open-mode=append
set -euo pipefail
if (($# < 2)); then
  echo "usage: sbatch tools/cluster/evolve.sbatch RUN_DIR DISTRIBUTION [forage evolve options]" >&2
  exit 2
fi
run_dir=$1
distribution=$2
shift 2
forage=${FORAGE:-forage}
threads=${SLURM_CPUS_PER_TASK:-1}
echo "forage-evolve: job ${SLURM_JOB_ID:-} restart ${SLURM_RESTART_COUNT:-0}: ${SLURM_NTASKS:-1} ranks x $threads threads on ${SLURM_JOB_NODELIST:-}"
# --mpi=pmix: one MPI job over all tasks (rank 0 runs the GA and writes
# RUN_DIR, every rank runs trials). --cpus-per-task is passed on because srun
# of Slurm 22.05 does not take it from sbatch. --kill-on-bad-exit: when one
# rank fails, the others are stopped at once instead of waiting for them.
exec srun --mpi=pmix --kill-on-bad-exit=1 --cpus-per-task="$threads" \
  "$forage" evolve --distribution "$distribution" --out "$run_dir" --resume --threads "$threads" "$@"
