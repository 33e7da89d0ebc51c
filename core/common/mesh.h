// The indexed triangle mesh every stage of quadgrasp works on.
//
// Plain data: vertices in metres in the object frame O, faces as counter-clockwise
// (outward) vertex index triples: canonical_mesh() turns every closed component so
// that its signed volume is positive, whatever winding the file used
// (mesh_canonical.h says what happens to open components). A Mesh that came out of import_mesh() or
// canonical_mesh() is welded (no two vertices share a position), has no degenerate
// face, every index is in range and every coordinate is finite.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace quadgrasp {

using Face = std::array<int32_t, 3>;

struct Mesh {
  std::vector<Eigen::Vector3d> vertices;  // p_OV, metres
  std::vector<Face> faces;
};

// What the importer says about a mesh besides its geometry.
struct MeshInfo {
  std::string mesh_id;     // hex SHA-256 of the canonical binary form
  std::string unit = "m";  // the unit the input was written in (vertices are metres)
  size_t degenerate_faces_dropped = 0;
  // Faces on the corners of another, dropped: written twice the same way round, or
  // both ways round when that is at least half the mesh (a double-sided export; one of
  // each pair kept, then oriented with the rest). mesh_canonical.cc: drop_repeated_faces().
  size_t duplicate_faces_dropped = 0;
  // Faces whose winding was reversed so that every closed component faces outward
  // (positive signed volume, neighbours agreeing); open components keep the winding
  // they came with, unless the file's closed components were inside out for most of
  // their area, when they are reversed with them (mesh_canonical.h).
  size_t faces_reoriented = 0;
  Eigen::Vector3d bbox_min = Eigen::Vector3d::Zero();  // metres
  Eigen::Vector3d bbox_max = Eigen::Vector3d::Zero();
};

struct ImportedMesh {
  Mesh mesh;
  MeshInfo info;
};

}  // namespace quadgrasp
