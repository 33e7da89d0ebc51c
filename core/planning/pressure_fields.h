// The pressure under each pad of a grasp at its returned pose (issue 13: the paper's
// Fig. 8 made live), for a client to draw: the mesh contact model's field, the one the
// grasp's figures come from (grasp_figures.h), pressed again from the returned pose.
//
// Each field is the fine grid press_pad() integrated (pad_pressure.h): cells over the
// pressed region's box (about 256, plus a ring of one cell; never more than ~600 on
// any pose), each with its indentation g = δ − h at its centre, in pad coordinates
// (y along the pad's width y_P = y_G, z along its length z_P = z_G, metres). The
// Winkler pressure is k·max(0, g): reported with k = 1 (metres), as force_integral is.
// X_OP places the grid: its origin is the pad's centre on the first-touch plane (where
// the contact's centre of pressure lies), x_P the closing direction.
// Thread-safe; about one mesh press per pad (35-70 µs on the shipped bottle).
#pragma once

#include <Eigen/Geometry>
#include <array>

#include "core/mechanics/pad_pressure.h"
#include "core/planning/planner.h"

namespace quadgrasp {

struct PadPressureField {
  Eigen::Isometry3d X_OP = Eigen::Isometry3d::Identity();  // at the first touch
  PressureGrid grid;                                       // empty: the pad touches nothing
  // Each cell's mean of max(0, g), as the figures integrate it (integrate_pressure()):
  // their sum times the cell area is force_integral_m3. What a client draws and sums.
  std::vector<double> cell_means;
  double force_integral_m3 = 0;  // the pad's ∫∫ max(0, g) dA (with the edge corrections)
  int regions = 0;               // the pad's pressed patches (specks under 2 % ignored)
};

// [0]: the finger at +x_G, [1]: at −x_G, as Grasp::contacts.
std::array<PadPressureField, 2> pressure_fields(const PlanningContext& c, const Grasp& grasp,
                                                const GripperParams& gripper);

}  // namespace quadgrasp
