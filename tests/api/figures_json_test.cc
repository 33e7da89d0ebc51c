// issue 11's request fields (api/figures_json.h): object, gravity, pose_tolerance,
// support, rank_by, min_separation, in JSON bodies and query strings; every bad value
// refused naming its field; their resolution against the mesh (the 12-triangle box of
// tests/support, closed and opened); and the answer's echo and grip force fields.
#include "api/figures_json.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "api/plan_answer.h"
#include "api/service_request.h"
#include "api/warnings.h"
#include "core/common/errors.h"
#include "tests/support/tiny_mesh_files.h"

namespace quadgrasp::api {
namespace {

const std::string kId(64, 'a');

Json plan_body(Json extra) {
  extra["mesh_id"] = kId;
  return extra;
}

// The message of the InputError `f` throws, and its kind; "" if it throws none.
template <class F>
std::pair<std::string, std::optional<InputErrorKind>> error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return {e.what(), e.kind()};
  }
  return {"", std::nullopt};
}

Mesh mesh_of(const testing::TinyMesh& t) {
  Mesh m;
  for (const auto& v : t.vertices) m.vertices.emplace_back(v[0], v[1], v[2]);
  for (const auto& f : t.faces) m.faces.push_back({f[0], f[1], f[2]});
  return m;
}

// The box x ∈ [-0.01, 0.05], y ∈ [0.02, 0.06], z ∈ [0.003, 0.103]: 2.4e-4 m³, centroid
// (0.02, 0.04, 0.053).
const Mesh& closed_box() {
  static const Mesh m = mesh_of(testing::tiny_box());
  return m;
}
// The same without its two x = -0.01 faces: not closed.
const Mesh& open_box() {
  static const Mesh m = [] {
    Mesh b = closed_box();
    b.faces.resize(10);
    return b;
  }();
  return m;
}

TEST(FigureRequests, DefaultsAreNoLoadEarthGravityTheDefaultToleranceAndTheIndex) {
  const PlanRequest r = parse_plan_request(plan_body(Json::object()));
  EXPECT_FALSE(r.figures.object);
  EXPECT_EQ(r.figures.gravity_W, Eigen::Vector3d(0, 0, -9.81));
  ASSERT_TRUE(r.figures.pose_tolerance);
  EXPECT_EQ(r.figures.pose_tolerance->position_m, 0.002);
  EXPECT_EQ(r.figures.pose_tolerance->angle_rad, 0.05);
  EXPECT_FALSE(r.figures.support_lowest);
  EXPECT_EQ(r.ranking.rank_by, RankBy::stability_index);
  EXPECT_EQ(r.ranking.min_separation.position_m, 0.005);
  EXPECT_NEAR(r.ranking.min_separation.angle_rad, 15 * std::numbers::pi / 180, 1e-15);
  EXPECT_EQ(r.max_grasps, PlanOptions{}.max_grasps);
}

