// Parsing of the request options shared by the command line and the query string.
// Each throws InputError (invalid_argument) with a message naming the option.
#pragma once

#include <string_view>
#include <vector>

namespace quadgrasp::api {

// "0.001,0.002,0.004" -> metres. Each must be a positive finite number ≤ 1.
std::vector<double> parse_levels(std::string_view list);

}  // namespace quadgrasp::api
