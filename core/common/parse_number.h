// Locale-independent number parsing over std::from_chars: the one way the code base
// reads a number from text (strtod, atof and stod follow the C locale: "0,5" under a
// German LC_NUMERIC). The whole text must be the number; a leading '+' is accepted,
// as C's strtod does (from_chars alone refuses it), and with Blanks::leading so are
// blanks before it (' ', \t, \n, \v, \f, \r). Hexadecimal forms are not numbers here.
// Pure functions; thread-safe.
#pragma once

#include <charconv>
#include <concepts>
#include <optional>
#include <string_view>
#include <system_error>

namespace quadgrasp {

enum class Blanks { refused, leading };

namespace parse_number_detail {
inline std::string_view prepared(std::string_view t, Blanks blanks) {
  if (blanks == Blanks::leading)
    while (!t.empty() && (t[0] == ' ' || (t[0] >= '\t' && t[0] <= '\r'))) t.remove_prefix(1);
  if (t.size() > 1 && t[0] == '+' && t[1] != '-' && t[1] != '+') t.remove_prefix(1);
  return t;
}
}  // namespace parse_number_detail

inline std::optional<double> parse_double(std::string_view text, Blanks blanks = Blanks::refused) {
  const std::string_view t = parse_number_detail::prepared(text, blanks);
  double x = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), x);
  if (t.empty() || ec != std::errc() || end != t.data() + t.size()) return std::nullopt;
  return x;
}

// Out of Int's range: nullopt.
template <std::integral Int>
std::optional<Int> parse_integer(std::string_view text, Blanks blanks = Blanks::refused) {
  const std::string_view t = parse_number_detail::prepared(text, blanks);
  Int x = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), x);
  if (t.empty() || ec != std::errc() || end != t.data() + t.size()) return std::nullopt;
  return x;
}

}  // namespace quadgrasp
