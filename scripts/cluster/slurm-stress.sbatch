#!/bin/bash
# One `ldy stress` sweep per Slurm array task (docs/cluster.md): each task
# renders and tracks its sweep's points into OUT/<sweep>/ (stress.md,
# stress.json, plots), a complete report of its own.
#
#   sbatch --array=0-5 scripts/cluster/slurm-stress.sbatch OUT [ldy stress options...]
#
# Task I runs the I-th word of LDY_SWEEPS (default: altitude fog wind sun
# shutter distractors, the six sweeps, so --array=0-5). A requeued task runs
# its sweep again from the start into the same folder; offline figures come
# out the same, real-time ones (--realtime) are measured again.
#
# Environment: LDY, the ldy binary (default: ldy on PATH); LDY_SWEEPS.
#SBATCH --job-name=ldy-stress
#SBATCH --cpus-per-task=2
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=ldy-stress-%A_%a.out
set -euo pipefail

if [ $# -lt 1 ]; then
  echo "usage: sbatch --array=0-5 $0 OUT [ldy stress options...]" >&2
  exit 2
fi
out=$1
shift
: "${SLURM_ARRAY_TASK_ID:?not an array task: submit with sbatch --array=0-(number of sweeps - 1)}"
read -r -a sweeps <<<"${LDY_SWEEPS:-altitude fog wind sun shutter distractors}"
if [ "$SLURM_ARRAY_TASK_ID" -ge "${#sweeps[@]}" ]; then
  echo "ldy-stress: task $SLURM_ARRAY_TASK_ID, but LDY_SWEEPS names ${#sweeps[@]} sweeps (${sweeps[*]})" >&2
  exit 2
fi
sweep=${sweeps[$SLURM_ARRAY_TASK_ID]}
echo "ldy-stress: sweep $sweep into $out/$sweep on $(hostname), start $(date -u +%FT%TZ)," \
     "restart ${SLURM_RESTART_COUNT:-0}"
mkdir -p "$out"
"${LDY:-ldy}" stress --sweeps "$sweep" --out "$out/$sweep" --quiet "$@"
echo "ldy-stress: sweep $sweep done $(date -u +%FT%TZ)"
