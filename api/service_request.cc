#include "api/service_request.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "api/bad_request.h"
#include "api/options.h"
#include "api/request_json.h"
#include "core/common/errors.h"
#include "core/segmentation/segmentation.h"

namespace quadgrasp::api {
namespace {

std::string joined(const std::set<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// A field by reference (Json::value() copies, and a mesh's data may be megabytes), null
// when absent.
const Json& field(const Json& body, const char* key) {
  static const Json kNull;
  const auto it = body.find(key);
  return it == body.end() ? kNull : *it;
}

void refuse_unknown(const Json& body, const std::set<std::string>& known, const char* what) {
  for (const auto& [key, value] : body.items())
    if (!known.count(key))
      bad(key + ": unknown field of " + what + " (known: " + joined(known) + ")");
}

// The fields of a request: `base` and the figure fields (api/figures_json.h).
std::set<std::string> with_figures(std::set<std::string> base, bool ranking) {
  for (const char* f : kFigureFields) base.insert(f);
  if (ranking)
    for (const char* f : kRankingFields) base.insert(f);
  return base;
}

// "include": what an answer carries besides its defaults, as an array of names, each one
// of `known` (repeats allowed). An empty array or none: nothing more.
std::set<std::string> includes_from_json(const Json& j, const std::set<std::string>& known) {
  std::set<std::string> out;
  if (j.is_null()) return out;
  if (!j.is_array()) bad("include: must be an array of names (known: " + joined(known) + ")");
  for (size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_string() || !known.count(j[i].get<std::string>()))
      bad("include[" + std::to_string(i) + "]: must be one of " + joined(known));
    out.insert(j[i].get<std::string>());
  }
  return out;
}

std::vector<double> normalized_levels(std::vector<double> levels) {
  std::sort(levels.begin(), levels.end());
  levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
  return levels;
}

std::vector<double> levels_from_json(const Json& j) {
  if (j.is_null()) return normalized_levels(SegmentationOptions{}.levels_m);
  if (j.is_string()) return normalized_levels(parse_levels(j.get<std::string>()));
  if (!j.is_array() || j.empty() || j.size() > kMaxLevels)
    bad("levels: must be an array of 1 to " + std::to_string(kMaxLevels) +
        " error thresholds in metres, e.g. [0.001, 0.002]");
  std::vector<double> levels;
  for (size_t i = 0; i < j.size(); ++i) {
    const double v = j[i].is_number() ? j[i].get<double>() : NAN;
    if (!std::isfinite(v) || v <= 0 || v > 1)
      bad("levels[" + std::to_string(i) +
          "]: must be an error threshold in metres, a number in (0, 1]");
    levels.push_back(v);
  }
  return normalized_levels(levels);
}

LengthUnit unit_from(const std::string& name) {
  const auto unit = parse_length_unit(name);
  if (!unit) bad("unit: '" + name + "' is not one of m, cm, mm, in");
  return *unit;
}

LengthUnit unit_from_json(const Json& j) {
  if (j.is_null()) return LengthUnit::m;
  if (!j.is_string()) bad("unit: must be one of \"m\", \"cm\", \"mm\", \"in\"");
  return unit_from(j.get<std::string>());
}

ContactModelKind contact_model_from(const std::string& name) {
  if (name == "quadric") return ContactModelKind::quadric;
  if (name == "mesh") return ContactModelKind::mesh;
  bad("contact_model: '" + name + "' is not one of quadric, mesh");
}

ContactModelKind contact_model_from_json(const Json& j) {
  if (j.is_null()) return ContactModelKind::quadric;
  if (!j.is_string()) bad("contact_model: must be \"quadric\" or \"mesh\"");
  return contact_model_from(j.get<std::string>());
}

size_t max_grasps_from_json(const Json& j) {
  if (j.is_null()) return PlanOptions{}.max_grasps;
  if (!j.is_number_integer() || j.get<int64_t>() < 1 || j.get<int64_t>() > int64_t(kMaxGraspsLimit))
    bad("max_grasps: must be an integer in [1, " + std::to_string(kMaxGraspsLimit) + "]");
  return j.get<size_t>();
}

MeshRef mesh_ref_from_json(const Json& body) {
  MeshRef ref;
  const Json& mesh = field(body, "mesh");
  const Json& id = field(body, "mesh_id");
  if (!mesh.is_null() && !id.is_null()) bad("mesh, mesh_id: send one of them, not both");
  if (mesh.is_null() && id.is_null()) bad("mesh: required (or mesh_id, for a mesh the server has)");
  ref.unit = unit_from_json(field(body, "unit"));
  if (!id.is_null()) {
    if (!id.is_string() || !is_mesh_id(id.get<std::string>()))
      bad("mesh_id: must be a mesh id as the server answered it (64 hex digits)");
    if (body.contains("unit"))
      bad("unit: describes a mesh sent with the request, not one named by mesh_id");
    ref.mesh_id = id.get<std::string>();
  } else {
    ref.payload = parse_mesh_json(mesh, "mesh");
  }
  return ref;
}

void require_object(const Json& body) {
  if (!body.is_object()) bad("the body must be a JSON object");
}

// Query parameters: each at most once, all known.
class Query {
 public:
  Query(const QueryParams& params, const std::set<std::string>& known) : params_(params) {
    for (const auto& [key, value] : params) {
      if (!known.count(key)) bad(key + ": unknown query parameter (known: " + joined(known) + ")");
      if (params.count(key) > 1) bad(key + ": given more than once");
    }
  }
  std::optional<std::string> get(const std::string& key) const {
    const auto it = params_.find(key);
    return it == params_.end() ? std::nullopt : std::optional<std::string>(it->second);
  }

