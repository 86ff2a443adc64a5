#!/bin/bash
# One shard of an `ldy generate` run per Slurm array task (docs/cluster.md).
#
#   sbatch --array=0-15 scripts/cluster/slurm-generate.sbatch SCENE OUT SEED [ldy generate options...]
#
# Task I of the array renders shard I/N (N: the array's task count) into
# OUT/shard-I through generate-shard.sh, with --resume: a task that was
# pre-empted, requeued or run a second time continues where its shard
# stopped, and a finished shard is left as it is. slurm-submit.sh submits
# this array and the merge job that waits for it. The array must be
# 0-(N-1) with step 1.
#
# Environment: LDY, the ldy binary (default: ldy on PATH); LDY_CLUSTER_SCRIPTS,
# this folder (slurm-submit.sh sets it; default: scripts/cluster under the
# folder sbatch was run in, since Slurm runs a copy of this file).
#SBATCH --job-name=ldy-generate
#SBATCH --cpus-per-task=2
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=ldy-generate-%A_%a.out
set -euo pipefail

if [ $# -lt 3 ]; then
  echo "usage: sbatch --array=0-(N-1) $0 SCENE OUT SEED [ldy generate options...]" >&2
  exit 2
fi
: "${SLURM_ARRAY_TASK_ID:?not an array task: submit with sbatch --array=0-(N-1)}"
: "${SLURM_ARRAY_TASK_COUNT:?not an array task: submit with sbatch --array=0-(N-1)}"
if [ "${SLURM_ARRAY_TASK_MIN:-}" != 0 ] ||
   [ "${SLURM_ARRAY_TASK_MAX:-}" != "$((SLURM_ARRAY_TASK_COUNT - 1))" ]; then
  echo "ldy-generate: the array must be 0-$((SLURM_ARRAY_TASK_COUNT - 1)) with step 1" \
       "(it is ${SLURM_ARRAY_TASK_MIN:-?}-${SLURM_ARRAY_TASK_MAX:-?} with ${SLURM_ARRAY_TASK_COUNT} tasks)" >&2
  exit 2
fi
scripts=${LDY_CLUSTER_SCRIPTS:-$SLURM_SUBMIT_DIR/scripts/cluster}
scene=$1 out=$2 seed=$3
shift 3
LDY_THREADS=${SLURM_CPUS_PER_TASK:-0} LDY_RESTART=${SLURM_RESTART_COUNT:-0} \
  exec "$scripts/generate-shard.sh" "$scene" "$out" "$seed" "$SLURM_ARRAY_TASK_ID" "$SLURM_ARRAY_TASK_COUNT" "$@"
