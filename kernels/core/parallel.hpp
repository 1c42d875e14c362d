// The one parallel wrapper every kernel uses. Work is cut into fixed blocks of
// `grain` items, so block boundaries, and with them every reduction's order of
// additions, depend only on the input size: bit-identical at any thread count.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define VANTAGE_TSAN 1
#endif
#endif
#if defined(__SANITIZE_THREAD__)
#define VANTAGE_TSAN 1
#endif
#ifdef VANTAGE_TSAN
extern "C" void __tsan_acquire(void* addr);
extern "C" void __tsan_release(void* addr);
#endif

namespace vantage::par {

// Debian's libtbb is built without ThreadSanitizer, which then cannot see the
// order TBB guarantees; a sanitized build states it: what the caller did
// before a loop happens before every block, every block before the loop returns.
struct LoopOrder {
#ifdef VANTAGE_TSAN
  void before_loop() { __tsan_release(&start); }
  void block_begins() { __tsan_acquire(&start); }
  void block_ends() { __tsan_release(&end); }
  void after_loop() { __tsan_acquire(&end); }
  char start = 0, end = 0;
#else
  void before_loop() {}
  void block_begins() {}
  void block_ends() {}
  void after_loop() {}
#endif
};

inline std::size_t block_count(std::size_t n, std::size_t grain) { return grain == 0 ? 0 : (n + grain - 1) / grain; }

// Calls body(begin, end) on disjoint blocks covering [0, n), in parallel.
template <class Body>
void for_blocks(std::size_t n, std::size_t grain, Body&& body) {
  if (n == 0) return;
  if (grain == 0) grain = 1;
  const std::size_t blocks = block_count(n, grain);
  LoopOrder order;
  order.before_loop();
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, blocks, 1),
      [&](const tbb::blocked_range<std::size_t>& r) {
        order.block_begins();
        for (std::size_t b = r.begin(); b != r.end(); ++b) {
          const std::size_t begin = b * grain;
          const std::size_t end = begin + grain < n ? begin + grain : n;
          body(begin, end);
        }
        order.block_ends();
      },
      tbb::simple_partitioner());
  order.after_loop();
}

// Calls item(i) for every i in [0, n), in parallel.
template <class Item>
void for_each(std::size_t n, std::size_t grain, Item&& item) {
  for_blocks(n, grain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) item(i);
  });
}

// Deterministic reduction: block(begin, end) -> T runs in parallel, one partial
// per fixed block; partials are then joined left to right on the calling thread.
template <class T, class Block, class Join>
T reduce(std::size_t n, std::size_t grain, T identity, Block&& block, Join&& join) {
  if (n == 0) return identity;
  if (grain == 0) grain = 1;
  std::vector<T> partial(block_count(n, grain), identity);
  LoopOrder order;
  order.before_loop();
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, partial.size(), 1),
      [&](const tbb::blocked_range<std::size_t>& r) {
        order.block_begins();
        for (std::size_t b = r.begin(); b != r.end(); ++b) {
          const std::size_t begin = b * grain;
          const std::size_t end = begin + grain < n ? begin + grain : n;
          partial[b] = block(begin, end);
        }
        order.block_ends();
      },
      tbb::simple_partitioner());
  order.after_loop();
  T total = identity;
  for (auto& p : partial) total = join(total, p);
  return total;
}

// slot = min(slot, value), safe against other threads doing the same: a
// minimum does not depend on the order of updates, so a grid of minima
// filled in parallel is the same at any thread count.
inline void atomic_min(std::int32_t& slot, std::int32_t value) {
  std::atomic_ref<std::int32_t> cell(slot);
  std::int32_t seen = cell.load(std::memory_order_relaxed);
  while (value < seen && !cell.compare_exchange_weak(seen, value, std::memory_order_relaxed)) {
  }
}

}  // namespace vantage::par
