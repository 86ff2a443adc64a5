#!/usr/bin/env bash
# Regenerates docs/report/landing/: closed-loop landings (ldy land) from 50 m,
# start offsets up to 5 m, in calm air, 4 m/s and 7 m/s mean wind with gusts,
# over the paper's six conditions (scenes/*-far.yaml, *-close.yaml: light,
# ground, exposure, distractors), plus a marker covered for 1 s at 15 m.
# RUNS landings per condition and wind (default 50: about 10 hours on 2
# cores; each landing is 30-40 s). Usage:
#   RUNS=3 bash scripts/landing-campaign.sh [build-dir]
set -euo pipefail
cd "$(dirname "$0")/.."
ldy="${1:-build}/tools/ldy"
runs="${RUNS:-50}"
work=sets/landing-work
out=docs/report/landing
rm -rf "$work" && mkdir -p "$work"
rm -rf "$out" && mkdir -p "$out"
index="$out/README.md"
{
  echo "# Closed-loop landings"
  echo
  echo "\`RUNS=$runs bash scripts/landing-campaign.sh\` at $(git rev-parse --short HEAD), $(date -u +%Y-%m-%d)."
  echo "Each row: $runs landings of \`ldy land --scene S --runs $runs --seed 2026 --start-altitude-m 50"
  echo "--start-offset-m 5 --wind-mps W\`; the folders hold each condition's landing.md (every run),"
  echo "summary.json, touchdown.png and descent.png."
  echo
  echo "| condition | wind (m/s) | runs | landed | on the sheet | touchdown error median / p95 / max (cm) | heading error median / max (deg) | time to land median (s) | lost-track events | highest tilt (deg) | wall clock median / max (s) |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|"
} > "$index"
for condition in morning-far morning-close afternoon-far afternoon-close evening-far evening-close; do
  for wind in 0 4 7; do
    name="$condition-wind$wind"
    "$ldy" land --scene "scenes/$condition.yaml" --out "$work/$name" --runs "$runs" --seed 2026 \
      --start-altitude-m 50 --start-offset-m 5 --wind-mps "$wind" --quiet || true
    mkdir -p "$out/$name"
    cp "$work/$name"/{landing.md,summary.json,touchdown.png,descent.png} "$out/$name/"
    # The stats row of landing.md, after its header and separator.
    row=$(grep -A2 '^| runs |' "$work/$name/landing.md" | tail -1)
    echo "| [$condition]($name/landing.md) | $wind ${row}" >> "$index"
  done
done
"$ldy" land --scene scenes/afternoon-far.yaml --out "$work/covered" --runs 1 --seed 2026 --start-altitude-m 50 \
  --start-offset-m 5 --wind-mps 4 --cover-at-m 15 --cover-s 1 --quiet || true
mkdir -p "$out/covered"
cp "$work/covered"/{landing.md,summary.json,touchdown.png,descent.png} "$out/covered/"
row=$(grep -A2 '^| runs |' "$work/covered/landing.md" | tail -1)
echo "| [afternoon-far, marker covered 1 s at 15 m](covered/landing.md) | 4 ${row}" >> "$index"
echo "wrote $out"
