// Small text-scanning helpers for the import pre-checks (ASCII STL, PLY, OFF, OBJ).
//
// Nothing here allocates per token: the pre-checks walk files of hundreds of MB.
// Numbers are read by core/common/parse_number.h (std::from_chars, locale-free); a
// leading '+' is accepted as C's strtod and assimp's fast_atof accept it.
#pragma once

#include <charconv>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "core/common/errors.h"
#include "core/common/parse_number.h"

namespace quadgrasp::import_text {

[[noreturn]] inline void malformed(const std::string& message) {
  throw InputError(InputErrorKind::malformed, message);
}

inline bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\v' || c == '\f';
}
inline bool is_space(char c) {
  return is_blank(c) || c == '\r' || c == '\n';
}

inline std::optional<double> parse_real(std::string_view t) {
  return parse_double(t);
}
inline std::optional<int64_t> parse_integer(std::string_view t) {
  return quadgrasp::parse_integer<int64_t>(t);
}

// A token for an error message: at most 24 characters, unprintable bytes as '?'.
inline std::string quoted(std::string_view t) {
  std::string out = "'";
  for (size_t i = 0; i < t.size() && i < 24; ++i)
    out.push_back(t[i] >= 32 && t[i] < 127 ? t[i] : '?');
  if (t.size() > 24) out += "...";
  return out + "'";
}

// Splits a line into blank-separated tokens.
class Tokens {
 public:
  explicit Tokens(std::string_view line) : rest_(line) {}
  // The next token, or an empty view at the end of the line.
  std::string_view next() {
    size_t i = 0;
    while (i < rest_.size() && is_space(rest_[i])) ++i;
    size_t j = i;
    while (j < rest_.size() && !is_space(rest_[j])) ++j;
    std::string_view t = rest_.substr(i, j - i);
    rest_.remove_prefix(j);
    return t;
  }
  bool at_end() {
    while (!rest_.empty() && is_space(rest_.front())) rest_.remove_prefix(1);
    return rest_.empty();
  }

 private:
  std::string_view rest_;
};

// Lines split at '\n' (a trailing '\r' removed), numbered from 1.
class Lines {
 public:
  explicit Lines(std::string_view text, size_t first_number = 1)
      : rest_(text), number_(first_number - 1) {}
  // False at the end of the text.
  bool next(std::string_view& line) {
    if (rest_.empty()) return false;
    const size_t end = rest_.find('\n');
    line = rest_.substr(0, end);
    rest_.remove_prefix(end == std::string_view::npos ? rest_.size() : end + 1);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++number_;
    return true;
  }
  size_t number() const { return number_; }  // of the line next() returned last
  std::string_view rest() const { return rest_; }

 private:
  std::string_view rest_;
  size_t number_;
};

inline bool is_blank_line(std::string_view line) {
  for (char c : line)
    if (!is_space(c)) return false;
  return true;
}

// Text formats have no NUL byte; assimp's text parsers stop at one, silently.
inline void refuse_nul(std::string_view bytes, std::string_view format) {
  const size_t at = bytes.find('\0');
  if (at != std::string_view::npos)
    throw InputError(InputErrorKind::malformed,
                     std::string(format) + " file has a NUL byte at offset " + std::to_string(at) +
                         ": binary data in a text format");
}

// a * b, saturating at UINT64_MAX (declared counts can be anything).
inline uint64_t mul_sat(uint64_t a, uint64_t b) {
  uint64_t r;
  return __builtin_mul_overflow(a, b, &r) ? UINT64_MAX : r;
}
inline uint64_t add_sat(uint64_t a, uint64_t b) {
  uint64_t r;
  return __builtin_add_overflow(a, b, &r) ? UINT64_MAX : r;
}

}  // namespace quadgrasp::import_text
