#include "api/pressure_json.h"

namespace quadgrasp::api {

Json pressure_json(const PadPressureField& f) {
  const PressureGrid& grid = f.grid;
  Json values = f.cell_means;
  const Eigen::Matrix3d& R = f.X_OP.linear();
  return {{"origin", to_json(Eigen::Vector3d(f.X_OP.translation()))},
          {"x_axis", to_json(Eigen::Vector3d(R.col(0)))},
          {"y_axis", to_json(Eigen::Vector3d(R.col(1)))},
          {"z_axis", to_json(Eigen::Vector3d(R.col(2)))},
          {"y0", grid.y0_m},
          {"z0", grid.z0_m},
          {"dy", grid.dy_m},
          {"dz", grid.dz_m},
          {"ny", grid.ny},
          {"nz", grid.nz},
          {"values", values},
          {"force_integral", f.force_integral_m3},
          {"regions", f.regions}};
}

void put_pressure_fields(Json& grasp, const std::array<PadPressureField, 2>& fields) {
  Json& contacts = grasp["contacts"];
  if (!contacts.is_array()) return;  // a rejected score: no contact to carry a field
  for (size_t i = 0; i < 2 && i < contacts.size(); ++i)
    contacts[i]["pressure"] = pressure_json(fields[i]);
}

void put_plan_pressure(Json& answer, const PlanningContext& context,
                       const std::vector<Grasp>& grasps, const GripperParams& gripper,
                       ThreadPool* pool) {
  std::vector<std::array<PadPressureField, 2>> fields(grasps.size());
  parallel_for(pool, grasps.size(),
               [&](size_t k) { fields[k] = pressure_fields(context, grasps[k], gripper); });
  for (size_t k = 0; k < fields.size(); ++k) put_pressure_fields(answer["grasps"][k], fields[k]);
}

void put_score_pressure(Json& answer, const PlanningContext& context, const Grasp& grasp, bool held,
                        const GripperParams& gripper) {
  if (held) put_pressure_fields(answer["grasp"], pressure_fields(context, grasp, gripper));
}

}  // namespace quadgrasp::api
