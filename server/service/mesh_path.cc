#include "server/service/mesh_path.h"

namespace quadgrasp::server {

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

std::shared_ptr<const ImportedMesh> import_step(const api::MeshPayload& payload, LengthUnit unit,
                                                const ImportOptions& options, const StepRunner& run,
                                                double* ms) {
  const auto start = std::chrono::steady_clock::now();
  std::shared_ptr<const ImportedMesh> imported;
  run([&] {
    imported =
        std::make_shared<const ImportedMesh>(api::import_mesh_payload(payload, unit, options));
  });
  if (ms) *ms = ms_since(start);
  return imported;
}

std::shared_ptr<PreparedMesh> segment_step(std::shared_ptr<const ImportedMesh> imported,
                                           const std::vector<double>& levels,
                                           const Deadline& deadline, const StepRunner& run,
                                           double* ms, std::shared_ptr<const Segmentation> known,
                                           ThreadPool* pool) {
  const auto start = std::chrono::steady_clock::now();
  std::shared_ptr<PreparedMesh> prepared;
  run([&] {
    prepared = prepare_mesh(std::move(imported), levels, deadline, std::move(known), pool);
  });
  if (ms) *ms = ms_since(start);
  return prepared;
}

api::Json timing_json(const PathTiming& timing, const char* step, double step_ms) {
  api::Json j = {{"import", timing.import_ms}, {"segment", timing.segment_ms}};
  if (step) j[step] = step_ms;
  j["total"] = ms_since(timing.start);
  return j;
}

}  // namespace quadgrasp::server
