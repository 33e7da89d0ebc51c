#include "core/gripper.h"

#include <cmath>
#include <string>

#include "core/errors.h"

namespace quadgrasp {
namespace {

void require(bool ok, const char* field, const char* what) {
  if (!ok) throw InputError(InputErrorKind::invalid_argument, std::string("gripper.") + field + ": " + what);
}
bool length(double v, double max = 2.0) { return std::isfinite(v) && v > 0 && v <= max; }

}  // namespace

void validate(const GripperParams& g) {
  require(length(g.max_opening), "max_opening", "must be a length in (0, 2] m");
  require(std::isfinite(g.min_opening) && g.min_opening >= 0 && g.min_opening < g.max_opening, "min_opening",
          "must be ≥ 0 and below max_opening");
  require(length(g.pad_width), "pad_width", "must be a length in (0, 2] m");
  require(length(g.pad_length), "pad_length", "must be a length in (0, 2] m");
  require(length(g.finger_thickness), "finger_thickness", "must be a length in (0, 2] m");
  require(length(g.finger_length) && g.finger_length >= g.pad_length, "finger_length",
          "must be a length in (0, 2] m, at least pad_length");
  for (int i = 0; i < 3; ++i) require(length(g.palm_size[i]), "palm_size", "must be three lengths in (0, 2] m");
  require(length(g.closing_depth, 0.05) && g.closing_depth < g.pad_width, "closing_depth",
          "must be a depth in (0, 0.05] m");
  require(std::isfinite(g.friction) && g.friction > 0 && g.friction <= 5, "friction", "must be in (0, 5]");
  require(std::isfinite(g.pregrasp_distance) && g.pregrasp_distance >= 0 && g.pregrasp_distance <= 2,
          "pregrasp_distance", "must be in [0, 2] m");
  require(std::isfinite(g.clearance) && g.clearance >= 0 && g.clearance <= 0.5, "clearance", "must be in [0, 0.5] m");
}

}  // namespace quadgrasp
