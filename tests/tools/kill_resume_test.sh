#!/bin/bash
# `ldy generate` killed with SIGKILL at 10 moments spread over its run (from
# outside), then resumed with --resume: each result must equal an
# uninterrupted run file for file (diff -r) and pass `ldy validate`.
#
# A moment is a point of progress, not a time: "after the k-th finished
# image" with k drawn from a fixed seed, so the test does not depend on how
# loaded the machine is (a time measured while ctest runs other tests in
# parallel can be twice the run's length a minute later).
#
#   tests/tools/kill_resume_test.sh LDY SOURCE_DIR
set -euo pipefail
ldy=$(realpath "$1")
src=$(realpath "$2")
t=$(mktemp -d "${TMPDIR:-/tmp}/ldy-kill-test.XXXXXX")
trap 'rm -rf "$t"' EXIT
fail() { echo "kill_resume_test: FAILED: $*" >&2; exit 1; }
args=(--scene "$src/scenes/default.yaml" --sequences 4 --frames 6 --seed 5 --threads 2 --quiet)

"$ldy" generate "${args[@]}" --out "$t/reference"
images=$(find "$t/reference/JPEGImages" -name '*.jpg' | wc -l)
[ "$images" -ge 20 ] || fail "the reference run wrote only $images images: too few moments to kill at"

finished_images() { find "$1/JPEGImages" -name '*.jpg' 2>/dev/null | wc -l; }

RANDOM=2018  # the same moments on every run
interrupted=0 moments=()
for round in $(seq 10); do
  # A moment in 0-85 % of the run's images (0: as soon as it starts).
  after=$((images * (RANDOM % 86) / 100))
  moments+=("$after")
  out=$t/run-$round
  "$ldy" generate "${args[@]}" --out "$out" &
  pid=$!
  while kill -0 "$pid" 2>/dev/null && [ "$(finished_images "$out")" -lt "$after" ]; do sleep 0.005; done
  if kill -KILL "$pid" 2>/dev/null; then
    wait "$pid" 2>/dev/null && fail "round $round: the killed run exited 0"
    if [ ! -f "$out/manifest.json" ]; then interrupted=$((interrupted + 1)); fi
  else
    wait "$pid" || fail "round $round: the run failed before the kill"
  fi
  "$ldy" generate "${args[@]}" --out "$out" --resume || fail "round $round: --resume failed after a kill after image $after"
  diff -r "$t/reference" "$out" >"$t/diff.txt" 2>&1 ||
    fail "round $round (killed after image $after): differs from the uninterrupted run: $(head -n 5 "$t/diff.txt")"
  "$ldy" validate "$out" >/dev/null || fail "round $round: ldy validate rejects the resumed dataset"
  rm -rf "$out"
done
# Most moments must really have cut a run short (a kill after the end tests nothing).
[ "$interrupted" -ge 8 ] || fail "only $interrupted of 10 kills interrupted the run (after images ${moments[*]} of $images)"
echo "kill_resume_test: passed: $interrupted of 10 runs killed mid-run (after images ${moments[*]} of $images)," \
     "each resumed to the uninterrupted run's bytes"
