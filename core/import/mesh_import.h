// Import: untrusted bytes -> welded, validated, float64 triangle mesh in metres.
//
// Formats: binary and ASCII STL, OBJ, PLY, OFF, GLB, read by assimp from memory.
// The bytes are parsed in a separate worker process (bin/quadgrasp-import, one process
// per file, started for it or ahead of it by an ImportWorkerPool) under memory, CPU
// and wall-clock limits, because assimp 5.2 can abort(), segfault or
// allocate gigabytes on hostile input (DESIGN §1.1). The worker reads nothing but its
// standard input: an OBJ naming `mtllib /etc/passwd` or a glTF naming an external
// buffer gets no file. Cheap structural pre-checks (declared counts against the byte
// length, truncated ASCII) run first in the calling process, so most bad files are
// refused with a precise message before any worker starts.
//
// Every failure caused by the input throws InputError with one readable line.
// Thread-safe: import_mesh() may run concurrently from any number of threads.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "core/common/mesh.h"

namespace quadgrasp {

class ImportWorkerPool;  // import_worker_pool.h

enum class MeshFormat { stl, obj, ply, off, glb };
enum class LengthUnit { m, cm, mm, in };

// Parse "stl", "obj", "ply", "off", "glb" (also "gltf"-binary as "glb"), case-insensitive.
std::optional<MeshFormat> parse_mesh_format(std::string_view name);
// The format named by a file name's ending ("bottle.STL" -> stl), if any.
std::optional<MeshFormat> mesh_format_from_filename(std::string_view filename);
std::string_view to_string(MeshFormat format);

std::optional<LengthUnit> parse_length_unit(std::string_view name);
std::string_view to_string(LengthUnit unit);
double metres_per_unit(LengthUnit unit);

struct ImportLimits {
  size_t max_faces = 2'000'000;
  size_t max_vertices = 2'000'000;
  size_t max_input_bytes = 512u << 20;
  size_t worker_memory_bytes = size_t{1} << 30;  // address-space limit of the worker
  double worker_seconds = 10.0;                  // wall clock (and CPU) limit
};

struct ImportOptions {
  MeshFormat format = MeshFormat::stl;
  LengthUnit unit = LengthUnit::m;
  ImportLimits limits;
  // Path of the quadgrasp-import worker. Empty: $QUADGRASP_IMPORT_WORKER, else the
  // quadgrasp-import beside the running executable.
  std::string worker_path;
  // Workers started ahead (not owned; it must outlive the imports). Null, or a pool with
  // other limits: each import starts its own worker, as the command line does.
  ImportWorkerPool* worker_pool = nullptr;
  // The in-process structural checks (import_prechecks.h). Only tests and fuzzers turn
  // them off, to put the worker's own defences under fire.
  bool prechecks = true;
};

// What one import_mesh() call did: for tests, logs and metrics. Filled as far as the
// call got, also when it throws.
struct ImportStats {
  double precheck_seconds = 0;
  bool worker_started = false;
  bool worker_pooled = false;  // the worker came from the ImportWorkerPool, started ahead
  double worker_seconds = 0;   // spawn (pooled: hand-over) to reaped, wall clock
  // The worker's peak resident memory. Exact (its VmHWM since exec) when it replied;
  // when it died, wait4()'s ru_maxrss, which after posix_spawn also counts the
  // caller's own peak, so only an upper bound.
  size_t worker_peak_rss_bytes = 0;
  bool worker_peak_rss_exact = false;
  double canonical_seconds = 0;
};

// Import a mesh file held in memory.
ImportedMesh import_mesh(std::string_view bytes, const ImportOptions& options);
// The same, reporting what it did in *stats (may be null).
ImportedMesh import_mesh(std::string_view bytes, const ImportOptions& options, ImportStats* stats);

}  // namespace quadgrasp
