#!/bin/bash
# Waits until every shard OUT/shard-0 .. OUT/shard-(N-1) is finished (its
# manifest.json written, no .ldy-run.json left). For schedulers without job
# dependencies: the Kubernetes merge Job runs it first (k8s-generate.yaml).
#
#   scripts/cluster/wait-for-shards.sh OUT N [POLL_SECONDS]
set -euo pipefail

if [ $# -lt 2 ]; then
  echo "usage: $0 OUT N [POLL_SECONDS]" >&2
  exit 2
fi
out=$1 count=$2 poll=${3:-30}
while :; do
  finished=0
  for ((i = 0; i < count; i++)); do
    if [ -f "$out/shard-$i/manifest.json" ] && [ ! -e "$out/shard-$i/.ldy-run.json" ]; then
      finished=$((finished + 1))
    fi
  done
  echo "wait-for-shards: $finished of $count shards finished"
  [ "$finished" -lt "$count" ] || exit 0
  sleep "$poll"
done