TEST(FigureRequests, EveryFieldIsReadInSIUnitsWhateverTheMeshUnit) {
  // `unit` describes the mesh's numbers only: center_of_mass and the tolerances stay metres.
  Json body = {{"mesh", {{"vertices", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}}, {"faces", {{0, 1, 2}}}}},
               {"unit", "mm"},
               {"object", {{"mass", 0.35}, {"center_of_mass", {0.001, 0.002, 0.1}}}},
               {"gravity", {0, -9.81, 0}},
               {"pose_tolerance", {{"position", 0.005}}},
               {"support", "lowest"},
               {"rank_by", "required_grip_force"},
               {"min_separation", {{"position", 0.01}, {"angle", 0.5}}}};
  const PlanRequest r = parse_plan_request(body);
  ASSERT_TRUE(r.figures.object);
  EXPECT_EQ(*r.figures.object->mass_kg, 0.35);
  EXPECT_FALSE(r.figures.object->density_kg_m3);
  EXPECT_EQ(*r.figures.object->p_OOcm, Eigen::Vector3d(0.001, 0.002, 0.1));
  EXPECT_EQ(r.figures.gravity_W, Eigen::Vector3d(0, -9.81, 0));
  EXPECT_EQ(r.figures.pose_tolerance->position_m, 0.005);
  EXPECT_EQ(r.figures.pose_tolerance->angle_rad, 0.05);  // left out: its default
  EXPECT_TRUE(r.figures.support_lowest);
  EXPECT_EQ(r.ranking.rank_by, RankBy::required_grip_force);
  EXPECT_EQ(r.ranking.min_separation.position_m, 0.01);
  EXPECT_EQ(r.ranking.min_separation.angle_rad, 0.5);

  const PlanRequest density = parse_plan_request(plan_body(
      {{"object", {{"density", 1000}}}, {"pose_tolerance", nullptr}, {"rank_by", "epsilon"}}));
  EXPECT_EQ(*density.figures.object->density_kg_m3, 1000);
  EXPECT_FALSE(density.figures.object->p_OOcm);
  EXPECT_FALSE(density.figures.pose_tolerance) << "null turns the tolerance off";
  EXPECT_EQ(density.ranking.rank_by, RankBy::epsilon);
  EXPECT_EQ(parse_plan_request(plan_body({{"rank_by", "robust_index"}})).ranking.rank_by,
            RankBy::robust_index);
  EXPECT_FALSE(parse_plan_request(plan_body({{"object", nullptr}})).figures.object);

  const ScoreRequest s = parse_score_request({{"mesh_id", kId},
                                              {"grasp", {{"pose", Json::object()}}},
                                              {"object", {{"mass", 1}}},
                                              {"gravity", {0, 0, -1.62}},
                                              {"support", "lowest"},
                                              {"pose_tolerance", nullptr}});
  EXPECT_EQ(*s.figures.object->mass_kg, 1);
  EXPECT_EQ(s.figures.gravity_W.z(), -1.62);
  EXPECT_TRUE(s.figures.support_lowest);
  EXPECT_FALSE(s.figures.pose_tolerance);
}

TEST(FigureRequests, EveryBadValueIsRefusedNamingItsField) {
  const std::vector<std::pair<Json, std::string>> cases = {
      {{{"object", 0.35}}, "object: must be an object"},
      {{{"object", Json::object()}}, "object: give exactly one of mass (kg) and density (kg/m³)"},
      {{{"object", {{"mass", 1}, {"density", 1000}}}}, "object: give exactly one of mass"},
      {{{"object", {{"mass", 0}}}}, "object.mass: must be a mass in (0, 10000] kg"},
      {{{"object", {{"mass", -1}}}}, "object.mass: must be a mass in (0, 10000] kg"},
      {{{"object", {{"mass", "1"}}}}, "object.mass: must be a mass in (0, 10000] kg"},
      {{{"object", {{"mass", 2e4}}}}, "object.mass: must be a mass in (0, 10000] kg"},
      {{{"object", {{"density", 0}}}}, "object.density: must be a density in (0, 100000] kg/m³"},
      {{{"object", {{"mass", 1}, {"center_of_mass", {0, 0}}}}},
       "object.center_of_mass: must be a point [x, y, z] in the object frame"},
      {{{"object", {{"mass", 1}, {"center_of_mass", {0, 0, "z"}}}}},
       "object.center_of_mass: must be a point"},
      {{{"object", {{"mass", 1}, {"weight", 1}}}},
       "object.weight: unknown field of object (known: center_of_mass, density, mass)"},
      {{{"gravity", {0, 0, 0}}}, "gravity: its magnitude is 0 m/s²: must be an acceleration"},
      {{{"gravity", {0, 0, -1e4}}}, "gravity: its magnitude is 10000 m/s²"},
      {{{"gravity", {0, -9.81}}}, "gravity: must be an acceleration [x, y, z] in m/s²"},
      {{{"gravity", "down"}}, "gravity: must be an acceleration"},
      {{{"pose_tolerance", 0.002}},
       "pose_tolerance: must be an object {position (m), angle (rad)}"},
      {{{"pose_tolerance", {{"position", -0.001}}}},
       "pose_tolerance.position: must be a length in [0, 0.05] m"},
      {{{"pose_tolerance", {{"position", 0.5}}}}, "pose_tolerance.position: must be a length"},
      {{{"pose_tolerance", {{"angle", 1}}}},
       "pose_tolerance.angle: must be an angle in [0, 0.5] rad"},
      {{{"pose_tolerance", {{"pos", 0.001}}}},
       "pose_tolerance.pos: unknown field of pose_tolerance (known: angle, position)"},
      {{{"support", "table"}}, "support: must be \"lowest\""},
      {{{"support", true}}, "support: must be \"lowest\""},
      {{{"rank_by", "index"}},
       "rank_by: must be one of stability_index, robust_index, "
       "required_grip_force, epsilon ('index' is not)"},
      {{{"rank_by", 1}}, "rank_by: must be one of"},
      {{{"rank_by", "required_grip_force"}},
       "rank_by: required_grip_force needs an object {mass or density}"},
      {{{"rank_by", "robust_index"}, {"pose_tolerance", nullptr}},
       "rank_by: robust_index needs a pose tolerance, and pose_tolerance is null"},
      {{{"min_separation", {{"position", 2}}}},
       "min_separation.position: must be a length in [0, 1] m"},
      {{{"min_separation", {{"angle", 4}}}},
       "min_separation.angle: must be an angle in [0, 3.14159] rad"},
      {{{"min_separation", {{"distance", 1}}}}, "min_separation.distance: unknown field"},
      {{{"min_separation", "far"}}, "min_separation: must be an object"},
      {{{"gravty", {0, 0, -9.81}}}, "gravty: unknown field of a plan request"},
      {{{"gripper", {{"max_grip_force", -5}}}},
       "gripper.max_grip_force: must be a force in (0, 100000] N"},
  };
  for (const auto& [extra, message] : cases) {
    const auto [what, kind] = error_of([&] { parse_plan_request(plan_body(extra)); });
    EXPECT_EQ(what.substr(0, message.size()), message) << extra.dump() << " said: " << what;
    EXPECT_EQ(kind, InputErrorKind::invalid_argument) << extra.dump();
  }
}

