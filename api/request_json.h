// Validation of the JSON inputs shared by the command line and the HTTP API:
// gripper, grasp poses. Every field is checked for type and range; unknown fields are
// refused (a misspelt "closing_dept" must not silently fall back to a default).
// Errors throw InputError (invalid_argument) naming the field.
#pragma once

#include <Eigen/Geometry>
#include <optional>

#include "api/json_geometry.h"
#include "core/grasp/candidates.h"
#include "core/grasp/gripper.h"

namespace quadgrasp::api {

// {max_opening, min_opening, pad_width, ...} over the defaults; null or absent = defaults.
// An optional field (max_grip_force) given as null is absent.
GripperParams parse_gripper(const Json& j);
// Every value in force, in table order; an absent optional field is left out.
Json gripper_json(const GripperParams& g);

// {position[3], orientation[4] (x, y, z, w)} or {matrix[16]} (row-major) -> X.
// position defaults to the origin, orientation to the identity; a quaternion whose norm
// is within kQuaternionNormTolerance of 1 is normalised, any other is refused ("not a
// rotation" for norm 0). Unknown fields are refused. PoseForms::one refuses a matrix
// together with position or orientation (one would silently win); PoseForms::agreeing
// accepts all three when they agree within 1e-6 m and 1e-6 rad (a grasp's pose as a
// plan answer gives it) and refuses them when they do not.
enum class PoseForms { one, agreeing };
constexpr double kQuaternionNormTolerance = 1e-3;
Eigen::Isometry3d parse_pose(const Json& j, const char* field, PoseForms forms = PoseForms::one);
Json pose_json(const Eigen::Isometry3d& X);

// A plan answer's source {type, level, clusters[], ccp?}; null = none. Checked here for
// everything but whether its level and clusters exist: that needs the segmentation,
// which only exists once the mesh is segmented (check_source()).
std::optional<GraspSource> parse_source(const Json& j);
void check_source(const GraspSource& source, const Segmentation& segmentation);

// A grasp to score: {pose, source?} (a grasp of a plan answer is accepted as it is).
struct GraspRequest {
  Eigen::Isometry3d X_OG = Eigen::Isometry3d::Identity();
  std::optional<GraspSource> source;  // its level and clusters not yet checked
};
GraspRequest parse_grasp(const Json& grasp);

// Reads and parses a JSON file for the command line (InputError on a bad file).
Json read_json_file(const std::string& path, const char* what);

}  // namespace quadgrasp::api
