// A point in time after which long work stops cleanly.
//
// Segmentation and planning call check() every few thousand steps; past the deadline
// it throws DeadlineExceeded (the server answers 504). A default Deadline never
// expires. Copyable, thread-safe to read.
#pragma once

#include <chrono>
#include <optional>
#include <stdexcept>

namespace quadgrasp {

class DeadlineExceeded : public std::runtime_error {
 public:
  DeadlineExceeded()
      : std::runtime_error("the request's deadline passed before the work finished") {}
};

class Deadline {
 public:
  using Clock = std::chrono::steady_clock;
  Deadline() = default;
  explicit Deadline(Clock::time_point at) : at_(at) {}
  static Deadline after(std::chrono::duration<double> d) {
    return Deadline(Clock::now() + std::chrono::duration_cast<Clock::duration>(d));
  }
  bool expired() const { return at_ && Clock::now() >= *at_; }
  void check() const {
    if (expired()) throw DeadlineExceeded();
  }

 private:
  std::optional<Clock::time_point> at_;
};

}  // namespace quadgrasp
