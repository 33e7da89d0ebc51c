// Canonical form and identity of a mesh.
//
// canonical_mesh() turns raw triangles (from any reader, or from JSON arrays) into
// the Mesh every later stage relies on: coordinates scaled to metres; vertices
// welded by exact position; faces whose corners coincide or whose area is zero
// (to round-off) dropped and counted; faces on the corners of another dropped and
// counted (a face written twice; a double-sided export's reversed copies, one of each
// pair kept); unused vertices removed; faces oriented
// outward (below); then vertices sorted by position and faces sorted, each rotated to
// start at its smallest index (a rotation keeps the orientation). The mesh id is the
// SHA-256 of that canonical binary form, so the same geometry sent as STL, OBJ or
// PLY, in any vertex or face order, wound either way round, gets the same id.
//
// Orientation. A component is a set of faces joined by manifold edges (edges of
// exactly two faces); it is closed when all its edges are manifold. Within a closed
// component the faces are made to agree with their neighbours (each shared edge run
// once each way, found by walking edge neighbours), and the component as a whole is
// turned so that its signed volume is positive: its faces point out. Each closed
// component is judged alone (a closed shell nested inside another, a cavity, is also
// turned to face away from its own inside). Components without an inside of their own
// (open, with a non-manifold edge, non-orientable, or closed with no volume) keep the
// winding their faces came with, face by face, except that when the closed
// components had to be turned for more than half of their area (the whole file was
// written inside out) these are reversed too: a mesh and its face-reversed copy then
// always get the same canonical form. MeshInfo::faces_reoriented counts the faces
// reversed. Cost: one sort of the 3f half-edges and a linear walk (measured in
// mesh_canonical.cc).
//
// Text coordinates are expected as the nearest float32 to each decimal (the value a
// binary format stores: see assimp_number_fix.h); the id is defined on the exact
// float64 values, not on a quantized form, so one float32 geometry has one id.
//
// Throws InputError for non-finite coordinates, out-of-range indices, a mesh with no
// face left, or more faces or vertices than the limits allow.
#pragma once

#include <vector>

#include "core/common/mesh.h"
#include "core/import/mesh_import.h"

namespace quadgrasp {

ImportedMesh canonical_mesh(const std::vector<Eigen::Vector3d>& vertices_in_unit,
                            const std::vector<Face>& faces, LengthUnit unit,
                            const ImportLimits& limits);

// Hex SHA-256 of the canonical binary form of an already canonical mesh. The form, all
// little-endian: vertex count and face count as uint64, then x y z of every vertex as
// float64 (metres, -0 written as +0), then the three indices of every face as int32.
std::string mesh_hash(const Mesh& mesh);

}  // namespace quadgrasp
