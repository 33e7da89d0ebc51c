// Little-endian binary writing and bounds-checked reading, for the values the shared
// store holds (stored_mesh.h, stored_segmentation.h). A read past the end fails, and
// so does every read after it: a decoder checks ok() once at the end of a section.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace quadgrasp::server::binary {

static_assert(std::endian::native == std::endian::little,
              "stored values are little-endian and written with memcpy");

template <class T>
void put(std::string& out, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

template <class T>
void put_array(std::string& out, const std::vector<T>& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  put(out, uint64_t(v.size()));
  if (!v.empty()) out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

class Reader {
 public:
  explicit Reader(std::string_view bytes) : rest_(bytes) {}

  template <class T>
  bool get(T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (!ok_ || rest_.size() < sizeof v) return ok_ = false;
    std::memcpy(&v, rest_.data(), sizeof v);
    rest_.remove_prefix(sizeof v);
    return true;
  }
  bool get(std::string_view& v, size_t n) {
    if (!ok_ || rest_.size() < n) return ok_ = false;
    v = rest_.substr(0, n);
    rest_.remove_prefix(n);
    return true;
  }
  // An array written by put_array(), of at most max_size elements (checked before any
  // allocation, so a forged count cannot ask for gigabytes).
  template <class T>
  bool get_array(std::vector<T>& v, size_t max_size) {
    uint64_t n = 0;
    if (!get(n) || n > max_size || n > rest_.size() / sizeof(T)) return ok_ = false;
    v.resize(n);
    if (n > 0)  // an empty vector's data() may be null: memcpy's undefined behaviour
      std::memcpy(static_cast<void*>(v.data()), rest_.data(), n * sizeof(T));
    rest_.remove_prefix(n * sizeof(T));
    return true;
  }

  bool ok() const { return ok_; }
  std::string_view rest() const { return rest_; }

 private:
  std::string_view rest_;
  bool ok_ = true;
};

}  // namespace quadgrasp::server::binary
