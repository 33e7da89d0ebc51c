// The optional API key of the /v1 routes (--api-key-file): a request must carry
// `Authorization: Bearer <key>`. The comparison is constant-time: both sides are
// hashed (SHA-256) and the digests compared with CRYPTO_memcmp, so neither the key's
// length nor how many leading characters a guess got right shows in the timing.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace quadgrasp::server {

class ApiKey {
 public:
  // The file's content with surrounding whitespace (a trailing newline) removed.
  // Throws std::runtime_error if it cannot be read, is empty, or holds characters a
  // header cannot carry.
  static ApiKey from_file(const std::string& path);
  explicit ApiKey(std::string_view key);

  // True when `authorization` is "Bearer <the key>" (scheme case-insensitive).
  bool accepts(std::string_view authorization) const;

 private:
  std::array<unsigned char, 32> digest_{};
};

}  // namespace quadgrasp::server
