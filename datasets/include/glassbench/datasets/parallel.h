#pragma once
// Fork-join loops, the one place glassbench's modules go parallel (docs/reliability.md).
//
// Every loop writes its results into slots chosen by index, never in completion order, so what it
// computes does not depend on the thread count or on which thread runs which index. The loops run
// on oneTBB (inside the caller's tbb::task_arena, bounded by tbb::global_control), and rethrow the
// first exception a body throws once every started body has finished.
//
// A GLASSBENCH_TSAN build runs the same loops on std::thread workers instead: Debian's libtbb is
// not built with ThreadSanitizer, so TSan cannot see the synchronisation inside TBB's scheduler and
// reports TBB's own task objects as races. std::thread's creation and join are what TSan models,
// so there every report is a race in glassbench's code.

#include <cstddef>
#include <functional>

namespace glassbench::datasets {

namespace detail {
void RunParallelForEach(std::size_t begin, std::size_t end,
                        const std::function<void(std::size_t)>& body);
void RunParallelForRanges(std::size_t begin, std::size_t end,
                          const std::function<void(std::size_t, std::size_t)>& body);
void RunParallelInvoke(const std::function<void()>* tasks, std::size_t count);
}  // namespace detail

// body(i) for every i in [begin, end), each index its own task: for coarse items (a model, an
// image, a tile of 16x16 pixels), where balancing matters more than the cost of a task.
template <class Index, class Body>
void ParallelFor(Index begin, Index end, const Body& body) {
  if (!(begin < end)) return;
  detail::RunParallelForEach(static_cast<std::size_t>(begin), static_cast<std::size_t>(end),
                             [&](std::size_t i) { body(static_cast<Index>(i)); });
}

// body(b, e) over disjoint chunks [b, e) covering [begin, end), chunk sizes chosen by the
// scheduler: for fine items (the rows of an image), with per-chunk scratch state in the body.
template <class Index, class Body>
void ParallelForRanges(Index begin, Index end, const Body& body) {
  if (!(begin < end)) return;
  detail::RunParallelForRanges(
      static_cast<std::size_t>(begin), static_cast<std::size_t>(end),
      [&](std::size_t b, std::size_t e) { body(static_cast<Index>(b), static_cast<Index>(e)); });
}

// Runs the tasks concurrently and returns when all have finished.
template <class... Tasks>
void ParallelInvoke(const Tasks&... tasks) {
  const std::function<void()> list[] = {std::function<void()>(tasks)...};
  detail::RunParallelInvoke(list, sizeof...(Tasks));
}

}  // namespace glassbench::datasets
