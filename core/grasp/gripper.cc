#include "core/grasp/gripper.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "core/common/errors.h"

namespace quadgrasp {
namespace {

void require(bool ok, const char* field, const char* what) {
  if (!ok)
    throw InputError(InputErrorKind::invalid_argument,
                     std::string("gripper.") + field + ": " + what);
}
// "gripper.closing_depth, gripper.pad_width: closing_depth (0.002 m) must be less than
// pad_width (1e-06 m)".
void require_pair(bool ok, const char* a, double a_value, const char* rule, const char* b,
                  double b_value) {
  if (ok) return;
  char buf[256];
  std::snprintf(buf, sizeof buf, "gripper.%s, gripper.%s: %s (%g m) %s %s (%g m)", a, b, a, a_value,
                rule, b, b_value);
  throw InputError(InputErrorKind::invalid_argument, buf);
}
constexpr double kUnbounded = std::numeric_limits<double>::infinity();

// The gripper's fields (GripperField, gripper.h): name, member, unit, noun, range, doc.
constexpr GripperField kFields[] = {
    {"max_opening", &GripperParams::max_opening, nullptr, "m", "a length", 0, 2, false,
     "widest the fingers open, pad to pad"},
    {"min_opening", &GripperParams::min_opening, nullptr, "m", "a length", 0, kUnbounded, true,
     "narrowest the fingers close, pad to pad"},
    {"pad_width", &GripperParams::pad_width, nullptr, "m", "a length", 0, 2, false,
     "pad size along y_G"},
    {"pad_length", &GripperParams::pad_length, nullptr, "m", "a length", 0, 2, false,
     "pad size along z_G"},
    {"finger_thickness", &GripperParams::finger_thickness, nullptr, "m", "a length", 0, 2, false,
     "finger size along x_G, behind its pad"},
    {"finger_length", &GripperParams::finger_length, nullptr, "m", "a length", 0, 2, false,
     "palm face to fingertip"},
    {"palm_size", nullptr, &GripperParams::palm_size, "m", "three lengths", 0, 2, false,
     "the palm box along x_G, y_G, z_G"},
    {"closing_depth", &GripperParams::closing_depth, nullptr, "m", "a depth", 0, 0.05, false,
     "δ: how far each pad presses past first touch"},
    {"friction", &GripperParams::friction, nullptr, "", "", 0, 5, false, "μ, pad on object"},
    {"pregrasp_distance", &GripperParams::pregrasp_distance, nullptr, "m", "", 0, 2, true,
     "how far back along −z_G the approach starts"},
    {"clearance", &GripperParams::clearance, nullptr, "m", "", 0, 0.5, true,
     "extra opening per side on the approach"},
    {"max_grip_force", nullptr, nullptr, "N", "a force", 0, 1e5, false,
     "the most each pad can press with (optional: absent, no grasp says whether it holds)",
     &GripperParams::max_grip_force},
};

// Every member of GripperParams has its row: their sizes add up to the struct's.
constexpr size_t table_bytes() {
  size_t bytes = 0;
  for (const GripperField& f : kFields)
    bytes += f.scalar     ? sizeof(double)
             : f.optional ? sizeof(std::optional<double>)
                          : sizeof(Eigen::Vector3d);
  return bytes;
}
static_assert(table_bytes() == sizeof(GripperParams),
              "a member of GripperParams has no row in kFields (or a row is missing its member)");

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

double* GripperField::values(GripperParams& g) const {
  if (scalar) return &(g.*scalar);
  if (vector) return (g.*vector).data();
  std::optional<double>& v = g.*optional;
  if (!v) v = 0.0;
  return &*v;
}

const double* GripperField::values(const GripperParams& g) const {
  static constexpr double kAbsent = std::numeric_limits<double>::quiet_NaN();
  if (scalar) return &(g.*scalar);
  if (vector) return (g.*vector).data();
  const std::optional<double>& v = g.*optional;
  return v ? &*v : &kAbsent;
}

bool GripperField::in_range(double v) const {
  return std::isfinite(v) && (lo_closed ? v >= lo : v > lo) && v <= hi;
}

std::string GripperField::range_text() const {
  std::string text = "must be ";
  if (*noun) text += std::string(noun) + " ";
  if (std::isinf(hi))
    text += (lo_closed ? "≥ " : "> ") + format_number(lo);
  else
    text += std::string("in ") + (lo_closed ? "[" : "(") + format_number(lo) + ", " +
            format_number(hi) + "]";
  if (*unit) text += std::string(" ") + unit;
  return text;
}

std::span<const GripperField> gripper_fields() {
  return kFields;
}

const GripperField* find_gripper_field(std::string_view name) {
  for (const GripperField& f : kFields)
    if (name == f.name) return &f;
  return nullptr;
}

std::string gripper_field_names() {
  std::string names;
  for (const GripperField& f : kFields) names += (names.empty() ? "" : ", ") + std::string(f.name);
  return names;
}

void validate(const GripperParams& g) {
  // Each field's own range first, so that a value out of range is reported by its name;
  // then the rules between two fields, naming both with their values (either may be
  // the one the client sent, the other a default).
  for (const GripperField& f : kFields) {
    if (!f.present(g)) continue;  // an optional field left out
    const double* v = f.values(g);
    for (int i = 0; i < f.count(); ++i)
      if (!f.in_range(v[i])) require(false, f.name, f.range_text().c_str());
  }
  require_pair(g.min_opening < g.max_opening, "min_opening", g.min_opening, "must be below",
               "max_opening", g.max_opening);
  require_pair(g.pad_length <= g.finger_length, "pad_length", g.pad_length, "must not exceed",
               "finger_length", g.finger_length);
  require_pair(g.closing_depth < g.pad_width, "closing_depth", g.closing_depth, "must be less than",
               "pad_width", g.pad_width);
}

}  // namespace quadgrasp
