#include "api/figures_json.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <set>
#include <string>

#include "api/bad_request.h"
#include "core/common/errors.h"
#include "core/common/parse_number.h"

namespace quadgrasp::api {
namespace {

[[noreturn]] void unprocessable(const std::string& message) {
  throw InputError(InputErrorKind::malformed, message);
}

const Json& field(const Json& body, const char* key) {
  static const Json kNull;
  const auto it = body.find(key);
  return it == body.end() ? kNull : *it;
}

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// A number in [lo, hi] (or (lo, hi] when !lo_closed), named in the message with its unit.
double ranged(const Json& j, const std::string& name, const char* noun, double lo, bool lo_closed,
              double hi, const char* unit) {
  const std::string range = std::string(noun) + " in " + (lo_closed ? "[" : "(") + number_text(lo) +
                            ", " + number_text(hi) + "] " + unit;
  if (!j.is_number()) bad(name + ": must be " + range);
  const double v = j.get<double>();
  if (!std::isfinite(v) || (lo_closed ? v < lo : v <= lo) || v > hi)
    bad(name + ": must be " + range);
  return v;
}

Eigen::Vector3d vector3(const Json& j, const std::string& name, const char* what) {
  if (!j.is_array() || j.size() != 3) bad(name + ": must be " + what);
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    if (!j[i].is_number() || !std::isfinite(j[i].get<double>())) bad(name + ": must be " + what);
    v[i] = j[i].get<double>();
  }
  return v;
}

void refuse_unknown(const Json& j, const std::string& name, const std::set<std::string>& known) {
  for (const auto& [key, value] : j.items())
    if (!known.count(key)) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      bad(name + "." + key + ": unknown field of " + name + " (known: " + list + ")");
    }
}

std::optional<ObjectRequest> object_from_json(const Json& j) {
  if (j.is_null()) return std::nullopt;
  if (!j.is_object())
    bad("object: must be an object {mass (kg) or density (kg/m³), center_of_mass (optional)}");
  refuse_unknown(j, "object", {"mass", "density", "center_of_mass"});
  const Json& mass = field(j, "mass");
  const Json& density = field(j, "density");
  if (mass.is_null() == density.is_null())
    bad("object: give exactly one of mass (kg) and density (kg/m³)");
  ObjectRequest o;
  if (!mass.is_null()) o.mass_kg = ranged(mass, "object.mass", "a mass", 0, false, 1e4, "kg");
  if (!density.is_null())
    o.density_kg_m3 = ranged(density, "object.density", "a density", 0, false, 1e5, "kg/m³");
  const Json& com = field(j, "center_of_mass");
  if (!com.is_null())
    o.p_OOcm = vector3(com, "object.center_of_mass",
                       "a point [x, y, z] in the object frame, 3 finite numbers in metres");
  return o;
}

PoseTolerance tolerance_from_json(const Json& j) {
  if (!j.is_object())
    bad("pose_tolerance: must be an object {position (m), angle (rad)}, or null for none");
  refuse_unknown(j, "pose_tolerance", {"position", "angle"});
  PoseTolerance t;
  if (!field(j, "position").is_null())
    t.position_m = ranged(j["position"], "pose_tolerance.position", "a length", 0, true, 0.05, "m");
  if (!field(j, "angle").is_null())
    t.angle_rad = ranged(j["angle"], "pose_tolerance.angle", "an angle", 0, true, 0.5, "rad");
  return t;
}

MinSeparation separation_from_json(const Json& j) {
  MinSeparation s;
  if (j.is_null()) return s;
  if (!j.is_object()) bad("min_separation: must be an object {position (m), angle (rad)}");
  refuse_unknown(j, "min_separation", {"position", "angle"});
  if (!field(j, "position").is_null())
    s.position_m = ranged(j["position"], "min_separation.position", "a length", 0, true, 1, "m");
  if (!field(j, "angle").is_null())
    s.angle_rad =
        ranged(j["angle"], "min_separation.angle", "an angle", 0, true, std::numbers::pi, "rad");
  return s;
}

