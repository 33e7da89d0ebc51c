// Error answers: application/problem+json (RFC 9457) {type, title, status, detail,
// request_id}, and the one place where an exception becomes an HTTP status.
//
//   HttpError            its own status (401, 404, 405, 408, 413, 415, 503, ...)
//   InputError           malformed → 422 (a mesh that is not valid, or that cannot give
//                        what the request asks of it: an object's density or volume
//                        centroid on a mesh that is not closed), unsupported_format → 415,
//                        too_large → 413, invalid_argument → 400; detail = its message
//   MeshNotFound         404, telling the client to send the mesh
//   Overloaded           503 with Retry-After
//   DeadlineExceeded     504
//   anything else        500; detail says only "internal error" (the message is logged)
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "api/json_geometry.h"

namespace quadgrasp::server {

// An answer that is not 2xx, decided by the HTTP layer.
class HttpError : public std::runtime_error {
 public:
  HttpError(int status, std::string detail,
            std::vector<std::pair<std::string, std::string>> headers = {})
      : std::runtime_error(detail), status_(status), headers_(std::move(headers)) {}
  int status() const { return status_; }
  const std::vector<std::pair<std::string, std::string>>& headers() const { return headers_; }

 private:
  int status_;
  std::vector<std::pair<std::string, std::string>> headers_;
};

// A mesh id the cache does not hold (never sent, evicted or deleted).
class MeshNotFound : public std::runtime_error {
 public:
  explicit MeshNotFound(const std::string& mesh_id);
};

// The compute queue is full.
class Overloaded : public std::runtime_error {
 public:
  explicit Overloaded(const std::string& what, int retry_after_seconds = 1)
      : std::runtime_error(what), retry_after_seconds_(retry_after_seconds) {}
  int retry_after_seconds() const { return retry_after_seconds_; }

 private:
  int retry_after_seconds_;
};

struct Problem {
  int status = 500;
  std::string detail;
  std::vector<std::pair<std::string, std::string>> headers;  // Retry-After, Allow, WWW-Authenticate
  std::string internal;  // for the log only: what a 500 hides from the client
};

// The problem for the exception being handled (call inside a catch block).
Problem problem_from_current_exception();

// {type, title, status, detail, request_id}; type is "urn:quadgrasp:problem:<slug>".
api::Json problem_json(const Problem& problem, const std::string& request_id);
const char* status_title(int status);

constexpr const char* kProblemContentType = "application/problem+json";

}  // namespace quadgrasp::server
