#include "glassbench/datasets/parallel.h"

#ifdef GLASSBENCH_PARALLEL_STD_THREAD
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>
#else
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/partitioner.h>
#endif

namespace glassbench::datasets::detail {

#ifdef GLASSBENCH_PARALLEL_STD_THREAD

namespace {

// The threads TBB would use here: the current arena's concurrency within the global limit.
std::size_t Concurrency() {
  const int arena = tbb::this_task_arena::max_concurrency();
  const std::size_t limit =
      tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
  return std::max<std::size_t>(1, std::min<std::size_t>(static_cast<std::size_t>(arena), limit));
}

// Runs chunk(c) for c in [0, chunks) on up to Concurrency() threads (the caller's among them),
// each thread taking the next chunk from a shared counter; the first exception is rethrown. The
// counter is relaxed on purpose: it hands out indices and orders nothing, so the only
// happens-before edges TSan sees are the ones a TBB loop guarantees too (the fork at thread start,
// the join at the end), and two bodies that touch the same memory are reported whichever thread
// took which chunk.
void RunChunks(std::size_t chunks, const std::function<void(std::size_t)>& chunk) {
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto take = [&] { return next.fetch_add(1, std::memory_order_relaxed); };
  auto work = [&] {
    for (std::size_t c = take(); c < chunks; c = take()) {
      try {
        chunk(c);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next.store(chunks, std::memory_order_relaxed);
      }
    }
  };
  std::vector<std::thread> helpers;
  const std::size_t threads = std::min(chunks, Concurrency());
  for (std::size_t t = 1; t < threads; ++t) helpers.emplace_back(work);
  work();
  for (std::thread& t : helpers) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace

void RunParallelForEach(std::size_t begin, std::size_t end,
                        const std::function<void(std::size_t)>& body) {
  RunChunks(end - begin, [&](std::size_t c) { body(begin + c); });
}

void RunParallelForRanges(std::size_t begin, std::size_t end,
                          const std::function<void(std::size_t, std::size_t)>& body) {
  const std::size_t n = end - begin;
  const std::size_t size = std::max<std::size_t>(1, n / (4 * Concurrency()));
  RunChunks((n + size - 1) / size,
            [&](std::size_t c) { body(begin + c * size, std::min(end, begin + (c + 1) * size)); });
}

void RunParallelInvoke(const std::function<void()>* tasks, std::size_t count) {
  RunChunks(count, [&](std::size_t c) { tasks[c](); });
}

#else

void RunParallelForEach(std::size_t begin, std::size_t end,
                        const std::function<void(std::size_t)>& body) {
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(begin, end, 1),
      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) body(i);
      },
      tbb::simple_partitioner());
}

void RunParallelForRanges(std::size_t begin, std::size_t end,
                          const std::function<void(std::size_t, std::size_t)>& body) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(begin, end),
                    [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); });
}

void RunParallelInvoke(const std::function<void()>* tasks, std::size_t count) {
  switch (count) {
    case 0:
      return;
    case 1:
      tasks[0]();
      return;
    case 2:
      tbb::parallel_invoke(tasks[0], tasks[1]);
      return;
    default:
      tbb::parallel_for(
          tbb::blocked_range<std::size_t>(0, count, 1),
          [&](const tbb::blocked_range<std::size_t>& r) {
            for (std::size_t i = r.begin(); i != r.end(); ++i) tasks[i]();
          },
          tbb::simple_partitioner());
  }
}

#endif

}  // namespace glassbench::datasets::detail
