#!/usr/bin/env bash
# The suite runner's parallel stages under ThreadSanitizer (docs/reliability.md): builds build-tsan/
# (clang-14, GLASSBENCH_TSAN=ON, where datasets/parallel.h's loops run on std::thread: TSan cannot see
# inside Debian's uninstrumented libtbb), then
#   1. the parallel-loop tests (tests/parallel/: each index once, chunks tiling the range, exceptions,
#      nesting, results independent of the thread count);
#   2. the smoke suite with --jobs 2: render, estimate, evaluate and report each on two threads;
#   3. its results.json compared with a --jobs 1 run of the same binary (byte for byte).
# Any TSan report fails the run (halt_on_error).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${GLASSBENCH_JOBS:-$(nproc)}
command -v clang++-14 >/dev/null ||
  { echo "tsan.sh: clang++-14 is needed (apt-get install clang-14 libclang-rt-14-dev)" >&2; exit 2; }
generator=()
if command -v ninja >/dev/null 2>&1 && [ ! -f build-tsan/Makefile ]; then generator=(-G Ninja); fi
CC=clang-14 CXX=clang++-14 cmake -S . -B build-tsan "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DGLASSBENCH_TSAN=ON -DGLASSBENCH_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-tsan -j "$jobs" --target glassbench parallel_tests
# tests/tsan.supp: only uninstrumented libraries' own threads (Embree, TBB, OpenCV, GDAL); see there.
export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:exitcode=66:second_deadlock_stack=1:suppressions=$PWD/tests/tsan.supp}
./build-tsan/tests/parallel_tests --gtest_brief=1
rm -rf build-tsan/smoke_jobs1 build-tsan/smoke_jobs2
./build-tsan/glassbench run scenarios/suites/smoke.yaml --out build-tsan/smoke_jobs2 --jobs 2 --quiet
./build-tsan/glassbench run scenarios/suites/smoke.yaml --out build-tsan/smoke_jobs1 --jobs 1 --quiet
cmp build-tsan/smoke_jobs1/results.json build-tsan/smoke_jobs2/results.json
echo "tsan.sh: no ThreadSanitizer report; the smoke suite's results are the same on 1 and 2 threads"
