#!/usr/bin/env bash
# Fuzzes one reader with libFuzzer (clang-14, ASan + UBSan; docs/reliability.md):
#   scripts/fuzz.sh TARGET SECONDS     e.g. scripts/fuzz.sh model 600
#   scripts/fuzz.sh --list             the targets (tests/fuzz/*_fuzz.cc)
#   scripts/fuzz.sh --replay           every corpus and regression input once, no fuzzing
#   scripts/fuzz.sh --ci SECONDS       CI: the file-reader targets only (no simulator or engine to build):
#                                      their inputs replayed, then each fuzzed for SECONDS with the
#                                      fixed seed 1 (the same inputs in the same order on every run)
# Builds into build-fuzz/ (GLASSBENCH_FUZZ=ON), starts from tests/fuzz/corpus/TARGET (never modified:
# new inputs go to build-fuzz/corpus/TARGET) and writes a crashing input to build-fuzz/findings/TARGET/.
# A finding exits non-zero; add the input to tests/fuzz/regressions/TARGET/ with the fix.
# GLASSBENCH_FUZZ_JOBS runs that many fuzzing processes of the target at once (default 1);
# GLASSBENCH_FUZZ_SEED fixes libFuzzer's seed (default: from the clock).
set -euo pipefail
cd "$(dirname "$0")/.."
list() { for f in tests/fuzz/*_fuzz.cc; do basename "$f" _fuzz.cc; done; }
if [ "${1:-}" = --list ]; then list; exit 0; fi
if [ $# -lt 1 ] || { [ "$1" != --replay ] && [ $# -ne 2 ]; }; then
  echo "usage: scripts/fuzz.sh TARGET SECONDS | --ci SECONDS | --replay | --list" >&2
  exit 2
fi
command -v clang++-14 >/dev/null || { echo "fuzz.sh: clang++-14 is needed (apt-get install clang-14 libclang-rt-14-dev)" >&2; exit 2; }
generator=()
if command -v ninja >/dev/null 2>&1 && [ ! -f build-fuzz/Makefile ]; then generator=(-G Ninja); fi
CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DGLASSBENCH_FUZZ=ON -DGLASSBENCH_BUILD_BENCHMARKS=OFF >/dev/null
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export GLASSBENCH_ABORT_ON_CHECK=1
jobs=${GLASSBENCH_JOBS:-$(nproc)}

if [ "$1" = --replay ]; then
  cmake --build build-fuzz -j "$jobs" --target fuzz_targets
  ctest --test-dir build-fuzz -L fuzz --output-on-failure -j "$jobs"
  exit 0
fi

if [ "$1" = --ci ]; then
  cmake --build build-fuzz -j "$jobs" --target fuzz_file_targets
  file_targets=$(list | grep -v '_yaml$')
  ctest --test-dir build-fuzz -L fuzz --output-on-failure -j "$jobs" \
    -R "^fuzz_replay_($(echo $file_targets | tr ' ' '|'))\$"
  for t in $file_targets; do
    log=build-fuzz/fuzz-$t.log
    if ! GLASSBENCH_FUZZ_SEED=1 "$0" "$t" "$2" >"$log" 2>&1; then
      tail -60 "$log"
      echo "fuzz.sh: fuzz_$t found a failure (input in build-fuzz/findings/$t/)" >&2
      exit 1
    fi
    echo "fuzz_$t: $(grep -h 'stat::number_of_executed_units' "$log" | awk '{print $2}') inputs in $2 s, no finding"
  done
  exit 0
fi

target=$1 seconds=$2
[ -f "tests/fuzz/${target}_fuzz.cc" ] || { echo "fuzz.sh: no target '$target' (scripts/fuzz.sh --list)" >&2; exit 2; }
cmake --build build-fuzz -j "$jobs" --target "fuzz_$target"
work=build-fuzz/corpus/$target findings=build-fuzz/findings/$target
mkdir -p "$work" "$findings"
seeds=(tests/fuzz/corpus/"$target")
[ -d "tests/fuzz/regressions/$target" ] && seeds+=("tests/fuzz/regressions/$target")
dict=()
[ -f "tests/fuzz/dictionaries/$target.dict" ] && dict=(-dict="tests/fuzz/dictionaries/$target.dict")
fork=()
[ "${GLASSBENCH_FUZZ_JOBS:-1}" -gt 1 ] && fork=(-fork="$GLASSBENCH_FUZZ_JOBS")
[ -n "${GLASSBENCH_FUZZ_SEED:-}" ] && fork+=(-seed="$GLASSBENCH_FUZZ_SEED")
echo "fuzz.sh: fuzz_$target for ${seconds} s (corpus $work, findings $findings)"
"build-fuzz/tests/fuzz/fuzz_$target" "$work" "${seeds[@]}" "${dict[@]}" "${fork[@]}" \
  -max_total_time="$seconds" -timeout=20 -rss_limit_mb=4096 -max_len=65536 \
  -artifact_prefix="$findings/" -print_final_stats=1
