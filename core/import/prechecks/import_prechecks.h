// Structural checks of a mesh file, run in the calling process before any worker.
//
// They refuse, with a precise one-line InputError, what assimp 5.2 is known to handle
// badly (DESIGN §1.1): header counts the bytes cannot hold (the 309-byte OFF that
// allocates 8.8 GB), truncated files (assimp returns a partial mesh for ASCII STL and
// OBJ, aborts on ASCII PLY, reads out-of-range indices from binary PLY), indices out
// of range (assimp's OFF loader clamps them silently), and counts over the limits.
//
// Cost: one pass over the bytes, no allocation proportional to them. They are
// deliberately stricter than assimp where assimp would silently misread (a comment
// line between OFF vertices, an OFF face of more than 9 corners, an OBJ face whose
// corners mix `v` and `v/vt` forms). Passing promises nothing: the worker, under its
// limits, is the real defence, and canonical_mesh() validates what comes back.
//
// Per format:
//   STL   binary: exactly 84 + 50 n bytes, 1 <= n <= max_faces. ASCII (starts with
//         "solid", not of the binary size): complete facets, numeric vertices,
//         ends with endsolid.
//   PLY   header parsed; counts against the byte length and the limits; the body
//         walked (binary: list sizes; ASCII: one instance per line, token counts and
//         number syntax); face indices in range.
//   OFF   header counts against the byte length and the limits; one vertex / face per
//         line as assimp reads them; indices in range.
//   OBJ   every v/vt/vn/f/l/p line well formed, indices in range (negative ones
//         relative), counts against the limits; a last line cut short is refused.
//   GLB   12-byte header magic and length equal to the byte length, chunks that tile
//         the file, the first one JSON.
#pragma once

#include <string_view>

#include "core/import/assimp_number_fix.h"
#include "core/import/mesh_import.h"

namespace quadgrasp {

// Throws InputError (malformed or too_large) if `bytes` cannot be a sound file of
// `format` within `limits`. For text formats, records each vertex's numbers in *fix
// (if given) on the way.
void precheck_mesh_bytes(std::string_view bytes, MeshFormat format, const ImportLimits& limits,
                         AssimpNumberFix* fix = nullptr);

// The per-format checks (import_prechecks_*.cc).
void precheck_stl(std::string_view bytes, const ImportLimits& limits, AssimpNumberFix* fix);
void precheck_ply(std::string_view bytes, const ImportLimits& limits, AssimpNumberFix* fix);
void precheck_off(std::string_view bytes, const ImportLimits& limits, AssimpNumberFix* fix);
void precheck_obj(std::string_view bytes, const ImportLimits& limits, AssimpNumberFix* fix);
void precheck_glb(std::string_view bytes, const ImportLimits& limits);

}  // namespace quadgrasp