TEST(FigureRequests, AScoreRefusesTheRankingFieldsByName) {
  for (const char* f : {"rank_by", "min_separation"}) {
    Json body = {{"mesh_id", kId}, {"grasp", {{"pose", Json::object()}}}};
    body[f] = f == std::string("rank_by") ? Json("epsilon") : Json(Json::object());
    const auto [what, kind] = error_of([&] { parse_score_request(body); });
    EXPECT_EQ(what, std::string(f) +
                        ": ranks and spaces a plan's grasps; a score has one grasp "
                        "(send " +
                        f + " to /v1/plan)");
  }
  const auto [what, kind] = error_of([&] {
    parse_score_request({{"mesh_id", kId}, {"grasp", {{"pose", Json::object()}}}, {"mas", 1}});
  });
  EXPECT_EQ(what.substr(0, 36), "mas: unknown field of a score reques");
}

TEST(FigureRequests, QueryParametersTakeThePlainValues) {
  const QueryParams q = {{"support", "lowest"},   {"rank_by", "required_grip_force"},
                         {"mass", "0.35"},        {"center_of_mass", "0,0.01,0.1"},
                         {"gravity", "0,0,-9.8"}, {"unit", "mm"}};
  const PlanRequest r = plan_request_from_query("solid x", MeshFormat::stl, q);
  EXPECT_TRUE(r.figures.support_lowest);
  EXPECT_EQ(r.ranking.rank_by, RankBy::required_grip_force);
  EXPECT_EQ(*r.figures.object->mass_kg, 0.35);
  EXPECT_EQ(*r.figures.object->p_OOcm, Eigen::Vector3d(0, 0.01, 0.1));
  EXPECT_EQ(r.figures.gravity_W, Eigen::Vector3d(0, 0, -9.8));
  const PlanRequest d = plan_request_from_query("solid x", MeshFormat::stl, {{"density", "1000"}});
  EXPECT_EQ(*d.figures.object->density_kg_m3, 1000);

  const std::vector<std::pair<QueryParams, std::string>> bad = {
      {{{"mass", "heavy"}}, "mass: 'heavy' is not a number"},
      {{{"mass", "0"}}, "object.mass: must be a mass in (0, 10000] kg"},
      {{{"mass", "1"}, {"density", "1000"}}, "object: give exactly one of mass"},
      {{{"center_of_mass", "0,0,0.1"}}, "object: give exactly one of mass"},
      {{{"gravity", "0,0"}}, "gravity: must be an acceleration"},
      {{{"gravity", "0,0,down"}}, "gravity: '0,0,down' is not three numbers x,y,z"},
      {{{"support", "floor"}}, "support: must be \"lowest\""},
      {{{"rank_by", "force"}}, "rank_by: must be one of"},
      {{{"rank_by", "required_grip_force"}}, "rank_by: required_grip_force needs an object"},
      {{{"pose_tolerance", "0.002"}}, "pose_tolerance: unknown query parameter"},
      {{{"support", "lowest"}, {"support", "lowest"}}, "support: given more than once"},
  };
  for (const auto& [params, message] : bad) {
    const auto [what, kind] =
        error_of([&] { plan_request_from_query("solid x", MeshFormat::stl, params); });
    EXPECT_EQ(what.substr(0, message.size()), message) << "said: " << what;
  }
}

