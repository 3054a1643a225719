#!/usr/bin/env bash
# The README's second command: builds (incrementally) and runs every test.
#   1. the Release build: ctest runs the unit, io, e2e and format tests;
#   2. the smoke suite end to end (scenarios/suites/smoke.yaml: render, estimate, evaluate, report, gates);
#   3. the sanitizer build (build-fuzz/: clang-14, ASan + UBSan + libFuzzer coverage, GLASSBENCH_FUZZ):
#      the unit, io, e2e and fuzz tests under the sanitizers (any report fails the run; the suite-run
#      e2e tests, minutes each there, are left to scripts/sanitize.sh and replaced by one run of the
#      smoke suite), then every fuzz target for GLASSBENCH_FUZZ_SECONDS (default 10) from its corpus.
# GLASSBENCH_SKIP_SANITIZERS=1 skips step 3 (for a quick local loop; CI always runs it).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${GLASSBENCH_JOBS:-$(nproc)}
./scripts/build.sh
ctest --test-dir build --output-on-failure -j "$jobs"
rm -rf build/smoke_run
./build/glassbench run scenarios/suites/smoke.yaml --out build/smoke_run --quiet

if [ "${GLASSBENCH_SKIP_SANITIZERS:-0}" != 1 ]; then
  GLASSBENCH_SANITIZE_QUICK=1 ./scripts/sanitize.sh
  for target in $(./scripts/fuzz.sh --list); do
    ./scripts/fuzz.sh "$target" "${GLASSBENCH_FUZZ_SECONDS:-10}" >"build-fuzz/fuzz-$target.log" 2>&1 ||
      { tail -40 "build-fuzz/fuzz-$target.log"; echo "test.sh: fuzz target $target found a failure"; exit 1; }
    grep -h "stat::number_of_executed_units" "build-fuzz/fuzz-$target.log" | sed "s/^/fuzz $target: /"
  done
fi
