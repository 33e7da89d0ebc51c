// An independent referee for grasp scores (issue 3's acceptance): rigid flat pads
// pressed into the triangle mesh under a Winkler foundation, torsion about the centre
// of pressure. It shares no code with the contact models: the height field is a
// z-buffer of the triangles rasterised onto a fine grid of the pad (no rays, no BVH,
// no fitted surface), and the integrals are plain sums over that grid.
#pragma once

#include <Eigen/Geometry>
#include <array>

#include "core/common/mesh.h"
#include "core/grasp/gripper.h"

namespace quadgrasp::testing {

struct RefereePad {
  bool touched = false;
  double first_touch_m = 0;  // from the open pad face along the closing direction
  double e_n_m = 0;
  double area_m2 = 0;
  int regions = 0;
};

struct RefereeGrasp {
  std::array<RefereePad, 2> contacts;  // [0]: finger at +x_G, [1]: at −x_G
  double width_m = 0;
  double stability_index = 0;
};

// cell_m: grid spacing on the pad (0.2 mm gives e_n to ~0.5 %).
RefereeGrasp referee_score(const Mesh& mesh, const Eigen::Isometry3d& X_OG,
                           const GripperParams& gripper, double cell_m = 0.0002);

}  // namespace quadgrasp::testing
