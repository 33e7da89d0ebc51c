// ScratchArray (core/common/scratch_array.h): what is written is read back, a large
// one sits on 2 MiB boundaries (so that the kernel can back it with huge pages), and a
// move hands the memory over.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <utility>

#include "core/common/scratch_array.h"

namespace quadgrasp {
namespace {

TEST(ScratchArray, HoldsWhatIsWrittenAtAnySize) {
  for (size_t n : {size_t(1), size_t(1000), size_t(100000)}) {
    ScratchArray<std::array<double, 35>> a(n);  // 100k: 28 MB, the huge-page path
    ASSERT_EQ(a.size(), n);
    for (size_t i = 0; i < n; ++i) a[i].fill(double(i));
    for (size_t i = 0; i < n; i += 997) EXPECT_EQ(a[i][34], double(i)) << n;
    EXPECT_EQ(a[n - 1][0], double(n - 1));
  }
}

TEST(ScratchArray, ALargeOneStartsOnAHugePageBoundary) {
  ScratchArray<double> large((size_t(3) << 20) / sizeof(double));
  EXPECT_EQ(reinterpret_cast<uintptr_t>(&large[0]) % (uintptr_t(2) << 20), 0u);
  ScratchArray<double> small(3);
  EXPECT_EQ(reinterpret_cast<uintptr_t>(&small[0]) % alignof(std::max_align_t), 0u);
}

TEST(ScratchArray, AMoveHandsTheMemoryOver) {
  ScratchArray<int> a(10);
  for (int i = 0; i < 10; ++i) a[i] = i * i;
  const int* data = &a[0];
  ScratchArray<int> b = std::move(a);
  EXPECT_EQ(&b[0], data);
  EXPECT_EQ(b.size(), 10u);
  EXPECT_EQ(b[9], 81);
  EXPECT_EQ(a.size(), 0u);  // NOLINT(bugprone-use-after-move): what a move leaves
  ScratchArray<int> empty(0);
  EXPECT_EQ(empty.size(), 0u);
}

}  // namespace
}  // namespace quadgrasp
