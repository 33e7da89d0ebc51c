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
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace quadgrasp {

// Every length in metres; the defaults are DESIGN §3's. What each member means, its
// unit and range are its row in the field table below (gripper.cc): a member without
// a row fails to compile there. An optional member has no default: absent, it is
// unknown (max_grip_force: then no grasp says whether it holds).
struct GripperParams {
  double max_opening = 0.085;
  double min_opening = 0.0;
  double pad_width = 0.022;
  double pad_length = 0.038;
  double finger_thickness = 0.008;
  double finger_length = 0.06;
  Eigen::Vector3d palm_size = Eigen::Vector3d(0.09, 0.04, 0.03);
  double closing_depth = 0.002;
  double friction = 0.5;
  double pregrasp_distance = 0.05;
  double clearance = 0.005;
  std::optional<double> max_grip_force;  // N each pad can press with; absent: unknown
};

// The one table of the gripper's fields (gripper.cc), in DESIGN §3's order: it drives
// the JSON parsing and echo (api/request_json.cc), validate() and the plan memo's key
// (planner.cc). A field is `count` doubles: a scalar (1), a 3-vector (palm_size) or an
// optional scalar (1, max_grip_force: it may be absent); every value must lie in the
// field's range, lo < v ≤ hi (lo ≤ v ≤ hi when lo_closed; hi may be +∞). Its default
// is GripperParams's initializer (an optional field has none).
// An absent optional field reads as one NaN through values(const) — no valid value is
// NaN, so a loop over values() (the memo key) tells absence from every value — and is
// skipped by validate() and left out of the echo; values(non-const) engages it (at 0)
// to be written. present() says which.
// A new field: a member above, a row in the table, and its documentation (README's
// gripper section, api/openapi.json's Gripper and GripperInput).
struct GripperField {
  const char* name;                         // the C++ member's and the JSON field's
  double GripperParams::*scalar = nullptr;  // one of scalar, vector, optional is set
  Eigen::Vector3d GripperParams::*vector = nullptr;
  const char* unit;  // "m", "N", or "" for a pure number
  const char* noun;  // how a range message names the value: "a length", ""
  double lo, hi;
  bool lo_closed;
  const char* doc;  // one line
  std::optional<double> GripperParams::*optional = nullptr;

  int count() const { return vector ? 3 : 1; }
  bool is_optional() const { return optional != nullptr; }
  bool present(const GripperParams& g) const { return !optional || (g.*optional).has_value(); }
  double* values(GripperParams& g) const;              // engages an absent optional field
  const double* values(const GripperParams& g) const;  // an absent one: one NaN
  bool in_range(double v) const;
  // "must be a length in (0, 2] m": what validate() says of a value out of range.
  std::string range_text() const;
};
std::span<const GripperField> gripper_fields();
const GripperField* find_gripper_field(std::string_view name);  // null if none
// "max_opening, min_opening, ...": the field names in table order.
std::string gripper_field_names();

// Throws InputError (invalid_argument) naming the first field out of range (each
// field's own range in table order), then the first rule between two fields broken
// (min_opening < max_opening, pad_length ≤ finger_length, closing_depth < pad_width).
void validate(const GripperParams& gripper);

}  // namespace quadgrasp
