// The one path from a mesh to what planning needs, shared by the service and the
// command line (DESIGN §1, §3): import (api::import_mesh_payload: a file through the
// isolated importer, arrays canonicalised), then segment at the levels and build the
// planning context (prepare_mesh()), and the timing_ms every answer reports.
//
// A step runs through a StepRunner: the service's puts it on the compute queue under
// the request's deadline, the command line's calls it. Each step's time is the wall
// time of its run, a wait for a compute slot included.
// Re-entrant; thread-safe as the runner is.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "api/json_geometry.h"
#include "api/mesh_request.h"
#include "server/service/mesh_cache.h"

namespace quadgrasp::server {

using StepRunner = std::function<void(const std::function<void()>& step)>;

// What a request's import → segment path took, for timing_ms. A step the cache saved
// counts 0.
struct PathTiming {
  std::chrono::steady_clock::time_point start;  // the request's first byte, the command's start
  double import_ms = 0, segment_ms = 0;
};

std::shared_ptr<const ImportedMesh> import_step(const api::MeshPayload& payload, LengthUnit unit,
                                                const ImportOptions& options, const StepRunner& run,
                                                double* ms);

// prepare_mesh() on the runner (`known`: a stored segmentation, `pool`: threads the
// segmentation may borrow, see prepare_mesh()).
std::shared_ptr<PreparedMesh> segment_step(std::shared_ptr<const ImportedMesh> imported,
                                           const std::vector<double>& levels,
                                           const Deadline& deadline, const StepRunner& run,
                                           double* ms,
                                           std::shared_ptr<const Segmentation> known = nullptr,
                                           ThreadPool* pool = nullptr);

// timing_ms {import, segment, [step: step_ms], total (since timing.start)}, milliseconds.
api::Json timing_json(const PathTiming& timing, const char* step = nullptr, double step_ms = 0);

double ms_since(std::chrono::steady_clock::time_point t);

}  // namespace quadgrasp::server
