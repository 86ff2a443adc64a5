#!/bin/bash
# Submits an `ldy generate` run to Slurm as N array tasks (one shard each) and
# the merge-and-validate job that waits for all of them (docs/cluster.md).
#
#   scripts/cluster/slurm-submit.sh SCENE OUT SEED N [ldy generate options...]
#
# Prints the two job ids ("ARRAY_ID MERGE_ID"). Options for sbatch itself
# (partition, account, time limit, cpus) go in SBATCH_* environment variables
# or in #SBATCH lines of copies of the two scripts. OUT must be on a
# filesystem every node sees. Environment: LDY, the ldy binary (default: ldy
# on PATH), passed on to the jobs.
set -euo pipefail

if [ $# -lt 4 ]; then
  echo "usage: $0 SCENE OUT SEED N [ldy generate options...]" >&2
  exit 2
fi
scene=$1 out=$2 seed=$3 count=$4
shift 4
case $count in
  '' | *[!0-9]* | 0) echo "slurm-submit: N must be a positive whole number, not '$count'" >&2; exit 2 ;;
esac
here=$(cd "$(dirname "$0")" && pwd)
export LDY_CLUSTER_SCRIPTS=$here
mkdir -p "$out"
array=$(sbatch --parsable --export=ALL --array="0-$((count - 1))" \
        --output="$out/ldy-generate-%A_%a.out" \
        "$here/slurm-generate.sbatch" "$scene" "$out" "$seed" "$@")
array=${array%%;*}
merge=$(sbatch --parsable --export=ALL --dependency="afterok:$array" --kill-on-invalid-dep=yes \
        --output="$out/ldy-merge-%j.out" \
        "$here/slurm-merge.sbatch" "$out" "$count")
merge=${merge%%;*}
echo "$array $merge"
