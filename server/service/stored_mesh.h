// The form a canonical mesh takes in the shared store, and the checks on reading it.
//
// Layout, little-endian (the machines quadgrasp builds for):
//   "QGMESH2\n"                       8 bytes, the format and its version
//   uint8 n, n bytes                  the unit the mesh was first sent in ("m", "mm", ...)
//   uint64 degenerate_faces_dropped, uint64 duplicate_faces_dropped, uint64 faces_reoriented
//   16 hex digits                     of the SHA-256 of the header so far (its own check)
//   the canonical binary form itself  (mesh_canonical.h: counts, float64 vertices,
//                                      int32 faces), so its SHA-256 is the mesh id
// About 24 B per face for a closed mesh (one vertex per two faces).
//
// Nothing read from the store is trusted (another program may share the Redis, a
// value may be cut short or be left by another version): decode_stored_mesh() returns
// null unless the value parses exactly, its counts are within the limits, every index
// is in range, every coordinate finite, and the canonical form hashes to the id it
// was asked for. The hash is what makes it safe: only the canonical form of a mesh
// hashes to that mesh's id, so a value that passes is the mesh the id names.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "core/common/mesh.h"
#include "core/import/mesh_import.h"

namespace quadgrasp::server {

std::string encode_stored_mesh(const ImportedMesh& mesh);

// The mesh, or null with *why saying what was wrong (for the log).
std::shared_ptr<ImportedMesh> decode_stored_mesh(std::string_view value, const std::string& mesh_id,
                                                 const ImportLimits& limits, std::string* why);

}  // namespace quadgrasp::server