TEST(FigureResolution, DensityTimesTheClosedBoxsVolumeAndItsCentroid) {
  const MassProperties mass = mass_properties(closed_box());
  ASSERT_TRUE(mass.closed);
  Scene scene;
  FigureRequest request;
  request.object = ObjectRequest{.density_kg_m3 = 1000};
  const Figures f = resolve_figures(request, closed_box(), mass, scene);
  ASSERT_TRUE(f.object);
  EXPECT_NEAR(f.object->volume_m3, 2.4e-4, 1e-9);
  EXPECT_NEAR(f.object->load.mass_kg, 0.24, 1e-6);
  EXPECT_NEAR((f.object->load.p_OOcm - Eigen::Vector3d(0.02, 0.04, 0.053)).norm(), 0, 1e-6);
  EXPECT_FALSE(f.object->center_of_mass_given);
  EXPECT_EQ(f.object->load.gravity_W, Eigen::Vector3d(0, 0, -9.81));
  EXPECT_TRUE(scene.obstacles.empty());
  const FigureOptions options = f.options();
  ASSERT_TRUE(options.load);
  EXPECT_NEAR(options.load->mass_kg, 0.24, 1e-6);
  ASSERT_TRUE(options.pose_tolerance);

  Json answer = Json::object();
  put_figures_json(answer, f, nullptr);
  EXPECT_EQ(answer["object"]["mass_from"], "density");
  EXPECT_EQ(answer["object"]["density"], 1000.0);
  EXPECT_EQ(answer["object"]["center_of_mass_from"], "volume_centroid");
  EXPECT_EQ(answer["gravity"], Json::array({0.0, 0.0, -9.81}));
  EXPECT_EQ(answer["pose_tolerance"], Json({{"position", 0.002}, {"angle", 0.05}}));
  EXPECT_FALSE(answer.contains("support"));
  EXPECT_FALSE(answer.contains("rank_by")) << "a score has no ranking";
}

// A closed mesh of no volume (a triangle's two sides, back to back): the density has
// nothing to multiply, and the message says so rather than "not closed".
TEST(FigureResolution, AClosedMeshOfNoVolumeNeedsAMass) {
  Mesh sheet;
  sheet.vertices = {{0, 0, 0}, {0.05, 0, 0}, {0.05, 0.05, 0}};
  sheet.faces = {{0, 1, 2}, {0, 2, 1}};
  const MassProperties mass = mass_properties(sheet);
  ASSERT_TRUE(mass.closed);
  ASSERT_EQ(mass.volume_m3, 0);
  Scene scene;
  FigureRequest request;
  request.object = ObjectRequest{.density_kg_m3 = 1000, .p_OOcm = Eigen::Vector3d(0, 0, 0)};
  auto [what, kind] = error_of([&] { resolve_figures(request, sheet, mass, scene); });
  EXPECT_EQ(kind, InputErrorKind::malformed) << "an unprocessable mesh: HTTP 422";
  EXPECT_EQ(what.substr(0, 56), "object.density: the mesh is closed but encloses no volum") << what;
  EXPECT_NE(what.find("give object.mass (kg) instead"), std::string::npos) << what;
}

