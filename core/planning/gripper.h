// The two-finger parallel gripper with soft pads, and its grasp frame G.
//
// G (DESIGN §1.4, §3): origin at the TCP, midway between the pads and at the middle
// of the pads' length; z = approach (palm towards object), x = closing axis,
// y = z × x (the pad-width direction). For a grasp of width W, finger k (k = ±1) is
// the box x ∈ k·[W/2, W/2 + finger_thickness], y ∈ ±pad_width/2,
// z ∈ [pad_length/2 − finger_length, pad_length/2]; the pad is its inner face; the
// palm is x ∈ ±palm_size[0]/2, y ∈ ±palm_size[1]/2,
// z ∈ [pad_length/2 − finger_length − palm_size[2], pad_length/2 − finger_length].
#pragma once

#include <Eigen/Core>

namespace quadgrasp {

// Every length in metres; the defaults are DESIGN §3's.
struct GripperParams {
  double max_opening = 0.085;
  double min_opening = 0.0;
  double pad_width = 0.022;   // along y_G
  double pad_length = 0.038;  // along z_G
  double finger_thickness = 0.008;
  double finger_length = 0.06;  // palm face to fingertip
  Eigen::Vector3d palm_size = Eigen::Vector3d(0.09, 0.04, 0.03);
  double closing_depth = 0.002;  // δ: how far each pad presses past first touch
  double friction = 0.5;         // μ, pad on object
  double pregrasp_distance = 0.05;
  double clearance = 0.005;  // extra opening per side on the approach
};

// Throws InputError (invalid_argument) naming the first field out of range.
void validate(const GripperParams& gripper);

}  // namespace quadgrasp
