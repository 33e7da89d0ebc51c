// Strict base64 (RFC 4648 §4) for mesh files sent inside JSON.
//
// Strict means: only the standard alphabet (A-Z a-z 0-9 + /), '=' padding up to a
// multiple of 4 characters, no whitespace or line breaks, nothing after the padding,
// and zero bits in the padding (so every byte string has exactly one accepted
// encoding). The URL-safe alphabet and unpadded text are refused, not guessed at: a
// client that sends them has a bug worth hearing about.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace quadgrasp::api {

struct Base64Error {
  size_t offset = 0;   // of the first character at fault
  std::string reason;  // "'-' is not a base64 character", ...
};

// The bytes, or nullopt with *error filled (if given).
std::optional<std::string> decode_base64(std::string_view text, Base64Error* error = nullptr);
std::string encode_base64(std::string_view bytes);

}  // namespace quadgrasp::api
