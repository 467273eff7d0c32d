#!/usr/bin/env bash
# One shard of an lwr-batch study per task of a Slurm job array (example).
#
#   sbatch --array=0-7 scripts/slurm_array.sh --study thresholds    # N = 8 shards
#   # when every task has finished (squeue shows none, or sbatch --wait):
#   build/bin/lwr-batch merge thresholds.h5 shard_*.h5
#
# Task K of an array of N tasks runs `lwr-batch ARGS... --shard K/N`: the
# cases i of the grid with i mod N = K, into shard_K.h5. The array must be
# --array=0-(N-1) (K is SLURM_ARRAY_TASK_ID, N is SLURM_ARRAY_TASK_COUNT):
# a step (0-7:2) or an offset (1-8) would leave shards missing, which
# `lwr-batch merge` would refuse. A "%M" throttle (0-63%8) is fine.
# Every argument is passed to lwr-batch (--grid FILE or --study NAME, --save).
#
# Submit from the project's root (Slurm runs a copy of this script in the
# submission directory), with the build on a file system every node sees.
#   LWR_BATCH      the program (default: build/bin/lwr-batch)
#   LWR_SHARD_DIR  where shard_K.h5 go (default: the submission directory)
# One lwr-batch runs its cases on the task's CPUs (--cpus-per-task).
# A task cut short (time limit, node failure) leaves shard_K.h5.parts/;
# requeued (scontrol requeue JOBID_K, same K and N), it resumes from there.
#
#SBATCH --job-name=lwr-shard
#SBATCH --array=0-7
#SBATCH --cpus-per-task=2
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail

: "${SLURM_ARRAY_TASK_ID:?run this script with sbatch --array=0-(N-1)}"
K=$SLURM_ARRAY_TASK_ID
N=${SLURM_ARRAY_TASK_COUNT:?SLURM_ARRAY_TASK_COUNT not set (not a job array?)}
if [ "${SLURM_ARRAY_TASK_MIN:-0}" != 0 ] || [ "${SLURM_ARRAY_TASK_MAX:-}" != "$((N - 1))" ]; then
  echo "slurm_array.sh: the array must be --array=0-$((N - 1)) (tasks 0 .. N-1, no step); got" \
       "${SLURM_ARRAY_TASK_MIN:-?}-${SLURM_ARRAY_TASK_MAX:-?} with $N tasks" >&2
  exit 2
fi

LWR_BATCH=${LWR_BATCH:-build/bin/lwr-batch}
OUT=${LWR_SHARD_DIR:-.}/shard_$K.h5
RESUME=()
[ -d "$OUT.parts" ] && RESUME=(--resume)  # a requeued task finishes its parts

exec "$LWR_BATCH" "$@" --shard "$K/$N" --jobs "${SLURM_CPUS_PER_TASK:-1}" --quiet -o "$OUT" "${RESUME[@]}"
