#!/usr/bin/env bash
# Builds the libFuzzer harnesses of fuzz/ (clang-14, AddressSanitizer and
# UndefinedBehaviorSanitizer) in build-fuzz/ and runs each for SECONDS,
# JOBS at a time, starting from the seed corpus fuzz/corpus/<harness>/ plus
# the repository's own files of that kind (docs/reliability.md, "Fuzzing").
#
#   bash scripts/fuzz.sh [SECONDS] [HARNESS...]    (default 60 s, every harness)
#
# New inputs the fuzzer finds go to build-fuzz/corpus/<harness>/ (kept
# between runs); a crash, a sanitizer report, a hang (over 10 s) or an
# error message that does not name the file stops that harness and leaves
# the input in build-fuzz/findings/<harness>/. Prints each harness's
# executions, and the total; exits 1 if any harness found something.
# Environment: JOBS (default: the number of cores), CXX_FUZZ (clang++-14),
# FUZZ_SEED (libFuzzer's -seed; default: a new one each run; .ci/run fixes it).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
case $seconds in '' | *[!0-9]*) echo "usage: $0 [SECONDS] [HARNESS...]" >&2; exit 2 ;; esac
jobs=${JOBS:-$(nproc)}
all=(scene recipe ground_truth predictions voc reader_rules onnx_metadata model image video)
harnesses=("$@")
if [ $# -eq 0 ]; then harnesses=("${all[@]}"); fi

bash scripts/install-deps.sh --fuzz >/dev/null
mkdir -p build-fuzz
cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER="${CXX_FUZZ:-clang++-14}" -DLDY_BUILD_FUZZERS=ON \
  -DLDY_BUILD_TESTS=OFF -DLDY_BUILD_BENCHMARKS=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo >build-fuzz/build.log 2>&1 ||
  { tail -n 20 build-fuzz/build.log >&2; exit 1; }
targets=()
for h in "${harnesses[@]}"; do targets+=("${h}_fuzzer"); done
cmake --build build-fuzz -j"$(nproc)" --target "${targets[@]}" >>build-fuzz/build.log 2>&1 ||
  { tail -n 30 build-fuzz/build.log >&2; exit 1; }

# The repository's own inputs join the committed seeds.
seed_extra() {
  case $1 in
    scene) grep -L '^recipe:' scenes/*.yaml ;;   # a recipe is a file with a top-level `recipe` key
    recipe) grep -l '^recipe:' scenes/*.yaml ;;
    onnx_metadata | model) ls tests/tracker/models/*.onnx ;;
  esac
}

run_one() {
  local h=$1 work=build-fuzz/corpus/$1 findings=build-fuzz/findings/$1 log=build-fuzz/logs/$1.log
  mkdir -p "$work" "$findings" build-fuzz/logs
  local seeds=()
  [ -d "fuzz/corpus/$h" ] && seeds+=("fuzz/corpus/$h")
  local extra
  extra=$(seed_extra "$h")
  if [ -n "$extra" ]; then
    mkdir -p "build-fuzz/seeds/$h"
    for f in $extra; do cp "$f" "build-fuzz/seeds/$h/"; done
    seeds+=("build-fuzz/seeds/$h")
  fi
  # -rss_limit_mb: a parser must not need more than 2 GB for any input.
  ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=0 UBSAN_OPTIONS=print_stacktrace=1 \
    "build-fuzz/fuzz/${h}_fuzzer" "$work" "${seeds[@]}" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 -artifact_prefix="$findings/" \
    ${FUZZ_SEED:+-seed="$FUZZ_SEED"} >"$log" 2>&1
}

for h in "${harnesses[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
  run_one "$h" &
done
wait || true

status=0
total=0
printf '%-16s %12s %10s %8s  %s\n' harness executions exec/s corpus result
for h in "${harnesses[@]}"; do
  log=build-fuzz/logs/$h.log
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -n 1)
  corpus=$(find "build-fuzz/corpus/$h" -type f | wc -l)
  if grep -qE 'ERROR: (AddressSanitizer|libFuzzer|LeakSanitizer)|runtime error:|ldy fuzz: |==ERROR|deadly signal|Timeout' "$log"; then
    result="FOUND: $(grep -m1 -E 'ERROR:|runtime error:|ldy fuzz: |Timeout|deadly signal' "$log" | cut -c1-100); input in build-fuzz/findings/$h/"
    status=1
  else
    result=ok
  fi
  printf '%-16s %12s %10s %8s  %s\n' "$h" "${execs:-?}" "${rate:-?}" "$corpus" "$result"
  total=$((total + ${execs:-0}))
done
echo "fuzz: $total executions in all, ${seconds} s per harness, $jobs at a time"
exit $status
