// datasets/parallel.h: every index runs exactly once, the chunks of ParallelForRanges tile the
// range without overlap, the first exception reaches the caller after the other bodies finished,
// loops nest, and the thread count (a tbb::task_arena of 1, 2 or 4) changes nothing that a loop
// computes. In a GLASSBENCH_TSAN build these run on the std::thread backend and are the first thing
// TSan sees.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <numeric>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include "glassbench/datasets/parallel.h"

namespace glassbench::datasets {
namespace {

std::vector<int> CountsOfEach(int threads, std::size_t n) {
  std::vector<std::atomic<int>> counts(n);
  tbb::task_arena(threads).execute(
      [&] { ParallelFor(std::size_t{0}, n, [&](std::size_t i) { ++counts[i]; }); });
  std::vector<int> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = counts[i];
  return out;
}

TEST(Parallel, ForRunsEveryIndexExactlyOnceWhateverTheThreadCount) {
  for (int threads : {1, 2, 4}) {
    const std::vector<int> counts = CountsOfEach(threads, 1000);
    EXPECT_TRUE(std::all_of(counts.begin(), counts.end(), [](int c) { return c == 1; }))
        << threads << " threads";
  }
}

TEST(Parallel, ForHonoursAnOffsetRangeAndAnEmptyOne) {
  std::vector<int> seen(20, 0);
  ParallelFor(5, 12, [&](int i) { seen[static_cast<std::size_t>(i)] = i; });
  for (int i = 0; i < 20; ++i)
    EXPECT_EQ(seen[static_cast<std::size_t>(i)], i >= 5 && i < 12 ? i : 0);
  bool called = false;
  ParallelFor(3, 3, [&](int) { called = true; });
  ParallelForRanges(7, 2, [&](int, int) { called = true; });
  EXPECT_FALSE(called);
}

TEST(Parallel, RangesTileTheRangeWithoutOverlap) {
  for (int threads : {1, 2, 4}) {
    for (std::size_t n : {std::size_t{1}, std::size_t{7}, std::size_t{480}, std::size_t{100003}}) {
      std::vector<std::atomic<int>> counts(n);
      std::atomic<std::size_t> chunks{0};
      tbb::task_arena(threads).execute([&] {
        ParallelForRanges(std::size_t{0}, n, [&](std::size_t b, std::size_t e) {
          ASSERT_LT(b, e);
          ASSERT_LE(e, n);
          ++chunks;
          for (std::size_t i = b; i < e; ++i) ++counts[i];
        });
      });
      for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(counts[i], 1) << "index " << i << " of " << n;
      EXPECT_GE(chunks.load(), 1u);
    }
  }
}

TEST(Parallel, TheSumOfSlotsIsTheSameOnOneTwoAndFourThreads) {
  auto slots = [](int threads) {
    std::vector<double> out(4096);
    tbb::task_arena(threads).execute([&] {
      ParallelForRanges(0, 4096, [&](int b, int e) {
        for (int i = b; i < e; ++i) out[static_cast<std::size_t>(i)] = 1.0 / (1.0 + i);
      });
    });
    return out;
  };
  const std::vector<double> one = slots(1);
  EXPECT_EQ(slots(2), one);
  EXPECT_EQ(slots(4), one);
}

TEST(Parallel, TheFirstExceptionReachesTheCallerAfterTheOtherBodiesFinished) {
  std::atomic<int> running{0};
  EXPECT_THROW(ParallelFor(0, 64,
                           [&](int i) {
                             ++running;
                             if (i == 17) {
                               --running;
                               throw std::runtime_error("seventeen");
                             }
                             --running;
                           }),
               std::runtime_error);
  EXPECT_EQ(running.load(), 0);
  EXPECT_THROW(ParallelForRanges(0, 1000,
                                 [&](int b, int e) {
                                   if (b <= 500 && 500 < e) throw std::invalid_argument("500");
                                 }),
               std::invalid_argument);
  EXPECT_THROW(ParallelInvoke([] {}, [] { throw std::logic_error("second"); }), std::logic_error);
}

TEST(Parallel, LoopsNestAndInvokeRunsEveryTask) {
  std::vector<std::vector<int>> grid(8, std::vector<int>(50, 0));
  ParallelFor(std::size_t{0}, grid.size(), [&](std::size_t r) {
    ParallelForRanges(std::size_t{0}, grid[r].size(), [&](std::size_t b, std::size_t e) {
      for (std::size_t c = b; c < e; ++c) grid[r][c] = static_cast<int>(r * 100 + c);
    });
  });
  for (std::size_t r = 0; r < grid.size(); ++r) {
    for (std::size_t c = 0; c < grid[r].size(); ++c)
      ASSERT_EQ(grid[r][c], static_cast<int>(r * 100 + c));
  }
  int a = 0, b = 0, c = 0, d = 0;
  ParallelInvoke([&] { a = 1; }, [&] { b = 2; }, [&] { c = 3; }, [&] { d = 4; });
  EXPECT_EQ(a + b + c + d, 10);
  int only = 0;
  ParallelInvoke([&] { only = 7; });
  EXPECT_EQ(only, 7);
}

}  // namespace
}  // namespace glassbench::datasets
