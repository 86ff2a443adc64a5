#!/usr/bin/env bash
# The whole test suite built with AddressSanitizer and
# UndefinedBehaviorSanitizer (GCC, -fno-sanitize-recover: any report fails
# its test) in build-asan/, then run by ctest (docs/reliability.md,
# "Sanitizers"). .ci/run runs it after the normal build and tests.
#
#   bash scripts/sanitize.sh [ctest options...]
#
# Leak reports inside system libraries that ldy cannot free (OpenCV's and
# FFmpeg's plugin loaders, fontconfig) are suppressed by
# scripts/sanitizers/lsan.supp; every leak in ldy's own code still fails.
set -euo pipefail
cd "$(dirname "$0")/.."
here=$PWD
cmake -S . -B build-asan -DLDY_SANITIZE=address,undefined -DLDY_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-asan -j"$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:detect_stack_use_after_return=0
export LSAN_OPTIONS=suppressions=$here/scripts/sanitizers/lsan.supp:print_suppressions=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir build-asan --output-on-failure -j"$(nproc)" "$@"
