#include "api/plan_answer.h"

#include <cmath>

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

namespace {

// The figures issue 11 adds, each only when it was computed and is a number.
void put_robust_and_grip_figures(Json& j, const Grasp& g, std::optional<double> max_grip_force_N) {
  auto finite = [](const std::optional<double>& v) { return v && std::isfinite(*v); };
  if (finite(g.robust_index)) j["robust_index"] = *g.robust_index;
  const auto& required = g.required_grip_force_N;
  if (finite(required)) j["required_grip_force"] = *required;
  if (finite(g.robust_required_grip_force_N))
    j["robust_required_grip_force"] = *g.robust_required_grip_force_N;
  if (!required || std::isnan(*required) || !max_grip_force_N) return;
  if (std::isinf(*required)) {  // no grip force holds the weight here
    j["holds"] = false;
    return;
  }
  j["holds"] = *required <= *max_grip_force_N;
  j["grip_force_margin"] = *max_grip_force_N - *required;
}

Json answer_head(const std::string& mesh_id, bool cached, const GripperParams& gripper,
                 const Figures& figures, const RankingRequest* ranking) {
  Json j = {{"mesh_id", mesh_id}, {"cached", cached}, {"gripper", gripper_json(gripper)}};
  put_figures_json(j, figures, ranking);
  return j;
}

}  // namespace

Json grasp_json(const Grasp& g, const std::optional<Eigen::Isometry3d>& X_WO,
                std::optional<double> max_grip_force_N) {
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
  put_robust_and_grip_figures(j, g, max_grip_force_N);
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
                 const Json& timing_ms, const std::vector<std::string>& warnings,
                 const Figures& figures, const RankingRequest& ranking) {
  Json grasps = Json::array();
  for (const Grasp& g : result.grasps)
    grasps.push_back(grasp_json(g, X_WO, gripper.max_grip_force));
  Json j = answer_head(mesh_id, cached, gripper, figures, &ranking);
  j["grasps"] = grasps;
  j["stats"] = stats_json(result.stats);
  j["warnings"] = warnings;
  j["timing_ms"] = timing_ms;
  return j;
}

Json score_answer(const std::string& mesh_id, bool cached, const GripperParams& gripper,
                  const ScoreResult& result, const std::optional<Eigen::Isometry3d>& X_WO,
                  const Json& timing_ms, const std::vector<std::string>& warnings,
                  const Figures& figures) {
  const bool held = result.reject == RejectReason::none;
  Json grasp = grasp_json(result.grasp, X_WO, gripper.max_grip_force);
  // A rejected pose holds nothing: its figures are null, not zeros that read as a grasp
  // (a width of 0, contacts at the origin, an index without an epsilon). The pose stays;
  // the figures that are there only when computed are not there.
  if (!held) {
    for (const char* key : {"width", "contacts", "stability_index", "epsilon"})
      grasp[key] = nullptr;
    for (const char* key : {"robust_index", "required_grip_force", "robust_required_grip_force",
                            "holds", "grip_force_margin"})
      grasp.erase(key);
  }
  Json j = answer_head(mesh_id, cached, gripper, figures, nullptr);
  j["grasp"] = grasp;
  j["rejected"] = held ? Json(nullptr) : Json(std::string(to_string(result.reject)));
  j["warnings"] = warnings;
  j["timing_ms"] = timing_ms;
  return j;
}

}  // namespace quadgrasp::api
