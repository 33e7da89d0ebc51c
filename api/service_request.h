// The bodies of POST /v1/segment, /v1/plan and /v1/score (DESIGN §2, §3), validated
// into plain structs before any work starts.
//
// JSON body (parse_request_json()): exactly one of `mesh` (see mesh_request.h) or
// `mesh_id`, plus
//   segment: unit, levels, face_ids, include ["geometry"]
//   plan:    unit, levels, gripper, obstacles, object_pose, max_grasps, contact_model,
//            allow_non_force_closure, object, gravity, pose_tolerance, support,
//            rank_by, min_separation (api/figures_json.h), include ["pressure"]
//   score:   unit, levels, gripper, obstacles, object_pose, contact_model, grasp {pose,
//            source?} (a grasp of a plan answer is accepted as it is), object, gravity,
//            pose_tolerance, support (one grasp: no rank_by, no min_separation),
//            include ["pressure"]
// Raw mesh body: the file itself; its format from the content type or `format`, and
// the options above that are plain values as query parameters (unit, format, levels
// "0.001,0.002", max_grasps, contact_model, allow_non_force_closure, face_ids, include
// "geometry" (segment) or "pressure" (plan); a
// boolean as true/false or 1/0; mass, density, center_of_mass and gravity "x,y,z",
// support, rank_by). Score needs a JSON body.
// Unknown fields and parameters are refused, not ignored: a misspelt "max_grasp" must
// not silently fall back to the default. Errors throw InputError naming the field.
//
// Every field is checked here, before any work starts, except two things that need
// what the work makes: whether a mesh_id (of the mesh or of a mesh obstacle) is held
// (the service, MeshNotFound), and whether a score's source names a level and clusters
// of the segmentation (check_source() once it is segmented).
#pragma once

#include <Eigen/Geometry>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "api/figures_json.h"
#include "api/json_geometry.h"
#include "api/mesh_request.h"
#include "api/options.h"
#include "api/request_json.h"
#include "api/scene_json.h"
#include "core/grasp/grasp_evaluation.h"
#include "core/grasp/gripper.h"
#include "core/planning/planner.h"

namespace quadgrasp::api {

// Which mesh a request is about: one it sends, or one the server has by id.
struct MeshRef {
  std::optional<std::string> mesh_id;  // 64 lowercase hex digits
  std::optional<MeshPayload> payload;
  LengthUnit unit = LengthUnit::m;
};

struct SegmentRequest {
  MeshRef mesh;
  std::vector<double> levels;  // metres, sorted, no repeats
  bool face_ids = false;
  bool geometry = false;  // "include": ["geometry"]: the canonical mesh (mesh_geometry_json.h)
};

struct PlanRequest {
  MeshRef mesh;
  std::vector<double> levels;
  GripperParams gripper;
  size_t max_grasps = PlanOptions{}.max_grasps;
  ContactModelKind contact_model = PlanOptions{}.contact_model;
  bool allow_non_force_closure = false;  // also grasps with epsilon 0
  SceneRequest scene;                    // obstacles and object_pose
  FigureRequest figures;                 // object, gravity, pose_tolerance, support
  RankingRequest ranking;                // rank_by, min_separation
  bool pressure = false;  // "include": ["pressure"]: each contact's field (pressure_json.h)
};

struct ScoreRequest {
  MeshRef mesh;
  std::vector<double> levels;
  GripperParams gripper;
  ContactModelKind contact_model = ContactModelKind::quadric;
  GraspRequest grasp;  // its source's level and clusters: check_source() once segmented
  SceneRequest scene;
  FigureRequest figures;
  bool pressure = false;  // "include": ["pressure"]
};

constexpr size_t kMaxGraspsLimit = 1000;

SegmentRequest parse_segment_request(const Json& body);
PlanRequest parse_plan_request(const Json& body);
ScoreRequest parse_score_request(const Json& body);

using QueryParams = std::multimap<std::string, std::string>;
// `format` is what the content type says (model/stl -> stl), nullopt for
// application/octet-stream, where the `format` parameter is required.
SegmentRequest segment_request_from_query(std::string bytes, std::optional<MeshFormat> format,
                                          const QueryParams& query);
PlanRequest plan_request_from_query(std::string bytes, std::optional<MeshFormat> format,
                                    const QueryParams& query);

// True for 64 lowercase hex digits (a SHA-256, what mesh ids are).
bool is_mesh_id(std::string_view id);

// The segmentation parameters in one canonical string ("0.001,0.002,..." with %.17g):
// part of the cache key.
std::string levels_key(const std::vector<double>& levels);

}  // namespace quadgrasp::api
