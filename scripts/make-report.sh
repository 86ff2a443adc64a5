#!/usr/bin/env bash
# Regenerates docs/report/: every method side by side on the fixed benchmark
# set (scenes/benchmark-set.yaml, the paper's six conditions), and the stress
# sweeps. About 20 minutes on 2 cores. Usage: bash scripts/make-report.sh [build-dir]
set -euo pipefail
cd "$(dirname "$0")/.."
ldy="${1:-build}/tools/ldy"
work=sets/report-work
rm -rf "$work" && mkdir -p "$work"
"$ldy" generate --scene scenes/benchmark-set.yaml --out "$work/benchmark" --seed 2018 --quiet
preds=()
for method in ldy ldy-pc2 ldy-pc1 ldy-nopc kcf csrt mil tld medianflow atm; do
  "$ldy" track --input "$work/benchmark" --method "$method" --out "$work/$method.jsonl" --quiet
  preds+=(--pred "$work/$method.jsonl")
done
"$ldy" track --input "$work/benchmark" --method ldy --full-frame --out "$work/ldy-full.jsonl" --quiet
preds+=(--pred "$work/ldy-full.jsonl")
rm -rf docs/report/benchmark docs/report/stress
"$ldy" eval --data "$work/benchmark" "${preds[@]}" --out docs/report/benchmark --quiet
"$ldy" stress --out "$work/stress" --quiet
mkdir -p docs/report/stress
cp "$work"/stress/stress.md "$work"/stress/stress.json "$work"/stress/*.png docs/report/stress/
echo "wrote docs/report/benchmark and docs/report/stress"
