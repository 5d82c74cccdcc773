// OpenMP policy shared by the engine's loops.
#pragma once

#include <omp.h>

#include <cstdint>
#include <utility>

#include "engine/physics/bodies.h"

namespace graindem {

// Loops over fewer items than this run on the calling thread: below it the fork/join of a
// parallel region (~1–2 µs) costs more than the loop. Results do not depend on it.
inline constexpr Index kParallelThreshold = 1024;

// This thread's share [first, last) of items 0 … count − 1: one contiguous run per thread, cut so
// that every thread gets about the same total weight(item) (an integer ≥ 0, the item's work).
// The same weights give the same cut, so a thread meets the same items — and their data in its
// own cache — step after step; threads that take items as they come free balance uneven work too
// but move the items' data between the cores' caches (docs/performance.md). Item k goes to
// thread ⌊threads · (weight before k) / total⌋. Outside a parallel region: every item.
template <class Weight>
std::pair<Index, Index> ThreadShare(Index count, Weight&& weight) {
  const std::int64_t threads = omp_get_num_threads(), t = omp_get_thread_num();
  if (threads == 1) return {0, count};
  std::int64_t total = 0;
  for (Index k = 0; k < count; ++k) total += weight(k);
  if (total == 0) return t == 0 ? std::pair<Index, Index>{0, count} : std::pair<Index, Index>{0, 0};
  Index first = count, last = count;
  std::int64_t before = 0;
  for (Index k = 0; k < count; ++k) {
    const std::int64_t owner = before * threads / total;
    if (owner >= t && first == count) first = k;
    if (owner > t) {
      last = k;
      break;
    }
    before += weight(k);
  }
  return {first, last < first ? first : last};
}

}  // namespace graindem
