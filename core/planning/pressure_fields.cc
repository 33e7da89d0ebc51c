#include "core/planning/pressure_fields.h"

#include "core/grasp/grasp_evaluation.h"
#include "core/mechanics/contact_model.h"

namespace quadgrasp {

std::array<PadPressureField, 2> pressure_fields(const PlanningContext& c, const Grasp& grasp,
                                                const GripperParams& g) {
  std::array<PadPressureField, 2> out;
  for (int i = 0; i < 2; ++i) {
    const int k = i == 0 ? 1 : -1;
    const Eigen::Isometry3d X_OP = open_pad_frame(grasp.X_OG, k, g.max_opening);
    PadPressureField& field = out[i];
    const PadContact pad = press_pad(c.mesh_surface, X_OP, g.pad_width, g.pad_length,
                                     g.closing_depth, PadSampling{}, &field.grid);
    field.X_OP = X_OP;
    if (!pad.touched) continue;
    field.X_OP.translation() += pad.first_touch_m * X_OP.linear().col(0);
    field.force_integral_m3 = pad.force_integral_m3;
    integrate_pressure(field.grid, 0.02, &field.cell_means);
    field.regions = pad.regions;
  }
  return out;
}

}  // namespace quadgrasp
