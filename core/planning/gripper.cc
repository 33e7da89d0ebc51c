#include "core/planning/gripper.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "core/common/errors.h"

namespace quadgrasp {
namespace {

void require(bool ok, const char* field, const char* what) {
  if (!ok) throw InputError(InputErrorKind::invalid_argument, std::string("gripper.") + field + ": " + what);
}
// "gripper.closing_depth, gripper.pad_width: closing_depth (0.002 m) must be less than
// pad_width (1e-06 m)".
void require_pair(bool ok, const char* a, double a_value, const char* rule, const char* b, double b_value) {
  if (ok) return;
  char buf[256];
  std::snprintf(buf, sizeof buf, "gripper.%s, gripper.%s: %s (%g m) %s %s (%g m)", a, b, a, a_value, rule, b, b_value);
  throw InputError(InputErrorKind::invalid_argument, buf);
}
bool length(double v, double max = 2.0) { return std::isfinite(v) && v > 0 && v <= max; }

}  // namespace

void validate(const GripperParams& g) {
  // Each field's own range first, so that a value out of range is reported by its name;
  // then the rules between two fields, naming both with their values (either may be
  // the one the client sent, the other a default).
  require(length(g.max_opening), "max_opening", "must be a length in (0, 2] m");
  require(std::isfinite(g.min_opening) && g.min_opening >= 0, "min_opening", "must be a length ≥ 0 m");
  require(length(g.pad_width), "pad_width", "must be a length in (0, 2] m");
  require(length(g.pad_length), "pad_length", "must be a length in (0, 2] m");
  require(length(g.finger_thickness), "finger_thickness", "must be a length in (0, 2] m");
  require(length(g.finger_length), "finger_length", "must be a length in (0, 2] m");
  for (int i = 0; i < 3; ++i) require(length(g.palm_size[i]), "palm_size", "must be three lengths in (0, 2] m");
  require(length(g.closing_depth, 0.05), "closing_depth", "must be a depth in (0, 0.05] m");
  require(std::isfinite(g.friction) && g.friction > 0 && g.friction <= 5, "friction", "must be in (0, 5]");
  require(std::isfinite(g.pregrasp_distance) && g.pregrasp_distance >= 0 && g.pregrasp_distance <= 2,
          "pregrasp_distance", "must be in [0, 2] m");
  require(std::isfinite(g.clearance) && g.clearance >= 0 && g.clearance <= 0.5, "clearance", "must be in [0, 0.5] m");
  require_pair(g.min_opening < g.max_opening, "min_opening", g.min_opening, "must be below", "max_opening",
               g.max_opening);
  require_pair(g.pad_length <= g.finger_length, "pad_length", g.pad_length, "must not exceed", "finger_length",
               g.finger_length);
  require_pair(g.closing_depth < g.pad_width, "closing_depth", g.closing_depth, "must be less than", "pad_width",
               g.pad_width);
}

}  // namespace quadgrasp
