#!/bin/bash
# Merges the N shard folders of an `ldy generate` array into OUT/all and
# validates the result, through merge-shards.sh (docs/cluster.md).
# slurm-submit.sh submits it with --dependency=afterok on the array, so it
# starts only when every shard finished, and is cancelled if one failed.
#
#   sbatch --dependency=afterok:ARRAY_ID scripts/cluster/slurm-merge.sbatch OUT N
#
# Environment: LDY, the ldy binary (default: ldy on PATH); LDY_CLUSTER_SCRIPTS
# as in slurm-generate.sbatch.
#SBATCH --job-name=ldy-merge
#SBATCH --cpus-per-task=1
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=ldy-merge-%j.out
set -euo pipefail

if [ $# -ne 2 ]; then
  echo "usage: sbatch $0 OUT N" >&2
  exit 2
fi
exec "${LDY_CLUSTER_SCRIPTS:-$SLURM_SUBMIT_DIR/scripts/cluster}/merge-shards.sh" "$1" "$2"
