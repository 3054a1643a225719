#!/usr/bin/env bash
# The README's second command: builds (incrementally) and runs every test.
#   1. the Release build: ctest runs the unit, io, e2e and format tests;
#   2. the smoke suite end to end (scenarios/suites/smoke.yaml: render, estimate, evaluate, report, gates);
#   3. the io tests again, built with AddressSanitizer + UBSan (any report fails the run);
#   4. the fuzz targets of the file readers (clang-14, ASan + UBSan + libFuzzer; docs/reliability.md): their
#      corpora and regression inputs replayed, then each fuzzed for GLASSBENCH_FUZZ_SECONDS (default 10).
#      The whole suite under the sanitizers is scripts/sanitize.sh (too long for CI; see docs/reliability.md).
# GLASSBENCH_SKIP_SANITIZERS=1 skips steps 3 and 4 (for a quick local loop; CI always runs them).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${GLASSBENCH_JOBS:-$(nproc)}
./scripts/build.sh
ctest --test-dir build --output-on-failure -j "$jobs"
rm -rf build/smoke_run
./build/glassbench run scenarios/suites/smoke.yaml --out build/smoke_run --quiet

if [ "${GLASSBENCH_SKIP_SANITIZERS:-0}" != 1 ]; then
  generator=()
  if command -v ninja >/dev/null 2>&1 && [ ! -f build-asan/Makefile ]; then generator=(-G Ninja); fi
  cmake -S . -B build-asan "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGLASSBENCH_SANITIZE=ON \
        -DGLASSBENCH_BUILD_BENCHMARKS=OFF >/dev/null
  cmake --build build-asan -j "$jobs" --target io_tests
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan -L io --output-on-failure -j "$jobs"
  ./scripts/fuzz.sh --ci "${GLASSBENCH_FUZZ_SECONDS:-10}"
fi
