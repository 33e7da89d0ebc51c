// Canonical form and identity of a mesh.
//
// canonical_mesh() turns raw triangles (from any reader, or from JSON arrays) into
// the Mesh every later stage relies on: coordinates scaled to metres; vertices
// welded by exact position; faces whose corners coincide or whose area is zero
// (to round-off) dropped and counted; unused vertices removed; then vertices sorted
// by position and faces sorted, each rotated to start at its smallest index (the
// orientation is kept). The mesh id is the SHA-256 of that canonical binary form,
// so the same geometry sent as STL, OBJ or PLY, in any vertex or face order, gets
// the same id.
//
// Throws InputError for non-finite coordinates, out-of-range indices, a mesh with no
// face left, or more faces or vertices than the limits allow.
#pragma once

#include <vector>

#include "core/mesh.h"
#include "core/mesh_import.h"

namespace quadgrasp {

ImportedMesh canonical_mesh(const std::vector<Eigen::Vector3d>& vertices_in_unit,
                            const std::vector<Face>& faces, LengthUnit unit,
                            const ImportLimits& limits);

// Hex SHA-256 of the canonical binary form of an already canonical mesh. The form, all
// little-endian: vertex count and face count as uint64, then x y z of every vertex as
// float64 (metres, -0 written as +0), then the three indices of every face as int32.
std::string mesh_hash(const Mesh& mesh);

}  // namespace quadgrasp
