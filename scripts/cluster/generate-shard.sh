#!/bin/bash
# Renders shard I of N of an `ldy generate` run into OUT/shard-I, with
# --resume: a shard that was cut off continues where it stopped, a finished
# one is left as it is. The body of every scheduler's generate task
# (slurm-generate.sbatch, k8s-generate.yaml; docs/cluster.md).
#
#   scripts/cluster/generate-shard.sh SCENE OUT SEED I N [ldy generate options...]
#
# Environment: LDY, the ldy binary (default: ldy on PATH); LDY_THREADS,
# worker threads (default 0: all cores).
set -euo pipefail

if [ $# -lt 5 ]; then
  echo "usage: $0 SCENE OUT SEED I N [ldy generate options...]" >&2
  exit 2
fi
scene=$1 out=$2 seed=$3 index=$4 count=$5
shift 5
case "$index/$count" in
  *[!0-9/]* | /* | */) echo "generate-shard: I and N must be whole numbers, not '$index' and '$count'" >&2; exit 2 ;;
esac
echo "generate-shard: shard $index/$count into $out/shard-$index on $(hostname), start $(date -u +%FT%TZ)," \
     "restart ${LDY_RESTART:-0}"
mkdir -p "$out"
"${LDY:-ldy}" generate --scene "$scene" --seed "$seed" --shard "$index/$count" \
  --out "$out/shard-$index" --resume --threads "${LDY_THREADS:-0}" --quiet "$@"
echo "generate-shard: shard $index/$count done $(date -u +%FT%TZ)"
