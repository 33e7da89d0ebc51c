#include "api/request_json.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "api/bad_request.h"
#include "core/common/errors.h"

namespace quadgrasp::api {
namespace {

double number(const Json& j, const std::string& field) {
  if (!j.is_number()) bad(field + ": must be a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) bad(field + ": must be finite");
  return v;
}

Eigen::VectorXd numbers(const Json& j, const std::string& field, size_t n) {
  if (!j.is_array() || j.size() != n)
    bad(field + ": must be an array of " + std::to_string(n) + " numbers");
  Eigen::VectorXd v(n);
  for (size_t i = 0; i < n; ++i) v[i] = number(j[i], field + "[" + std::to_string(i) + "]");
  return v;
}

}  // namespace

GripperParams parse_gripper(const Json& j) {
  GripperParams g;
  if (j.is_null()) return g;
  if (!j.is_object()) bad("gripper: must be an object");
  for (const auto& [key, value] : j.items()) {
    const GripperField* f = find_gripper_field(key);
    if (!f) bad("gripper." + key + ": unknown field (known: " + gripper_field_names() + ")");
    const std::string name = "gripper." + key;
    if (f->is_optional() && value.is_null()) continue;  // null: absent, as if left out
    double* v = f->values(g);
    if (f->count() == 1) {
      *v = number(value, name);
    } else {
      const Eigen::VectorXd given = numbers(value, name, size_t(f->count()));
      for (int i = 0; i < f->count(); ++i) v[i] = given[i];
    }
  }
  validate(g);
  return g;
}

Json gripper_json(const GripperParams& g) {
  Json out = Json::object();
  for (const GripperField& f : gripper_fields()) {
    if (!f.present(g)) continue;  // an optional field nobody gave: no value to echo
    const double* v = f.values(g);
    if (f.count() == 1) {
      out[f.name] = *v;
    } else {
      Json values = Json::array();
      for (int i = 0; i < f.count(); ++i) values.push_back(to_json_number(v[i]));
      out[f.name] = values;
    }
  }
  return out;
}

Eigen::Isometry3d parse_pose(const Json& j, const char* field, PoseForms forms) {
  const std::string name = field;
  if (!j.is_object())
    bad(name + ": must be an object {position, orientation} (both optional) or {matrix}");
  for (const auto& [key, value] : j.items())
    if (key != "position" && key != "orientation" && key != "matrix")
      bad(name + "." + key + ": unknown field of a pose (known: position, orientation, matrix)");
  const bool has_matrix = j.contains("matrix");
  const bool has_parts = j.contains("position") || j.contains("orientation");

  Eigen::Isometry3d X_matrix = Eigen::Isometry3d::Identity();
  if (has_matrix) {
    const Eigen::VectorXd m = numbers(j["matrix"], name + ".matrix", 16);
    Eigen::Matrix4d M;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) M(r, c) = m[4 * r + c];
    const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
    if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0 ||
        (M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
      bad(name + ".matrix: must be a rigid transform (orthonormal rotation, last row 0 0 0 1)");
    X_matrix.linear() = R;
    X_matrix.translation() = M.block<3, 1>(0, 3);
    if (!has_parts) return X_matrix;
    if (forms == PoseForms::one)
      bad(name +
          ": both matrix and position/orientation given; send one form of the pose, not both");
  }

  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (j.contains("position")) X.translation() = numbers(j["position"], name + ".position", 3);
  if (j.contains("orientation")) {
    const Eigen::VectorXd q = numbers(j["orientation"], name + ".orientation", 4);
    const double norm = q.norm();
    if (!(norm > 1e-6))
      bad(name +
          ".orientation: not a rotation: a quaternion (x, y, z, w) of norm 0 (the identity is [0, "
          "0, 0, 1])");
    if (std::abs(norm - 1) > kQuaternionNormTolerance)
      bad(name + ".orientation: not a unit quaternion (x, y, z, w): its norm is " +
          std::to_string(norm) + " (a norm within 1e-3 of 1 is normalised)");
    X.linear() = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized().toRotationMatrix();
  }
  if (has_matrix) {  // PoseForms::agreeing: both forms, as in an answer's pose
    const double dp = (X.translation() - X_matrix.translation()).norm();
    const double da = Eigen::AngleAxisd(X.linear().transpose() * X_matrix.linear()).angle();
    if (dp > 1e-6 || da > 1e-6) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "they are %.3g m and %.3g° apart", dp,
                    da * 180 / std::numbers::pi);
      bad(name + ": matrix and position/orientation disagree (" + buf +
          "); send one form of the pose");
    }
  }
  return X;
}

