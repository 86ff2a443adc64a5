#!/bin/bash
# Merges OUT/shard-0 .. OUT/shard-(N-1) of an `ldy generate` run into OUT/all
# and validates it. The body of every scheduler's merge job
# (slurm-merge.sbatch, k8s-generate.yaml; docs/cluster.md). A merge that was
# cut off (a full disk, a pre-emption) is finished by running this again; a
# finished one is only validated again.
#
#   scripts/cluster/merge-shards.sh OUT N
#
# Environment: LDY, the ldy binary (default: ldy on PATH).
set -euo pipefail

if [ $# -ne 2 ]; then
  echo "usage: $0 OUT N" >&2
  exit 2
fi
out=$1 count=$2
ldy=${LDY:-ldy}
shards=()
for ((i = 0; i < count; i++)); do shards+=("$out/shard-$i"); done

if [ -f "$out/all/manifest.json" ] && [ ! -e "$out/all/.ldy-merge.json" ]; then
  echo "merge-shards: $out/all is already merged"
else
  echo "merge-shards: $count shards of $out into $out/all, start $(date -u +%FT%TZ)"
  "$ldy" merge --out "$out/all" "${shards[@]}"
fi
"$ldy" validate "$out/all"
echo "merge-shards: done $(date -u +%FT%TZ)"
