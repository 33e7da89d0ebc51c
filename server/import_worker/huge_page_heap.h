// The worker's large buffers on transparent huge pages.
//
// A worker is a new process for every file, so every page its parse touches is a page
// fault, and on a virtual machine a fault costs microseconds: assimp 5.2's OBJ importer
// alone allocates and fills a 16 MiB read cache (IOStreamBuffer) for any file however
// small, 4,096 faults at 8.8 µs each on the development VM: a 9k-face OBJ's import took
// 68 ms instead of 28.
// reserve_huge_page_heap() grows the heap by `bytes` up front, asks the kernel for
// transparent huge pages there (madvise; a no-op where they are off) and leaves it free
// for the parse, so that its large buffers fault 2 MiB at a time. Memory is committed
// only where the parse touches it; the address-space limit counts the same bytes.
#pragma once

#include <cstddef>

namespace quadgrasp {

// At most 30 MiB (below glibc's largest mmap threshold, 32 MiB: larger blocks get mmaps
// of their own).
// Call before the allocations it is for, once.
void reserve_huge_page_heap(size_t bytes);

}  // namespace quadgrasp
