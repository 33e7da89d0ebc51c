// A fixed-size array of trivially copyable elements for large, short-lived work buffers
// (the segmentation's moments: 280 bytes a face, 28 MB for 100k faces), neither zeroed
// nor constructed: every element must be written before it is read. Of 256 KiB or more
// (what the server's malloc maps afresh anyway, cli_serve.cc), its memory is asked for as
// transparent huge pages (madvise; rounded up to 2 MiB), so that filling it takes a page
// fault per 2 MiB, not per 4 KiB (28 MB: ~3 ms instead of ~18 ms of faults on this VM; a
// 1 MB array: one fault instead of 256 at ~9 µs; the kernel may decline, which costs
// nothing but the faults). Move-only.
#pragma once

#include <sys/mman.h>

#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>

namespace quadgrasp {

template <class T>
class ScratchArray {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>);

 public:
  ScratchArray() = default;
  explicit ScratchArray(size_t n) : size_(n) {
    constexpr size_t kHuge = size_t(2) << 20, kHugeFrom = size_t(256) << 10;
    const size_t bytes = n * sizeof(T);
    if (bytes == 0) return;
    if (bytes >= kHugeFrom) {
      const size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;  // aligned_alloc's rule
      data_.reset(static_cast<T*>(std::aligned_alloc(kHuge, rounded)));
      if (data_) madvise(data_.get(), rounded, MADV_HUGEPAGE);
    } else {
      data_.reset(
          static_cast<T*>(std::aligned_alloc(alignof(std::max_align_t), (bytes + 15) / 16 * 16)));
    }
    if (!data_) throw std::bad_alloc();
  }

  ScratchArray(ScratchArray&& other) noexcept
      : data_(std::move(other.data_)), size_(std::exchange(other.size_, 0)) {}
  ScratchArray& operator=(ScratchArray&& other) noexcept {
    data_ = std::move(other.data_);
    size_ = std::exchange(other.size_, 0);
    return *this;
  }

  size_t size() const { return size_; }
  T* data() { return data_.get(); }  // null when empty
  T& operator[](size_t i) { return data_.get()[i]; }
  const T& operator[](size_t i) const { return data_.get()[i]; }

 private:
  struct Free {
    void operator()(T* p) const { std::free(p); }
  };
  std::unique_ptr<T, Free> data_;
  size_t size_ = 0;
};

}  // namespace quadgrasp
