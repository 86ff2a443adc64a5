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
conditions=()
for condition in morning-far morning-close afternoon-far afternoon-close evening-far evening-close; do
  for wind in 0 4 7; do
    name="$condition-wind$wind"
    "$ldy" land --scene "scenes/$condition.yaml" --out "$work/$name" --runs "$runs" --seed 2026 \
      --start-altitude-m 50 --start-offset-m 5 --wind-mps "$wind" --quiet || true
    mkdir -p "$out/$name"
    cp "$work/$name"/{landing.md,summary.json,timing.json,touchdown.png,touchdown-zoom.png,descent.png} "$out/$name/"
    conditions+=("$name")
  done
done
"$ldy" land --scene scenes/afternoon-far.yaml --out "$work/covered" --runs 1 --seed 2026 --start-altitude-m 50 \
  --start-offset-m 5 --wind-mps 4 --cover-at-m 15 --cover-s 1 --quiet || true
mkdir -p "$out/covered"
cp "$work/covered"/{landing.md,summary.json,timing.json,touchdown.png,touchdown-zoom.png,descent.png} "$out/covered/"
conditions+=(covered)
# The index: one row per folder, from its summary.json and timing.json.
/usr/bin/python3 - "$out" "$runs" "$(git rev-parse --short HEAD)" "$(date -u +%Y-%m-%d)" "${conditions[@]}" <<'PY'
import json, sys
out, runs, commit, day, names = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5:]
lines = ["# Closed-loop landings", "",
         f"`RUNS={runs} bash scripts/landing-campaign.sh` at {commit}, {day}. Each row is `ldy land --scene "
         f"scenes/<condition>.yaml --runs {runs} --seed 2026 --start-altitude-m 50 --start-offset-m 5 --wind-mps W`; "
         "the last adds `--cover-at-m 15 --cover-s 1` (one run). Each folder holds landing.md (every run), "
         "summary.json, timing.json, touchdown.png, touchdown-zoom.png and descent.png.", "",
         "| condition | wind (m/s) | runs | landed | on the sheet | touchdown error median / p95 / max (cm) | "
         "heading error median / max (deg) | time to land median (s) | lost-track events | highest tilt (deg) | "
         "wall clock median / max (s) |",
         "|---|---|---|---|---|---|---|---|---|---|---|"]
for name in names:
    s = json.load(open(f"{out}/{name}/summary.json"))
    t = json.load(open(f"{out}/{name}/timing.json"))
    st = s["stats"]
    wind = s["runs"][0]["wind_mean_mps"]
    label = "afternoon-far, marker covered 1 s at 15 m" if name == "covered" else name.rsplit("-wind", 1)[0]
    lines.append(f"| [{label}]({name}/landing.md) | {wind:g} | {st['runs']} | {st['landed']} | {st['on_sheet']} | "
                 f"{100*st['touchdown_error_median_m']:.1f} / {100*st['touchdown_error_p95_m']:.1f} / "
                 f"{100*st['touchdown_error_max_m']:.1f} | {st['heading_error_median_deg']:.2f} / "
                 f"{st['heading_error_max_deg']:.2f} | {st['time_to_land_median_s']:.1f} | {st['lost_events']} | "
                 f"{st['max_tilt_deg']:.1f} | {t['wall_median_s']:.1f} / {t['wall_max_s']:.1f} |")
# Every run of the 18 cells pooled (the covered run apart).
runs_all = [r for name in names if name != "covered" for r in json.load(open(f"{out}/{name}/summary.json"))["runs"]]
def quantile(v, q):
    v = sorted(v)
    if not v: return float("nan")
    x = q * (len(v) - 1); i = int(x)
    return v[i] + (v[i + 1] - v[i]) * (x - i) if i + 1 < len(v) else v[-1]
landed = [r for r in runs_all if r["outcome"] == "landed"]
errors = [r["touchdown_error_m"] for r in landed]
headings = [abs(r["heading_error_deg"]) for r in landed if r["heading_error_deg"] is not None]
on_sheet = sum(1 for r in landed if max(abs(r["touchdown_on_sheet_m"][0]), abs(r["touchdown_on_sheet_m"][1])) <= 0.5)
walls = [w["wall_s"] for name in names if name != "covered" for w in json.load(open(f"{out}/{name}/timing.json"))["runs"]]
lines += ["", "Pooled over the 18 cells:", "",
          "| runs | landed | on the sheet | touchdown error median / p95 / max (cm) | heading error median / max (deg) | wall clock median / max (s) |",
          "|---|---|---|---|---|---|",
          f"| {len(runs_all)} | {len(landed)} | {on_sheet} | {100*quantile(errors, 0.5):.1f} / {100*quantile(errors, 0.95):.1f} / "
          f"{100*quantile(errors, 1.0):.1f} | {quantile(headings, 0.5):.2f} / {quantile(headings, 1.0):.2f} | "
          f"{quantile(walls, 0.5):.1f} / {quantile(walls, 1.0):.1f} |"]
open(f"{out}/README.md", "w").write("\n".join(lines) + "\n")
PY
echo "wrote $out"
