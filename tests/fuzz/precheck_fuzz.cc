// One format's structural pre-check (core/import/prechecks) on arbitrary bytes: it may
// refuse them (InputError) but must never crash, read out of bounds, or throw anything
// else. Built once per format: QUADGRASP_FUZZ_FORMAT is stl, obj, ply, off or glb.
#include <cstdint>
#include <string_view>

#include "core/common/errors.h"
#include "core/import/prechecks/import_prechecks.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace quadgrasp;
  ImportLimits limits;  // small, so that counts near the limits are reachable
  limits.max_faces = limits.max_vertices = 100'000;
  limits.max_input_bytes = 1u << 24;
  AssimpNumberFix fix;
  try {
    precheck_mesh_bytes(std::string_view(reinterpret_cast<const char*>(data), size),
                        MeshFormat::QUADGRASP_FUZZ_FORMAT, limits, &fix);
  } catch (const InputError&) {
  }
  return 0;
}
