#include "api/options.h"

#include <charconv>
#include <cmath>
#include <string>

#include "core/common/errors.h"

namespace quadgrasp::api {

std::vector<double> parse_levels(std::string_view list) {
  std::vector<double> levels;
  size_t start = 0;
  while (start <= list.size()) {
    size_t end = list.find(',', start);
    if (end == std::string_view::npos) end = list.size();
    const std::string item(list.substr(start, end - start));
    char* stop = nullptr;
    const double value = std::strtod(item.c_str(), &stop);
    if (item.empty() || stop != item.c_str() + item.size() || !std::isfinite(value) || value <= 0 ||
        value > 1)
      throw InputError(InputErrorKind::invalid_argument,
                       "levels: '" + item + "' is not an error threshold in metres (a number in (0, 1], e.g. 0.002)");
    levels.push_back(value);
    if (levels.size() > 16)
      throw InputError(InputErrorKind::invalid_argument, "levels: at most 16 thresholds");
    start = end + 1;
  }
  return levels;
}

}  // namespace quadgrasp::api
