// The canonical mesh's geometry in an answer (issue 13: the segment answer's
// "include": ["geometry"]), so that any client can draw the clusters: their face_ids
// index `triangles`, the welded, sorted mesh the server plans on, not the uploaded file.
//
//   {encoding: "base64-le", origin[3] (m),
//    positions: base64 of float32 x, y, z per vertex, metres, relative to origin,
//    triangles: base64 of uint32 v0, v1, v2 per face (counter-clockwise seen from
//               outside), vertex_count, triangle_count}
//
// Little-endian on any host. origin is the bounding box's centre (in float64), so that
// float32 keeps ~0.1 µm on a 1 m object wherever it stands (a mesh 1 km from its
// frame's origin keeps the same precision as one at it). About 18 bytes a face before
// base64 (12 per triangle, 12 per vertex and about half a vertex a face), 24 after: the
// 100k-face bottle's answer is 2.4 MB, a 250k-face mesh's about 6 MB.
#pragma once

#include "api/json_geometry.h"
#include "core/common/mesh.h"

namespace quadgrasp::api {

Json mesh_geometry_json(const Mesh& mesh);

}  // namespace quadgrasp::api
