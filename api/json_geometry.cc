#include "api/json_geometry.h"

#include <cmath>

namespace quadgrasp::api {

// Round-off below 1e-15 (a rotation's -0.0 or 2e-16) is printed as 0.
Json to_json_number(double x) {
  if (!std::isfinite(x)) return nullptr;
  return std::abs(x) < 1e-15 ? 0.0 : x;
}

Json to_json(const Eigen::Vector3d& v) {
  return Json::array({to_json_number(v.x()), to_json_number(v.y()), to_json_number(v.z())});
}

Json to_json_rows(const Eigen::Matrix3d& m) {
  Json rows = Json::array();
  for (int r = 0; r < 3; ++r) rows.push_back(to_json(Eigen::Vector3d(m.row(r).transpose())));
  return rows;
}

}  // namespace quadgrasp::api