RankBy rank_by_from_json(const Json& j) {
  const char* message =
      "rank_by: must be one of stability_index, robust_index, required_grip_force, epsilon";
  if (j.is_null()) return RankBy::stability_index;
  if (!j.is_string()) bad(message);
  for (RankBy r : {RankBy::stability_index, RankBy::robust_index, RankBy::required_grip_force,
                   RankBy::epsilon})
    if (j.get<std::string>() == to_string(r)) return r;
  std::string detail(message);  // appended, not concatenated: GCC 12 warns (falsely) on +
  detail.append(" ('").append(j.get<std::string>()).append("' is not)");
  bad(detail);
}

Json tolerance_json(double position_m, double angle_rad) {
  return {{"position", position_m}, {"angle", angle_rad}};
}

}  // namespace

FigureRequest parse_figures(const Json& body) {
  FigureRequest r;
  r.object = object_from_json(field(body, "object"));
  const Json& gravity = field(body, "gravity");
  if (!gravity.is_null()) {
    const char* what = "an acceleration [x, y, z] in m/s², world frame, e.g. [0, 0, -9.81]";
    r.gravity_W = vector3(gravity, "gravity", what);
    const double g = r.gravity_W.norm();
    if (!(g >= 1e-3) || g > 1e3)
      bad("gravity: its magnitude is " + number_text(g) + " m/s²: must be " + what +
          ", of magnitude in [0.001, 1000]");
  }
  const auto tolerance = body.find("pose_tolerance");
  if (tolerance != body.end())
    r.pose_tolerance =
        tolerance->is_null() ? std::nullopt : std::optional(tolerance_from_json(*tolerance));
  const Json& support = field(body, "support");
  if (!support.is_null()) {
    if (!support.is_string() || support.get<std::string>() != "lowest")
      bad("support: must be \"lowest\" (a plane under the object's lowest point, normal "
          "against gravity)");
    r.support_lowest = true;
  }
  return r;
}

RankingRequest parse_ranking(const Json& body, const FigureRequest& figures) {
  RankingRequest r;
  r.rank_by = rank_by_from_json(field(body, "rank_by"));
  if (r.rank_by == RankBy::robust_index && !figures.pose_tolerance)
    bad("rank_by: robust_index needs a pose tolerance, and pose_tolerance is null");
  if (r.rank_by == RankBy::required_grip_force && !figures.object)
    bad("rank_by: required_grip_force needs an object {mass or density} to weigh");
  r.min_separation = separation_from_json(field(body, "min_separation"));
  return r;
}

Json figure_query_value(const std::string& key, const std::string& value) {
  if (key == "support" || key == "rank_by") return value;
  if (key == "mass" || key == "density") {
    const auto v = parse_double(value);
    if (!v) bad(key + ": '" + value + "' is not a number");
    return *v;
  }
  // center_of_mass, gravity: "x,y,z"
  Json list = Json::array();
  size_t start = 0;
  while (start <= value.size()) {
    size_t end = value.find(',', start);
    if (end == std::string::npos) end = value.size();
    const auto v = parse_double(std::string_view(value).substr(start, end - start));
    if (!v) bad(key + ": '" + value + "' is not three numbers x,y,z");
    list.push_back(*v);
    start = end + 1;
  }
  return list;
}

namespace {

// Where a mesh that is not closed is open, for its error: how many edges make it so and
// one of them, in the object frame (metres, after --unit), with the usual cause.
std::string where_open(const MassProperties& mass) {
  if (mass.closed || mass.open_edges == 0) return "";
  const Eigen::Vector3d &a = mass.an_open_edge[0], &b = mass.an_open_edge[1];
  char text[400];
  std::snprintf(text, sizeof text,
                ": %zu edge%s, one from (%.6g, %.6g, %.6g) to (%.6g, %.6g, %.6g) m in the object "
                "frame; corners are one vertex only where their coordinates are exactly equal, "
                "so a seam whose two sides were computed apart stays open",
                mass.open_edges, mass.open_edges == 1 ? " is" : "s are", a.x(), a.y(), a.z(), b.x(),
                b.y(), b.z());
  return text;
}

}  // namespace

FigureOptions Figures::options() const {
  FigureOptions o;
  if (object) o.load = object->load;
  o.pose_tolerance = pose_tolerance;
  return o;
}