TEST(FigureResolution, AMeshThatIsNotClosedNeedsMassAndCenterOfMass) {
  const MassProperties mass = mass_properties(open_box());
  ASSERT_FALSE(mass.closed);
  Scene scene;
  FigureRequest request;
  request.object = ObjectRequest{.density_kg_m3 = 1000, .p_OOcm = Eigen::Vector3d(0, 0, 0.05)};
  auto [what, kind] = error_of([&] { resolve_figures(request, open_box(), mass, scene); });
  EXPECT_EQ(kind, InputErrorKind::malformed) << "an unprocessable mesh: HTTP 422";
  EXPECT_EQ(what.substr(0, 38), "object.density: the mesh is not closed");
  EXPECT_NE(what.find("give object.mass (kg) instead"), std::string::npos) << what;
  // Where: the rim of the missing x = -0.01 side, its 4 edges, one of them by its corners.
  EXPECT_NE(what.find(": 4 edges are, one from (-0.01, "), std::string::npos) << what;
  EXPECT_NE(what.find(") m in the object frame"), std::string::npos) << what;

  request.object = ObjectRequest{.mass_kg = 0.3};
  std::tie(what, kind) = error_of([&] { resolve_figures(request, open_box(), mass, scene); });
  EXPECT_EQ(kind, InputErrorKind::malformed);
  EXPECT_EQ(what.substr(0, 54), "object.center_of_mass: required for this mesh: it is n");
  EXPECT_NE(what.find(": 4 edges are, one from (-0.01, "), std::string::npos) << what;

  request.object = ObjectRequest{.mass_kg = 0.3, .p_OOcm = Eigen::Vector3d(0, 0, 0.05)};
  const Figures f = resolve_figures(request, open_box(), mass, scene);
  EXPECT_EQ(f.object->load.mass_kg, 0.3);
  EXPECT_EQ(f.object->load.p_OOcm, Eigen::Vector3d(0, 0, 0.05));
  EXPECT_TRUE(f.object->center_of_mass_given);
  // Without an object nothing is asked of the mesh.
  EXPECT_NO_THROW(resolve_figures(FigureRequest{}, open_box(), mass, scene));
}

TEST(FigureResolution, SupportLowestIsAPlaneUnderTheLowestVertexAgainstGravity) {
  const MassProperties mass = mass_properties(closed_box());
  FigureRequest request;
  request.support_lowest = true;
  {  // Upright, no object pose: the box's bottom z = 0.003.
    Scene scene;
    scene.obstacles.push_back(ObstacleBox{});
    const Figures f = resolve_figures(request, closed_box(), mass, scene);
    ASSERT_EQ(scene.obstacles.size(), 2u) << "appended after the request's obstacles";
    const auto& plane = std::get<ObstaclePlane>(scene.obstacles[1]);
    EXPECT_NEAR(plane.point_W.z(), 0.003, 1e-7);
    EXPECT_EQ(plane.normal_W, Eigen::Vector3d(0, 0, 1));
    ASSERT_TRUE(f.support);
    Json answer = Json::object();
    put_figures_json(answer, f, nullptr);
    EXPECT_EQ(answer["support"]["type"], "plane");
    EXPECT_EQ(answer["support"]["normal"], Json::array({0.0, 0.0, 1.0}));
  }
  {  // Turned a quarter about x (y_O up) and lifted 1 m; gravity along -y_W: the lowest
     // point along gravity is the most negative y_W.
    Scene scene;
    Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
    X_WO.linear() = Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitX()).matrix();
    X_WO.translation() = Eigen::Vector3d(0, 0, 1);
    scene.X_WO = X_WO;
    request.gravity_W = Eigen::Vector3d(0, -3, 0);
    resolve_figures(request, closed_box(), mass, scene);
    const auto& plane = std::get<ObstaclePlane>(scene.obstacles.at(0));
    double lowest = INFINITY;
    for (const auto& p_OV : closed_box().vertices) lowest = std::min(lowest, (X_WO * p_OV).y());
    EXPECT_NEAR(plane.point_W.y(), lowest, 1e-12);
    EXPECT_NEAR((plane.normal_W - Eigen::Vector3d(0, 1, 0)).norm(), 0, 1e-12);
    for (const auto& p_OV : closed_box().vertices)
      EXPECT_GE(plane.normal_W.dot(X_WO * p_OV - plane.point_W), -1e-12) << "nothing below it";
  }
}

Grasp grasp_with(std::optional<double> required, std::optional<double> robust_required,
                 std::optional<double> robust_index) {
  Grasp g;
  g.stability_index = 0.01;
  g.epsilon = 0.1;
  g.required_grip_force_N = required;
  g.robust_required_grip_force_N = robust_required;
  g.robust_index = robust_index;
  return g;
}