 private:
  const QueryParams& params_;
};

MeshRef mesh_ref_from_query(std::string bytes, std::optional<MeshFormat> format, const Query& q) {
  MeshRef ref;
  if (const auto name = q.get("format")) {
    const auto named = parse_mesh_format(*name);
    if (!named)
      throw InputError(InputErrorKind::unsupported_format,
                       "format: '" + *name + "' is not one of stl, obj, ply, off, glb");
    if (format && *format != *named)
      bad("format: '" + *name + "' contradicts the content type, which says " +
          std::string(to_string(*format)));
    format = named;
  }
  if (!format)
    bad("format: required with Content-Type application/octet-stream (stl, obj, ply, off or glb)");
  ref.unit = q.get("unit") ? unit_from(*q.get("unit")) : LengthUnit::m;
  ref.payload = MeshFile{*format, std::move(bytes)};
  return ref;
}

std::vector<double> levels_from_query(const Query& q) {
  return normalized_levels(q.get("levels") ? parse_levels(*q.get("levels"))
                                           : SegmentationOptions{}.levels_m);
}

// include=a,b as a query parameter: the names of includes_from_json().
std::set<std::string> includes_from_query(const Query& q, const std::set<std::string>& known) {
  std::set<std::string> out;
  const auto v = q.get("include");
  if (!v) return out;
  size_t start = 0;
  while (start <= v->size()) {
    const size_t end = std::min(v->find(',', start), v->size());
    const std::string name = v->substr(start, end - start);
    if (!known.count(name))
      bad("include: '" + name + "' is not one of " + joined(known) + " (comma separated)");
    out.insert(name);
    start = end + 1;
  }
  return out;
}

bool bool_from(const std::string& key, const std::string& v) {
  if (v == "true" || v == "1") return true;
  if (v == "false" || v == "0") return false;
  bad(key + ": must be true or false");
}

}  // namespace

bool is_mesh_id(std::string_view id) {
  return id.size() == 64 && std::all_of(id.begin(), id.end(), [](char c) {
           return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
         });
}

std::string levels_key(const std::vector<double>& levels) {
  std::string key;
  for (double v : levels) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%s%.17g", key.empty() ? "" : ",", v);
    key += buf;
  }
  return key;
}

SegmentRequest parse_segment_request(const Json& body) {
  require_object(body);
  refuse_unknown(body, {"mesh", "mesh_id", "unit", "levels", "face_ids", "include"},
                 "a segment request");
  SegmentRequest r;
  r.mesh = mesh_ref_from_json(body);
  r.levels = levels_from_json(field(body, "levels"));
  r.geometry = includes_from_json(field(body, "include"), {"geometry"}).count("geometry") > 0;
  const Json& face_ids = field(body, "face_ids");
  if (!face_ids.is_null() && !face_ids.is_boolean()) bad("face_ids: must be true or false");
  r.face_ids = face_ids.is_boolean() && face_ids.get<bool>();
  return r;
}

