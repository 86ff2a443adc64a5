#!/usr/bin/env bash
# The whole test suite built with AddressSanitizer and
# UndefinedBehaviorSanitizer (GCC, -fno-sanitize-recover: any report fails
# its test) in build-asan/, then run by ctest (docs/reliability.md,
# "Sanitizers").
#
#   bash scripts/sanitize.sh [--ci] [ctest options...]
#
# --ci leaves out the tests that take five minutes or more each under the
# sanitizers on a 2-core machine, and four of 100-250 s whose time goes to
# Slurm's daemons or Python's readers rather than to ldy's code (listed
# below, measured in docs/reliability.md), so that .ci/run stays inside its
# time limit; the full run, without --ci, runs them all.
#
# Leak reports inside system libraries that ldy cannot free (OpenCV's and
# FFmpeg's plugin loaders, fontconfig) would be suppressed by
# scripts/sanitizers/lsan.supp; every leak in ldy's own code fails.
set -euo pipefail
cd "$(dirname "$0")/.."
here=$PWD
exclude=()
if [ "${1:-}" = --ci ]; then
  shift
  slowest='^(Landing\.(AShortCalmLanding|AMarkerCoveredForASecond|TheSameSeedFliesTheSameTrajectory)'
  slowest+='|tools\.kill_resume|Training\.LossFallsAndTheMarkerIsFoundOnHeldOutFrames'
  slowest+='|Sequences/TrackedSequence\.MeetsTheShippedModelsFigures/far|cluster\.slurm'
  slowest+='|Formats\.(TorchvisionVocDetectionReadsEveryMainSet|CocoIdsAreTheSameInEverySplitFile'
  slowest+='|ExactGroundTruthScoresCocoApOneOnEveryShippedPreset))'
  exclude=(-E "$slowest")
fi
cmake -S . -B build-asan -DLDY_SANITIZE=address,undefined -DLDY_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-asan -j"$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:detect_stack_use_after_return=0
export LSAN_OPTIONS=suppressions=$here/scripts/sanitizers/lsan.supp:print_suppressions=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir build-asan --output-on-failure -j"$(nproc)" "${exclude[@]}" "$@"
