// assimp itself behind the pre-checks, in the fuzzer's own process (issue 15): the bytes
// the server would hand to a quadgrasp-import worker (those that pass the format's
// pre-check) parsed by read_triangles_with_assimp(). Refusals (InputError) and an
// exhausted allocation (std::bad_alloc) are answers; a crash, a sanitizer report or any
// other exception is a finding: the worker contains it in production, and the fix is a
// pre-check that refuses such bytes before any worker sees them.
//   bytes: [format] then the file
#include <cstdint>
#include <new>
#include <string_view>

#include "core/common/errors.h"
#include "core/import/prechecks/import_prechecks.h"
#include "server/import_worker/assimp_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace quadgrasp;
  if (size < 1) return 0;
  const MeshFormat formats[] = {MeshFormat::stl, MeshFormat::obj, MeshFormat::ply, MeshFormat::off,
                                MeshFormat::glb};
  const MeshFormat format = formats[data[0] % 5];
  const std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  ImportLimits limits;
  limits.max_faces = limits.max_vertices = 100'000;
  limits.max_input_bytes = 1u << 24;
  try {
    precheck_mesh_bytes(bytes, format, limits);
    read_triangles_with_assimp(
        bytes, format, limits.max_faces, [](size_t) {}, [](const double*, size_t) {});
  } catch (const InputError&) {
  } catch (const std::bad_alloc&) {
  }
  return 0;
}