PlanRequest parse_plan_request(const Json& body) {
  require_object(body);
  refuse_unknown(
      body,
      with_figures({"mesh", "mesh_id", "unit", "levels", "gripper", "obstacles", "object_pose",
                    "max_grasps", "contact_model", "allow_non_force_closure", "include"},
                   true),
      "a plan request");
  PlanRequest r;
  r.mesh = mesh_ref_from_json(body);
  r.levels = levels_from_json(field(body, "levels"));
  r.gripper = parse_gripper(field(body, "gripper"));
  r.max_grasps = max_grasps_from_json(field(body, "max_grasps"));
  r.contact_model = contact_model_from_json(field(body, "contact_model"));
  const Json& allow = field(body, "allow_non_force_closure");
  if (!allow.is_null() && !allow.is_boolean())
    bad("allow_non_force_closure: must be true or false");
  r.allow_non_force_closure = allow.is_boolean() && allow.get<bool>();
  r.scene = parse_scene(field(body, "obstacles"), field(body, "object_pose"));
  r.figures = parse_figures(body);
  r.ranking = parse_ranking(body, r.figures);
  r.pressure = includes_from_json(field(body, "include"), {"pressure"}).count("pressure") > 0;
  return r;
}

ScoreRequest parse_score_request(const Json& body) {
  require_object(body);
  for (const char* f : kRankingFields)
    if (body.contains(f))
      bad(std::string(f) + ": ranks and spaces a plan's grasps; a score has one grasp (send " + f +
          " to /v1/plan)");
  refuse_unknown(body,
                 with_figures({"mesh", "mesh_id", "unit", "levels", "gripper", "obstacles",
                               "object_pose", "contact_model", "grasp", "include"},
                              false),
                 "a score request");
  ScoreRequest r;
  r.mesh = mesh_ref_from_json(body);
  r.levels = levels_from_json(field(body, "levels"));
  r.gripper = parse_gripper(field(body, "gripper"));
  r.contact_model = contact_model_from_json(field(body, "contact_model"));
  r.grasp = parse_grasp(field(body, "grasp"));
  r.scene = parse_scene(field(body, "obstacles"), field(body, "object_pose"));
  r.figures = parse_figures(body);
  r.pressure = includes_from_json(field(body, "include"), {"pressure"}).count("pressure") > 0;
  return r;
}

SegmentRequest segment_request_from_query(std::string bytes, std::optional<MeshFormat> format,
                                          const QueryParams& params) {
  const Query q(params, {"unit", "format", "levels", "face_ids", "include"});
  SegmentRequest r;
  r.mesh = mesh_ref_from_query(std::move(bytes), format, q);
  r.levels = levels_from_query(q);
  r.geometry = includes_from_query(q, {"geometry"}).count("geometry") > 0;
  if (const auto v = q.get("face_ids")) r.face_ids = bool_from("face_ids", *v);
  return r;
}

PlanRequest plan_request_from_query(std::string bytes, std::optional<MeshFormat> format,
                                    const QueryParams& params) {
  std::set<std::string> known = {"unit",       "format",        "levels",
                                 "max_grasps", "contact_model", "allow_non_force_closure",
                                 "include"};
  for (const char* p : kFigureQueryParameters) known.insert(p);
  const Query q(params, known);
  PlanRequest r;
  r.mesh = mesh_ref_from_query(std::move(bytes), format, q);
  r.levels = levels_from_query(q);
  if (const auto v = q.get("max_grasps")) {
    char* end = nullptr;
    const long n = std::strtol(v->c_str(), &end, 10);
    if (v->empty() || *end != '\0' || n < 1 || n > long(kMaxGraspsLimit))
      bad("max_grasps: must be an integer in [1, " + std::to_string(kMaxGraspsLimit) + "]");
    r.max_grasps = size_t(n);
  }
  if (const auto v = q.get("contact_model")) r.contact_model = contact_model_from(*v);
  if (const auto v = q.get("allow_non_force_closure"))
    r.allow_non_force_closure = bool_from("allow_non_force_closure", *v);
  // The figure parameters as the JSON body would give them, read by the same parser.
  Json body = Json::object();
  for (const char* p : {"mass", "density", "center_of_mass"})
    if (const auto v = q.get(p)) body["object"][p] = figure_query_value(p, *v);
  for (const char* p : {"gravity", "support", "rank_by"})
    if (const auto v = q.get(p)) body[p] = figure_query_value(p, *v);
  r.figures = parse_figures(body);
  r.ranking = parse_ranking(body, r.figures);
  r.pressure = includes_from_query(q, {"pressure"}).count("pressure") > 0;
  return r;
}

}  // namespace quadgrasp::api