Figures resolve_figures(const FigureRequest& request, const Mesh& mesh, const MassProperties& mass,
                        Scene& scene) {
  Figures f;
  f.gravity_W = request.gravity_W;
  f.pose_tolerance = request.pose_tolerance;
  if (request.object) {
    const ObjectRequest& o = *request.object;
    ResolvedObject r;
    r.load.gravity_W = request.gravity_W;
    r.volume_m3 = mass.volume_m3;
    r.parts = mass.parts;
    if (o.density_kg_m3) {
      if (!mass.closed)
        unprocessable(
            "object.density: the mesh is not closed (some edge is not shared by exactly two faces "
            "running it in opposite directions" +
            where_open(mass) +
            "), so it has no volume to multiply the density by: give object.mass (kg) instead");
      if (!(mass.volume_m3 > 0))
        unprocessable(
            "object.density: the mesh is closed but encloses no volume (its faces lie back to "
            "back, as a flat sheet's two sides), so there is none to multiply the density by: "
            "give object.mass (kg) instead");
      r.density_kg_m3 = o.density_kg_m3;
      r.load.mass_kg = *o.density_kg_m3 * mass.volume_m3;
    } else {
      r.load.mass_kg = *o.mass_kg;
    }
    if (o.p_OOcm) {
      r.load.p_OOcm = *o.p_OOcm;
      r.center_of_mass_given = true;
    } else {
      if (!mass.closed)
        unprocessable(
            "object.center_of_mass: required for this mesh: it is not closed (some edge is not "
            "shared by exactly two faces running it in opposite directions" +
            where_open(mass) +
            "), so its volume centroid is not the centre of mass; give center_of_mass [x, y, z] "
            "in metres, object frame");
      r.load.p_OOcm = mass.p_OOcm;
    }
    f.object = r;
  }
  if (request.support_lowest && !mesh.vertices.empty()) {
    // Lowest along gravity, in W: the vertex farthest down ĝ.
    const Eigen::Vector3d down_W = request.gravity_W.normalized();
    const Eigen::Isometry3d X_WO = scene.object_pose();
    double lowest = -std::numeric_limits<double>::infinity();
    Eigen::Vector3d p_WL = X_WO * mesh.vertices[0];
    for (const Eigen::Vector3d& p_OV : mesh.vertices) {
      const Eigen::Vector3d p_WV = X_WO * p_OV;
      const double depth = down_W.dot(p_WV);
      if (depth > lowest) lowest = depth, p_WL = p_WV;
    }
    ObstaclePlane plane;
    plane.point_W = p_WL;
    plane.normal_W = -down_W + Eigen::Vector3d::Zero();  // + 0: no -0 in the answer
    scene.obstacles.push_back(plane);
    f.support = plane;
  }
  return f;
}

void put_figures_json(Json& answer, const Figures& f, const RankingRequest* ranking) {
  if (f.object) {
    const ResolvedObject& o = *f.object;
    Json object = {{"mass", o.load.mass_kg},
                   {"mass_from", o.density_kg_m3 ? "density" : "request"}};
    if (o.density_kg_m3) {
      object["density"] = *o.density_kg_m3;
      object["volume"] = o.volume_m3;
    }
    object["center_of_mass"] = to_json(o.load.p_OOcm);
    object["center_of_mass_from"] = o.center_of_mass_given ? "request" : "volume_centroid";
    answer["object"] = object;
  }
  answer["gravity"] = to_json(f.gravity_W);
  answer["pose_tolerance"] =
      f.pose_tolerance ? tolerance_json(f.pose_tolerance->position_m, f.pose_tolerance->angle_rad)
                       : Json(nullptr);
  if (f.support)
    answer["support"] = {{"type", "plane"},
                         {"point", to_json(f.support->point_W)},
                         {"normal", to_json(f.support->normal_W)}};
  if (ranking) {
    answer["rank_by"] = std::string(to_string(ranking->rank_by));
    answer["min_separation"] =
        tolerance_json(ranking->min_separation.position_m, ranking->min_separation.angle_rad);
  }
}

}  // namespace quadgrasp::api
