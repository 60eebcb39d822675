#pragma once
// The engine's one thin parallel layer over oneTBB. Loops take explicit grain sizes; reductions are
// deterministic (fixed chunking, fixed combination order), so results never depend on the thread count.
// Thread counts are never set here: callers scope them with ThreadScope (a tbb::task_arena).

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace evenmesh {

inline constexpr std::size_t kDefaultGrain = 1024;

/// Calls body(i) for i in [begin, end), in parallel chunks of about `grain` indices.
template <class Index, class Body>
void parallel_for(Index begin, Index end, Body&& body, std::size_t grain = kDefaultGrain) {
  if (end <= begin) return;
  if (std::size_t(end - begin) <= grain) {
    for (Index i = begin; i < end; ++i) body(i);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<Index>(begin, end, grain), [&](const tbb::blocked_range<Index>& r) {
    for (Index i = r.begin(); i != r.end(); ++i) body(i);
  });
}

/// Calls body(chunk_begin, chunk_end) on parallel chunks of [begin, end).
template <class Index, class Body>
void parallel_for_chunks(Index begin, Index end, Body&& body, std::size_t grain = kDefaultGrain) {
  if (end <= begin) return;
  if (std::size_t(end - begin) <= grain) {
    body(begin, end);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<Index>(begin, end, grain),
                    [&](const tbb::blocked_range<Index>& r) { body(r.begin(), r.end()); });
}

/// Deterministic reduction: the range is cut into fixed chunks of `grain` (simple_partitioner), each chunk
/// is folded in index order with chunk(acc, i), and partial results are joined in a fixed tree. The result
/// is bit-identical for any thread count.
template <class T, class Index, class Chunk, class Join>
T deterministic_reduce(Index begin, Index end, const T& identity, Chunk&& chunk, Join&& join,
                       std::size_t grain = 4096) {
  if (end <= begin) return identity;
  return tbb::parallel_deterministic_reduce(
      tbb::blocked_range<Index>(begin, end, grain), identity,
      [&](const tbb::blocked_range<Index>& r, T acc) {
        for (Index i = r.begin(); i != r.end(); ++i) chunk(acc, i);
        return acc;
      },
      join, tbb::simple_partitioner());
}

/// Exclusive prefix sum of counts (serial: memory bound and cheap next to the work it schedules).
/// Returns the total; offsets gets counts.size()+1 entries.
template <class T>
T exclusive_scan(const std::vector<T>& counts, std::vector<T>& offsets) {
  offsets.resize(counts.size() + 1);
  T sum = 0;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    offsets[i] = sum;
    sum += counts[i];
  }
  offsets.back() = sum;
  return sum;
}

/// The indices i in [begin, end) with pred(i), in ascending order. Parallel over fixed chunks whose results
/// are concatenated in chunk order, so the output does not depend on the thread count.
template <class Index, class Pred>
std::vector<Index> parallel_filter(Index begin, Index end, Pred&& pred, std::size_t grain = 8192) {
  std::vector<Index> out;
  if (end <= begin) return out;
  const std::size_t n = std::size_t(end - begin);
  const std::size_t chunks = (n + grain - 1) / grain;
  std::vector<std::vector<Index>> parts(chunks);
  parallel_for(
      std::size_t(0), chunks,
      [&](std::size_t c) {
        const Index lo = Index(begin + c * grain), hi = Index(std::min<std::size_t>(n, (c + 1) * grain) + begin);
        for (Index i = lo; i < hi; ++i)
          if (pred(i)) parts[c].push_back(i);
      },
      1);
  std::size_t total = 0;
  for (const auto& p : parts) total += p.size();
  out.reserve(total);
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

/// Runs work with at most `threads` worker threads (0: all cores) in an arena of its own, so concurrent
/// callers and the rest of the process keep their own limits. Nothing process-wide is changed.
template <class Work>
auto run_with_threads(int threads, Work&& work) {
  if (threads <= 0) return work();
  tbb::task_arena arena(threads);
  return arena.execute(work);
}

/// Number of threads available to the current arena.
inline int current_concurrency() { return tbb::this_task_arena::max_concurrency(); }

}  // namespace evenmesh