TEST(GripForceAnswers, HoldsAndMarginWithAMaxGripForceAndNoInfinityAnywhere) {
  const double inf = std::numeric_limits<double>::infinity();
  const Json held = grasp_json(grasp_with(6.0, 9.0, 0.008), std::nullopt, 20.0);
  EXPECT_EQ(held["robust_index"], 0.008);
  EXPECT_EQ(held["required_grip_force"], 6.0);
  EXPECT_EQ(held["robust_required_grip_force"], 9.0);
  EXPECT_EQ(held["holds"], true);
  EXPECT_EQ(held["grip_force_margin"], 14.0);

  const Json slips = grasp_json(grasp_with(26.0, std::nullopt, std::nullopt), std::nullopt, 20.0);
  EXPECT_EQ(slips["holds"], false);
  EXPECT_EQ(slips["grip_force_margin"], -6.0);
  EXPECT_FALSE(slips.contains("robust_index"));

  const Json unknown_max = grasp_json(grasp_with(6.0, 9.0, 0.008), std::nullopt);
  EXPECT_FALSE(unknown_max.contains("holds"));
  EXPECT_FALSE(unknown_max.contains("grip_force_margin"));

  // No force holds: no number, holds false, no margin.
  const Json never = grasp_json(grasp_with(inf, inf, 0.0), std::nullopt, 20.0);
  EXPECT_FALSE(never.contains("required_grip_force"));
  EXPECT_FALSE(never.contains("robust_required_grip_force"));
  EXPECT_EQ(never["holds"], false);
  EXPECT_FALSE(never.contains("grip_force_margin"));
  EXPECT_EQ(never["robust_index"], 0.0);
  EXPECT_FALSE(grasp_json(grasp_with(inf, inf, 0.0), std::nullopt).contains("holds"));

  const Json no_load =
      grasp_json(grasp_with(std::nullopt, std::nullopt, 0.008), std::nullopt, 20.0);
  for (const char* key :
       {"required_grip_force", "robust_required_grip_force", "holds", "grip_force_margin"})
    EXPECT_FALSE(no_load.contains(key)) << key;
}

TEST(GripForceAnswers, APlanAnswerEchoesWhatItUsedAfterTheGripper) {
  const double inf = std::numeric_limits<double>::infinity();
  PlanResult result;
  result.grasps = {grasp_with(6.0, 7.0, 0.009), grasp_with(inf, inf, 0.0)};
  result.grasps[1].id = result.grasps[1].rank = 1;
  GripperParams gripper;
  gripper.max_grip_force = 5.0;
  Figures figures;
  figures.object = ResolvedObject{.load = {.mass_kg = 0.35}};
  RankingRequest ranking{.rank_by = RankBy::robust_index};
  const Json a =
      plan_answer("id", false, gripper, result, std::nullopt, Json::object(), {}, figures, ranking);
  std::vector<std::string> keys;
  for (const auto& [key, value] : a.items()) keys.push_back(key);
  EXPECT_EQ(keys, (std::vector<std::string>{"mesh_id", "cached", "gripper", "object", "gravity",
                                            "pose_tolerance", "rank_by", "min_separation", "grasps",
                                            "stats", "warnings", "timing_ms"}));
  EXPECT_EQ(a["gripper"]["max_grip_force"], 5.0);
  EXPECT_EQ(a["object"]["mass"], 0.35);
  EXPECT_EQ(a["object"]["mass_from"], "request");
  EXPECT_EQ(a["object"]["center_of_mass_from"], "volume_centroid");
  EXPECT_EQ(a["rank_by"], "robust_index");
  EXPECT_EQ(a["min_separation"]["position"], 0.005);
  EXPECT_EQ(a["grasps"][0]["holds"], false);
  EXPECT_EQ(a["grasps"][0]["grip_force_margin"], -1.0);

  // The warnings the answer carries for it.
  MeshInfo info;
  info.bbox_max = Eigen::Vector3d(0.05, 0.05, 0.2);
  const auto warnings = answer_warnings({.info = &info, .gripper = &gripper, .plan = &result});
  ASSERT_EQ(warnings.size(), 3u) << ::testing::PrintToString(warnings);
  EXPECT_EQ(warnings[0],
            "no grip force holds the object's weight in grasp 1 (the pads cannot resist its wrench "
            "at any force): required_grip_force is left out, holds is false");
  EXPECT_EQ(warnings[1],
            "no grip force holds the object's weight at every pose within pose_tolerance in grasp "
            "1: robust_required_grip_force is left out");
  EXPECT_EQ(
      warnings[2],
      "none of the grasps holds with max_grip_force 5 N: the least required_grip_force is 6 N "
      "(grasp 0)");

  gripper.max_grip_force = 10.0;  // grasp 0 holds: only the infinite ones are said
  EXPECT_EQ(answer_warnings({.info = &info, .gripper = &gripper, .plan = &result}).size(), 2u);
}

}  // namespace
}  // namespace quadgrasp::api