Json pose_json(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  Json matrix = Json::array();
  const Eigen::Matrix4d M = X.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) matrix.push_back(M(r, c));
  return {{"position", to_json(Eigen::Vector3d(X.translation()))},
          {"orientation", {q.x(), q.y(), q.z(), q.w()}},
          {"matrix", matrix}};
}

std::optional<GraspSource> parse_source(const Json& j) {
  if (j.is_null()) return std::nullopt;
  if (!j.is_object()) bad("grasp.source: must be an object {type, level, clusters} or null");
  GraspSource s;
  static const std::map<std::string, GraspSourceType> types = {
      {"ellipsoid", GraspSourceType::ellipsoid},
      {"elliptic_cylinder", GraspSourceType::elliptic_cylinder},
      {"one_sheet_hyperboloid", GraspSourceType::one_sheet_hyperboloid},
      {"constriction", GraspSourceType::constriction},
      {"plane_pair", GraspSourceType::plane_pair},
      {"tapered", GraspSourceType::tapered}};
  if (!j.contains("type") || !j["type"].is_string() || !types.count(j["type"].get<std::string>()))
    bad("grasp.source.type: must be one of ellipsoid, elliptic_cylinder, one_sheet_hyperboloid, "
        "constriction, plane_pair, tapered");
  s.type = types.at(j["type"].get<std::string>());
  if (!j.contains("level") || !j["level"].is_number_integer())
    bad("grasp.source.level: must be an integer");
  s.level = j["level"].get<int>();
  if (!j.contains("clusters") || !j["clusters"].is_array() || j["clusters"].empty() ||
      j["clusters"].size() > 2)
    bad("grasp.source.clusters: must be an array of one or two cluster ids");
  for (const auto& c : j["clusters"]) {
    if (!c.is_number_integer()) bad("grasp.source.clusters: must be integers");
    s.clusters.push_back(c.get<int>());
  }
  if (j.contains("ccp") && !j["ccp"].is_null()) {
    const auto& ccp = j["ccp"];
    if (!ccp.is_object()) bad("grasp.source.ccp: must be an object {point, normal}");
    Plane plane;
    plane.point = numbers(ccp.value("point", Json()), "grasp.source.ccp.point", 3);
    plane.normal = numbers(ccp.value("normal", Json()), "grasp.source.ccp.normal", 3);
    if (!(plane.normal.norm() > 1e-9)) bad("grasp.source.ccp.normal: must not be zero");
    plane.normal.normalize();
    s.ccp = plane;
  }
  return s;
}

void check_source(const GraspSource& s, const Segmentation& segmentation) {
  if (s.level < 0 || size_t(s.level) >= segmentation.levels.size())
    bad("grasp.source.level: no such level in this segmentation (it has " +
        std::to_string(segmentation.levels.size()) + ")");
  for (const int id : s.clusters)
    if (id < 0 || size_t(id) >= segmentation.levels[s.level].clusters.size())
      bad("grasp.source.clusters: no cluster " + std::to_string(id) + " at level " +
          std::to_string(s.level));
}

GraspRequest parse_grasp(const Json& grasp) {
  if (!grasp.is_object() || !grasp.contains("pose"))
    bad("grasp: required, an object with a pose {position, orientation} (a grasp of a plan answer "
        "will do)");
  GraspRequest r;
  r.X_OG = parse_pose(grasp["pose"], "grasp.pose", PoseForms::agreeing);
  const auto source = grasp.find("source");
  if (source != grasp.end()) r.source = parse_source(*source);
  return r;
}

Json read_json_file(const std::string& path, const char* what) {
  std::ifstream in(path);
  if (!in)
    bad(std::string(what) + ": cannot read the file " + path +
        " (a value starting with { or [ is read as inline JSON, any other as a file's path)");
  std::ostringstream text;
  text << in.rdbuf();
  Json j = Json::parse(text.str(), nullptr, false);
  if (j.is_discarded()) bad(std::string(what) + ": " + path + " is not valid JSON");
  return j;
}

}  // namespace quadgrasp::api
