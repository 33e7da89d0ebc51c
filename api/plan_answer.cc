#include "api/plan_answer.h"

#include "api/request_json.h"
#include "core/mechanics/stability.h"

namespace quadgrasp::api {

Json source_json(const std::optional<GraspSource>& source) {
  if (!source) return nullptr;
  Json j = {{"type", std::string(to_string(source->type))},
            {"level", source->level},
            {"clusters", source->clusters}};
  if (source->ccp)
    j["ccp"] = {{"point", to_json(source->ccp->point)}, {"normal", to_json(source->ccp->normal)}};
  return j;
}

Json grasp_json(const Grasp& g, const std::optional<Eigen::Isometry3d>& X_WO) {
  Json contacts = Json::array();
  for (const PadContact& c : g.contacts)
    contacts.push_back({{"position", to_json(c.p_OC)},
                        {"normal", to_json(c.n_O)},
                        {"condition", std::string(to_string(c.condition))},
                        {"regions", c.regions},
                        {"stress_model", std::string(to_string(c.stress_model))},
                        {"e_n", c.e_n},
                        {"area", c.area}});
  Json j = {{"id", g.id},
            {"rank", g.rank},
            {"source", source_json(g.source)},
            {"pose", pose_json(g.X_OG)}};
  if (X_WO) j["pose_world"] = pose_json(*X_WO * g.X_OG);
  j["approach"] = to_json(Eigen::Vector3d(g.X_OG.linear().col(2)));
  j["closing"] = to_json(Eigen::Vector3d(g.X_OG.linear().col(0)));
  j["width"] = to_json_number(g.width_m);
  j["contacts"] = contacts;
  j["stability_index"] = g.stability_index;
  j["epsilon"] = g.epsilon;
  return j;
}

Json stats_json(const PlanStats& s) {
  auto count = [&](RejectReason r) {
    auto it = s.rejected.find(r);
    return it == s.rejected.end() ? size_t(0) : it->second;
  };
  return {{"candidates", s.candidates},
          {"returned", s.returned},
          {"refined", s.refined},
          {"rejected",
           {{"width", count(RejectReason::width)},
            {"no_contact", count(RejectReason::no_contact)},
            {"off_target", count(RejectReason::off_target)},
            {"collision", count(RejectReason::collision)},
            {"obstacle", count(RejectReason::obstacle)},
            {"degenerate_contact", count(RejectReason::degenerate_contact)},
            {"not_force_closure", count(RejectReason::not_force_closure)},
            {"duplicate", s.duplicates}}},
          {"limit_surface_edges", kLimitSurfaceEdges}};
}

Json plan_answer(const std::string& mesh_id, bool cached, const GripperParams& gripper,
                 const PlanResult& result, const std::optional<Eigen::Isometry3d>& X_WO,
                 const Json& timing_ms, const std::vector<std::string>& warnings) {
  Json grasps = Json::array();
  for (const Grasp& g : result.grasps) grasps.push_back(grasp_json(g, X_WO));
  return {{"mesh_id", mesh_id},
          {"cached", cached},
          {"gripper", gripper_json(gripper)},
          {"grasps", grasps},
          {"stats", stats_json(result.stats)},
          {"warnings", warnings},
          {"timing_ms", timing_ms}};
}

Json score_answer(const std::string& mesh_id, bool cached, const GripperParams& gripper,
                  const ScoreResult& result, const std::optional<Eigen::Isometry3d>& X_WO,
                  const Json& timing_ms, const std::vector<std::string>& warnings) {
  const bool held = result.reject == RejectReason::none;
  Json grasp = grasp_json(result.grasp, X_WO);
  // A rejected pose holds nothing: its figures are null, not zeros that read as a grasp
  // (a width of 0, contacts at the origin, an index without an epsilon). The pose stays.
  if (!held)
    for (const char* key : {"width", "contacts", "stability_index", "epsilon"})
      grasp[key] = nullptr;
  return {{"mesh_id", mesh_id},
          {"cached", cached},
          {"gripper", gripper_json(gripper)},
          {"grasp", grasp},
          {"rejected", held ? Json(nullptr) : Json(std::string(to_string(result.reject)))},
          {"warnings", warnings},
          {"timing_ms", timing_ms}};
}

}  // namespace quadgrasp::api
