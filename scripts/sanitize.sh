#!/usr/bin/env bash
# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer (docs/reliability.md):
# builds build-fuzz/ (clang-14, GLASSBENCH_FUZZ=ON: the same build scripts/fuzz.sh uses) and runs
# every ctest test there; any sanitizer report fails the test it is in.
#   scripts/sanitize.sh                      every test (the nightly size: about an hour on 2 cores)
#   GLASSBENCH_SANITIZE_QUICK=1 scripts/sanitize.sh
#                                            CI's size: the tests that run whole suites (minutes each
#                                            under the sanitizers; tests/slow_under_sanitizers.regex,
#                                            run in the Release build by scripts/test.sh) are left out
#                                            and one run of the smoke suite by the sanitized binary
#                                            takes their place
# Extra arguments go to ctest (e.g. -R Ply).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${GLASSBENCH_JOBS:-$(nproc)}
command -v clang++-14 >/dev/null ||
  { echo "sanitize.sh: clang++-14 is needed (apt-get install clang-14 libclang-rt-14-dev)" >&2; exit 2; }
generator=()
if command -v ninja >/dev/null 2>&1 && [ ! -f build-fuzz/Makefile ]; then generator=(-G Ninja); fi
CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DGLASSBENCH_FUZZ=ON \
  -DGLASSBENCH_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-fuzz -j "$jobs"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
exclude=()
if [ "${GLASSBENCH_SANITIZE_QUICK:-0}" = 1 ]; then
  exclude=(-E "$(cat tests/slow_under_sanitizers.regex)")
fi
ctest --test-dir build-fuzz -LE format --output-on-failure -j "$jobs" "${exclude[@]}" "$@"
if [ "${GLASSBENCH_SANITIZE_QUICK:-0}" = 1 ]; then
  rm -rf build-fuzz/smoke_run
  ./build-fuzz/glassbench run scenarios/suites/smoke.yaml --out build-fuzz/smoke_run --quiet
fi
