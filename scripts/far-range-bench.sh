#!/usr/bin/env bash
# The far-range figures of docs/benchmarks.md, in one run: false outputs with
# no marker in view, the benchmark set, the stress altitude and distractor
# sweeps (real time and offline), the first lock at 50 m on the six Table 5
# presets, and README command 1's descent in real time. Time it on an idle
# machine: the real-time figures depend on the clock.
#
#   bash scripts/far-range-bench.sh [WORK_DIR]   (default: runs/far-range-bench)
#
# Each step writes its results under WORK_DIR and prints one summary line;
# sets it needs are generated there first (about 10 min on 2 cores), the rest
# takes about 20 min.
set -euo pipefail
cd "$(dirname "$0")/.."
LDY=${LDY:-build/tools/ldy}
WORK=${1:-runs/far-range-bench}
mkdir -p "$WORK"

# 1. No marker in view: 1,080 frames of look-alikes.
if [ ! -f "$WORK/no-marker/groundtruth.jsonl" ]; then
  rm -rf "$WORK/no-marker"
  "$LDY" generate --scene scenes/training-no-marker.yaml --out "$WORK/no-marker" --sequences 12 --frames 90 \
    --seed 4242 --quiet
fi
echo "no marker in view: $("$LDY" track --input "$WORK/no-marker" --out "$WORK/no-marker.jsonl" 2>&1 | tail -1)"

# 2. The benchmark set (seed 2018, 774 frames).
if [ ! -f "$WORK/benchmark/groundtruth.jsonl" ]; then
  rm -rf "$WORK/benchmark"
  "$LDY" generate --scene scenes/benchmark-set.yaml --out "$WORK/benchmark" --seed 2018 --quiet
fi
echo "benchmark set: $("$LDY" track --input "$WORK/benchmark" --out "$WORK/benchmark.jsonl" 2>&1 | tail -1)"

# 3. Stress sweeps from an empty track, offline and in real time.
mkdir -p "$WORK/stress"
for ground in concrete grass asphalt; do
  for seed in 11 12 13; do
    sweeps=altitude
    [ "$ground" = concrete ] && sweeps="altitude distractors"
    [ -f "$WORK/stress/$ground-$seed/stress.md" ] || "$LDY" stress --out "$WORK/stress/$ground-$seed" --sweeps $sweeps --methods ldy --realtime --ground "$ground" \
      --seed "$seed" > "$WORK/stress/$ground-$seed.log" 2>&1
    grep '^| ldy' "$WORK/stress/$ground-$seed/stress.md" | sed "s/^/stress $ground $seed: /"
  done
done

# 4. First lock at 50 m on each Table 5 preset, real time, 20 frames.
for preset in morning-far afternoon-far evening-far morning-close afternoon-close evening-close; do
  scene="$WORK/first-lock/$preset.yaml"
  mkdir -p "$WORK/first-lock"
  sed -e 's/^\(  start_altitude_m:\).*/\1 50/' -e 's/^\(  end_altitude_m:\).*/\1 45/' "scenes/$preset.yaml" > "$scene"
  for seed in 1001 1002 1003; do
    out="$WORK/first-lock/$preset-$seed"
    [ -f "$out/groundtruth.jsonl" ] || { rm -rf "$out"; "$LDY" render --scene "$scene" --seed "$seed" --frames 20 --out "$out" --quiet; }
    "$LDY" track --input "$out" --out "$out.jsonl" --realtime --quiet
    python3 scripts/first-lock.py "$out" "$out.jsonl" | sed "s/^/first lock $preset $seed: /"
  done
done

# 5. README command 1's descent in real time.
[ -f "$WORK/descent/groundtruth.jsonl" ] || { rm -rf "$WORK/descent"; "$LDY" render --out "$WORK/descent" --quiet; }
echo "descent, real time: $("$LDY" track --input "$WORK/descent" --out "$WORK/descent.jsonl" --realtime 2>&1 | tail -2 | tr '\n' ' ')"

# 6. Bright concrete under key exposure, 50 m to 10 m (afternoon-far with
# exposure mode key), three unseen seeds, offline.
mkdir -p "$WORK/key-concrete"
sed -e 's/^\(  mode:\) auto .*/\1 key/' scenes/afternoon-far.yaml > "$WORK/key-concrete/scene.yaml"
for seed in 1001 1002 1003; do
  out="$WORK/key-concrete/$seed"
  [ -f "$out/groundtruth.jsonl" ] || { rm -rf "$out"; "$LDY" render --scene "$WORK/key-concrete/scene.yaml" --seed "$seed" --out "$out" --quiet; }
  echo "key exposure, concrete, seed $seed: $("$LDY" track --input "$out" --out "$out.jsonl" 2>&1 | tail -1)"
done
