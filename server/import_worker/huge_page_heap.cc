#include "server/import_worker/huge_page_heap.h"

#include <malloc.h>
#include <sys/mman.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>

namespace quadgrasp {

void reserve_huge_page_heap(size_t bytes) {
  constexpr size_t kHugePage = size_t(2) << 20;
  constexpr size_t kThreshold = size_t(32) << 20;   // glibc's largest mmap threshold
  bytes = std::min(bytes, kThreshold - kHugePage);  // below it: from the heap
  if (bytes < 2 * kHugePage) return;
  // Blocks below the threshold from the heap rather than mmaps of their own, and the
  // heap is not given back when they are freed.
  mallopt(M_MMAP_THRESHOLD, static_cast<int>(kThreshold));
  mallopt(M_TRIM_THRESHOLD, static_cast<int>(2 * kThreshold));
  char* block = static_cast<char*>(std::malloc(bytes));
  if (!block) return;
  const uintptr_t begin = reinterpret_cast<uintptr_t>(block), end = begin + bytes;
  const uintptr_t lo = (begin + kHugePage - 1) & ~(kHugePage - 1), hi = end & ~(kHugePage - 1);
  if (hi > lo) madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
  std::free(block);  // back to the heap's top, untouched: the parse's to take
}

}  // namespace quadgrasp
