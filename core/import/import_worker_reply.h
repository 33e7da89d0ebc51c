// The client's side of the worker's reply (import_worker_protocol.h): reads it straight
// into its final buffers, phase by phase (first the worker's ReadyNotice, unless the pool
// read it already), from whatever descriptor the worker writes to. Every field the worker
// sends is untrusted: a bad magic or version, an unknown status, a triangle count of 0 or
// over the limit, an overlong message, a missing trailer or bytes after it make the reply
// broken() (never a crash, never an allocation larger than the limit allows).
// tests/fuzz/worker_reply_fuzz.cc feeds it arbitrary bytes.
#pragma once

#include <unistd.h>

#include <Eigen/Core>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/import/import_worker_protocol.h"

namespace quadgrasp::import_worker {

class ReplyReader {
 public:
  ReplyReader(size_t max_triangles, bool ready_notice_read) : max_triangles_(max_triangles) {
    if (ready_notice_read) {
      phase_ = Phase::header;
      expect(&header_, sizeof header_);
    } else {
      expect(&ready_, sizeof ready_);
    }
  }
  // It points into its own buffers while it reads: a copy would write into the original's.
  ReplyReader(const ReplyReader&) = delete;
  ReplyReader& operator=(const ReplyReader&) = delete;

  // Reads what the descriptor has. Returns false at end of file.
  bool read_some(int fd) {
    if (phase_ == Phase::done) {  // anything more is a protocol violation
      char extra;
      const ssize_t r = ::read(fd, &extra, 1);
      if (r > 0) broken_ = "bytes after the reply's end";
      return r != 0;
    }
    const ssize_t r = ::read(fd, dst_, remaining_);
    if (r < 0) {
      if (errno == EINTR || errno == EAGAIN) return true;
      throw std::runtime_error(std::string("reading the import worker's reply: ") +
                               std::strerror(errno));
    }
    if (r == 0) return false;
    dst_ += r;
    remaining_ -= static_cast<size_t>(r);
    if (remaining_ == 0) advance();
    return true;
  }

  bool complete() const { return phase_ == Phase::done && broken_.empty(); }
  const std::string& broken() const { return broken_; }
  const ReplyHeader& header() const { return header_; }
  const ReplyTrailer& trailer() const { return trailer_; }
  std::vector<Eigen::Vector3d>& corners() { return corners_; }
  const std::string& message() const { return message_; }

 private:
  enum class Phase { ready, header, body, trailer, done };

  void expect(void* dst, size_t n) {
    dst_ = static_cast<char*>(dst);
    remaining_ = n;
  }
  void advance() {
    switch (phase_) {
      case Phase::ready:
        if (ready_.magic != kReadyMagic || ready_.version != kVersion) {
          fail("a worker of another protocol version");
        } else {
          phase_ = Phase::header;
          expect(&header_, sizeof header_);
        }
        break;
      case Phase::header:
        start_body();
        break;
      case Phase::body:
        phase_ = Phase::trailer;
        expect(&trailer_, sizeof trailer_);
        break;
      case Phase::trailer:
        phase_ = Phase::done;
        if (trailer_.magic != kTrailerMagic) broken_ = "a bad reply trailer";
        break;
      case Phase::done:
        break;
    }
  }
  void start_body() {
    phase_ = Phase::body;
    if (header_.magic != kMagic || header_.version != kVersion) {
      fail("a reply of another protocol version");
    } else if (static_cast<uint32_t>(header_.status) > 3) {
      fail("an unknown status");
    } else if (header_.status == Status::ok) {
      if (header_.triangles == 0 || header_.triangles > max_triangles_) {
        fail("a triangle count out of range");
      } else {
        static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double));
        corners_.resize(3 * header_.triangles);
        expect(corners_.data(), header_.triangles * kBytesPerTriangle);
      }
    } else if (header_.message_bytes <= kMaxMessageBytes) {
      message_.resize(header_.message_bytes);
      expect(message_.data(), message_.size());
    } else {
      fail("an overlong error message");
    }
    if (phase_ == Phase::body && remaining_ == 0) advance();
  }
  void fail(const char* why) {
    broken_ = why;
    phase_ = Phase::done;
  }

  size_t max_triangles_;
  Phase phase_ = Phase::ready;
  char* dst_ = nullptr;
  size_t remaining_ = 0;
  std::string broken_;
  ReadyNotice ready_;
  ReplyHeader header_;
  ReplyTrailer trailer_;
  std::vector<Eigen::Vector3d> corners_;
  std::string message_;
};

}  // namespace quadgrasp::import_worker
