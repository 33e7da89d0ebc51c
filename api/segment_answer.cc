#include "api/segment_answer.h"

#include "api/json_geometry.h"
#include "api/mesh_geometry_json.h"
#include "api/warnings.h"

namespace quadgrasp::api {

Json cluster_json(const Cluster& c, bool face_ids) {
  Json coefficients = Json::array();
  for (int i = 0; i < 10; ++i) coefficients.push_back(to_json_number(c.coefficients[i]));
  Json j = {
      {"id", c.id},
      {"type", std::string(to_string(c.form.type))},
      {"face_count", c.faces.size()},
      {"rms_error", c.rms_error_m},
      {"area", c.area_m2},
      {"coefficients", coefficients},
      {"center", to_json(c.form.center)},
      {"axes", to_json_rows(c.form.R_CO)},
      {"q", to_json(c.form.q)},
      {"radii", to_json(c.form.radii)},
      {"extent_min", to_json(c.form.extent_min)},
      {"extent_max", to_json(c.form.extent_max)},
  };
  if (face_ids) j["face_ids"] = c.faces;
  return j;
}

Json segment_answer(const ImportedMesh& imported, const Segmentation& segmentation, bool cached,
                    const SegmentAnswerOptions& options, const Json& timing_ms) {
  Json levels = Json::array();
  for (const auto& level : segmentation.levels) {
    Json clusters = Json::array();
    for (const auto& c : level.clusters) clusters.push_back(cluster_json(c, options.face_ids));
    Json adjacency = Json::array();
    for (const auto& b : level.boundaries) adjacency.push_back({b.a, b.b});
    levels.push_back(
        {{"max_error", level.max_error_m}, {"clusters", clusters}, {"adjacency", adjacency}});
  }
  const MeshInfo& info = options.info ? *options.info : imported.info;
  const std::string unit = options.unit.empty() ? info.unit : options.unit;
  Json answer = {
      {"mesh_id", info.mesh_id},
      {"cached", cached},
      {"mesh",
       {{"vertices", imported.mesh.vertices.size()},
        {"faces", imported.mesh.faces.size()},
        {"unit", unit},
        {"bbox_min", to_json(info.bbox_min)},
        {"bbox_max", to_json(info.bbox_max)},
        {"degenerate_faces_dropped", info.degenerate_faces_dropped},
        {"duplicate_faces_dropped", info.duplicate_faces_dropped}}},
      {"levels", levels},
      {"warnings", answer_warnings({.info = &info, .unit = unit})},
      {"timing_ms", timing_ms},
  };
  if (options.geometry) answer["mesh"]["geometry"] = mesh_geometry_json(imported.mesh);
  return answer;
}

}  // namespace quadgrasp::api
