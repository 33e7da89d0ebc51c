// Parsing of the request options shared by the command line and the query string.
// Each throws InputError (invalid_argument) with a message naming the option.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace quadgrasp::api {

constexpr size_t kMaxLevels = 16;  // thresholds in one request

// "0.001,0.002,0.004" -> metres. Each must be a positive finite number ≤ 1; at most
// kMaxLevels of them. Locale-independent (std::from_chars); blanks before a number
// and a leading '+' are accepted, as strtod did.
std::vector<double> parse_levels(std::string_view list);
// The inverse: metres -> "0.001,0.002,0.004" (shortest round-trip form).
std::string levels_text(std::span<const double> levels_m);
// levels_text(kDefaultLevels_m): the command line's default --levels.
std::string default_levels_text();

}  // namespace quadgrasp::api
