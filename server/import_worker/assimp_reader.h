// Reading one mesh file with assimp, from memory only.
//
// Meant to run inside the quadgrasp-import worker, never in the server: assimp 5.2
// can abort, segfault or allocate gigabytes on hostile bytes (DESIGN §1.1), and only
// the worker's process limits contain that.
//
// The reader opens nothing but `bytes`: assimp gets an IOSystem that serves that buffer
// under one magic name and answers "does not exist" to every other name, so an OBJ's
// `mtllib /etc/passwd` or a glTF's external buffer reads no file. Only the assimp
// loaders of the named format stay registered, so bytes cannot reach the other
// forty-odd parsers by looking like their formats. Points and lines are dropped;
// polygons are triangulated. No vertex joining and no degenerate removal happen here:
// canonical_mesh() welds by exact position and counts what it drops. Damage assimp
// repairs silently and only logs (a glTF face dropped for an index out of range, an
// OFF index clamped) fails the import.
//
// Not thread-safe: it installs assimp's global logger for the duration of the call.
#pragma once

#include <cstddef>
#include <functional>
#include <string_view>

#include "core/import/mesh_import.h"

namespace quadgrasp {

// Receives consecutive batches of triangles: xyz holds 9 doubles per triangle (the
// three corners, in the file's unit, in the object frame: node transforms applied,
// corners swapped under a mirroring transform so faces stay counter-clockwise).
using TriangleBatchSink = std::function<void(const double* xyz, size_t triangles)>;

// Parses `bytes` as `format`. Calls on_total once with the number of triangles, then
// on_batch until exactly that many have been delivered.
// Throws InputError: malformed (assimp refused the bytes, or they hold no triangle),
// too_large (more than max_triangles). std::bad_alloc from assimp is rethrown as such,
// so the caller can tell an exhausted memory limit from a malformed file.
void read_triangles_with_assimp(std::string_view bytes, MeshFormat format, size_t max_triangles,
                                const std::function<void(size_t total)>& on_total,
                                const TriangleBatchSink& on_batch);

}  // namespace quadgrasp
