#!/bin/bash
# `ldy generate` killed with SIGKILL at 10 moments spread over its run (from
# outside, at times drawn from a fixed seed), then resumed with --resume:
# each result must equal an uninterrupted run file for file (diff -r) and
# pass `ldy validate`.
#
#   tests/tools/kill_resume_test.sh LDY SOURCE_DIR
set -euo pipefail
ldy=$(realpath "$1")
src=$(realpath "$2")
t=$(mktemp -d "${TMPDIR:-/tmp}/ldy-kill-test.XXXXXX")
trap 'rm -rf "$t"' EXIT
fail() { echo "kill_resume_test: FAILED: $*" >&2; exit 1; }
args=(--scene "$src/scenes/default.yaml" --sequences 4 --frames 6 --seed 5 --threads 2 --quiet)

now_ms() { date +%s%3N; }
start=$(now_ms)
"$ldy" generate "${args[@]}" --out "$t/reference"
run_ms=$(($(now_ms) - start))
[ "$run_ms" -ge 200 ] || fail "the reference run took only $run_ms ms: too short to kill in the middle"

RANDOM=2018  # the same moments on every run
interrupted=0 moments=()
for round in $(seq 10); do
  # A moment in 5-95 % of the uninterrupted run's time.
  delay_ms=$((run_ms * (5 + RANDOM % 91) / 100))
  moments+=("$delay_ms")
  out=$t/run-$round
  "$ldy" generate "${args[@]}" --out "$out" &
  pid=$!
  sleep "$(printf '%d.%03d' $((delay_ms / 1000)) $((delay_ms % 1000)))"
  if kill -KILL "$pid" 2>/dev/null; then
    wait "$pid" 2>/dev/null && fail "round $round: the killed run exited 0"
    if [ ! -f "$out/manifest.json" ]; then interrupted=$((interrupted + 1)); fi
  else
    wait "$pid" || fail "round $round: the run failed before the kill"
  fi
  "$ldy" generate "${args[@]}" --out "$out" --resume || fail "round $round: --resume failed after a kill at $delay_ms ms"
  diff -r "$t/reference" "$out" >"$t/diff.txt" 2>&1 ||
    fail "round $round (killed at $delay_ms ms): differs from the uninterrupted run: $(head -n 5 "$t/diff.txt")"
  "$ldy" validate "$out" >/dev/null || fail "round $round: ldy validate rejects the resumed dataset"
  rm -rf "$out"
done
# Most moments must really have cut a run short (a kill after the end tests nothing).
[ "$interrupted" -ge 8 ] || fail "only $interrupted of 10 kills interrupted the run (run $run_ms ms)"
echo "kill_resume_test: passed: $interrupted of 10 runs killed mid-run (at ${moments[*]} ms of $run_ms ms)," \
     "each resumed to the uninterrupted run's bytes"
