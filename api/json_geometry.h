// JSON forms of the small geometric types: vectors as [x, y, z], matrices as rows,
// NaN as null (a radius along a cylinder's axis), all in SI units.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace quadgrasp::api {

// Objects keep their fields in the order written, as in DESIGN §3.
using Json = nlohmann::ordered_json;

Json to_json_number(double x);  // null when not finite
Json to_json(const Eigen::Vector3d& v);
Json to_json_rows(const Eigen::Matrix3d& m);

}  // namespace quadgrasp::api
