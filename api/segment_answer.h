// The segment answer of DESIGN §3, shared by `quadgrasp segment` and POST /v1/segment.
//
//   mesh_id, cached,
//   mesh {vertices, faces, unit, bbox_min, bbox_max, degenerate_faces_dropped,
//         duplicate_faces_dropped,
//         geometry (on request: api/mesh_geometry_json.h)},
//   levels[] {max_error, clusters[] {id, type, face_count, rms_error, coefficients[10],
//             center[3], axes[3][3] (rows), q[3], radii[3] (null where q ≈ 0),
//             extent_min[3], extent_max[3], area, face_ids[] (on request)},
//             adjacency[][2]},
//   warnings[] (api/warnings.h: the object's size against its unit, faces reoriented),
//   timing_ms {import, segment, total}
// Lengths in metres, areas in m², coefficients over p = [x², y², z², xy, yz, zx, x, y, z, 1]
// in the object frame, unit norm.
#pragma once

#include "api/json_geometry.h"

#include "core/common/mesh.h"
#include "core/segmentation/segmentation.h"

namespace quadgrasp::api {

struct SegmentAnswerOptions {
  bool face_ids = false;
  bool geometry = false;
  // The unit this request read the mesh in (a cached mesh remembers the unit it was
  // first sent in); empty: MeshInfo::unit.
  std::string unit = {};
  // This request's file's facts (a cached mesh may have come from another file of it:
  // its reoriented and dropped faces); null: the mesh's own MeshInfo.
  const MeshInfo* info = nullptr;
};

Json segment_answer(const ImportedMesh& mesh, const Segmentation& segmentation, bool cached,
                    const SegmentAnswerOptions& options, const Json& timing_ms);

Json cluster_json(const Cluster& cluster, bool face_ids);

}  // namespace quadgrasp::api
