#include "api/options.h"

#include <charconv>
#include <cmath>
#include <string>

#include "core/common/errors.h"
#include "core/common/parse_number.h"
#include "core/segmentation/face_clustering.h"

namespace quadgrasp::api {

std::vector<double> parse_levels(std::string_view list) {
  std::vector<double> levels;
  size_t start = 0;
  while (start <= list.size()) {
    size_t end = list.find(',', start);
    if (end == std::string_view::npos) end = list.size();
    const std::string_view item = list.substr(start, end - start);
    const std::optional<double> value = parse_double(item, Blanks::leading);
    if (!value || !std::isfinite(*value) || *value <= 0 || *value > 1)
      throw InputError(
          InputErrorKind::invalid_argument,
          "levels: '" + std::string(item) +
              "' is not an error threshold in metres (a number in (0, 1], e.g. 0.002)");
    levels.push_back(*value);
    if (levels.size() > kMaxLevels)
      throw InputError(InputErrorKind::invalid_argument,
                       "levels: at most " + std::to_string(kMaxLevels) + " thresholds");
    start = end + 1;
  }
  return levels;
}

std::string levels_text(std::span<const double> levels_m) {
  std::string text;
  for (double v : levels_m) {
    char buf[32];
    const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
    if (!text.empty()) text += ',';
    text.append(buf, ec == std::errc() ? end : buf);
  }
  return text;
}

std::string default_levels_text() {
  return levels_text(kDefaultLevels_m);
}

}  // namespace quadgrasp::api
