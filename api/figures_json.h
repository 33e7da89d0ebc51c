// What a grasp's figures are computed with besides its contacts (issue 11, DESIGN §6):
// the object's load, gravity, the pose tolerance and the support, as the plan and score
// requests give them, and for a plan how its grasps are ranked and kept apart. The one
// parser of these fields for the HTTP API (JSON bodies and query strings) and the
// command line (which builds the same JSON from its flags).
//
//   object          {mass (kg) | density (kg/m³): exactly one, center_of_mass [3]
//                   (optional; metres, object frame O)}; null or absent: no load
//   gravity         [3], m/s², world frame W (= O without object_pose); default
//                   [0, 0, -9.81]; finite, 1e-3 ≤ |g| ≤ 1000
//   pose_tolerance  {position (m, [0, 0.05]), angle (rad, [0, 0.5])}, each defaulting
//                   to PoseTolerance's (2 mm, 0.05 rad); null: off (no robust figures);
//                   absent: the default tolerance
//   support         "lowest": a plane under the object's lowest point in W, normal
//                   against gravity, appended to the obstacles
//   rank_by         (plan) stability_index | robust_index | required_grip_force |
//                   epsilon; robust_index needs a pose tolerance, required_grip_force
//                   an object
//   min_separation  (plan) {position (m, [0, 1]), angle (rad, [0, π])}, each
//                   defaulting to MinSeparation's (5 mm, 15°)
// Every length is in metres like the gripper, obstacles and object_pose: a request's
// `unit` describes only the numbers of its mesh (and a mesh_id request has none).
//
// parse_*() check everything before any work starts (InputError invalid_argument,
// naming the field, e.g. "object.density: must be a density in (0, 100000] kg/m³").
// resolve_figures() needs the mesh: the mass from density × volume, the centre of mass
// from the volume centroid; a mesh that is not closed cannot give either, and asking
// for them is InputError malformed (HTTP 422, "unprocessable mesh") naming the field to
// give instead. Pure functions; thread-safe.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>

#include "api/json_geometry.h"
#include "core/common/mesh.h"
#include "core/mechanics/stability.h"
#include "core/planning/planner.h"
#include "core/planning/scene.h"

namespace quadgrasp::api {

// The object as a request gives it: exactly one of mass and density.
struct ObjectRequest {
  std::optional<double> mass_kg = std::nullopt;
  std::optional<double> density_kg_m3 = std::nullopt;
  std::optional<Eigen::Vector3d> p_OOcm = std::nullopt;  // metres, O
};

struct FigureRequest {
  std::optional<ObjectRequest> object;
  Eigen::Vector3d gravity_W = ObjectLoad{}.gravity_W;  // m/s²
  std::optional<PoseTolerance> pose_tolerance = PoseTolerance{};
  bool support_lowest = false;
};

// A plan's ranking and spacing of its grasps.
struct RankingRequest {
  RankBy rank_by = RankBy::stability_index;
  MinSeparation min_separation = {};
};

// The fields above, from a request body (the others are not looked at: the caller
// refuses unknown ones). `body` must be an object.
FigureRequest parse_figures(const Json& body);
RankingRequest parse_ranking(const Json& body, const FigureRequest& figures);
constexpr const char* kFigureFields[] = {"object", "gravity", "pose_tolerance", "support"};
constexpr const char* kRankingFields[] = {"rank_by", "min_separation"};

// Query-string values as JSON for parse_figures()/parse_ranking(): mass and density
// (numbers), center_of_mass and gravity ("x,y,z"), support and rank_by (words). Throws
// InputError naming the parameter for a value that is not a number.
Json figure_query_value(const std::string& key, const std::string& value);
constexpr const char* kFigureQueryParameters[] = {"mass",    "density", "center_of_mass",
                                                  "gravity", "support", "rank_by"};

// What the figures were computed with, resolved against the mesh: what the answer echoes.
struct ResolvedObject {
  ObjectLoad load = {};
  std::optional<double> density_kg_m3 = std::nullopt;  // given: mass = density × volume_m3
  double volume_m3 = 0;
  bool center_of_mass_given = false;  // else the mesh's volume centroid
  size_t parts = 1;                   // the mesh's pieces (MassProperties::parts)
};
struct Figures {
  std::optional<ResolvedObject> object;
  Eigen::Vector3d gravity_W = ObjectLoad{}.gravity_W;
  std::optional<PoseTolerance> pose_tolerance = PoseTolerance{};
  std::optional<ObstaclePlane> support;  // the plane appended to the scene's obstacles

  FigureOptions options() const;
};

// Resolves the load against the mesh's mass properties and, with support "lowest",
// appends the support plane to `scene` (its X_WO already set).
Figures resolve_figures(const FigureRequest& request, const Mesh& mesh, const MassProperties& mass,
                        Scene& scene);

// The answer's echo: object (when a load was given), gravity, pose_tolerance (null when
// off), support (when asked), and with a ranking rank_by and min_separation.
void put_figures_json(Json& answer, const Figures& figures, const RankingRequest* ranking);

}  // namespace quadgrasp::api
