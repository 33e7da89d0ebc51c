// A shared-store mesh value (server/service/stored_mesh.h) on arbitrary bytes, as a
// foreign or corrupt Redis entry would hold them: refused (null) or a mesh that hashes
// to its id with every index in range. To get past the hash, the id asked for is the
// SHA-256 of the value's own canonical part (where its header says that starts).
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/common/sha256.h"
#include "core/import/mesh_canonical.h"
#include "server/service/stored_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace quadgrasp;
  const std::string_view value(reinterpret_cast<const char*>(data), size);
  // magic (8), unit length (1), unit, three counts (24), the header's check (16)
  const size_t canonical_at = size > 8 ? 8 + 1 + data[8] + 24 + 16 : size;
  const std::string id =
      sha256_hex(canonical_at < size ? value.substr(canonical_at) : std::string_view());
  ImportLimits limits;
  limits.max_faces = limits.max_vertices = 50'000;
  const auto mesh = server::decode_stored_mesh(value, id, limits, nullptr);
  if (mesh) {
    if (mesh_hash(mesh->mesh) != id) std::abort();
    for (const Face& f : mesh->mesh.faces)
      for (int32_t i : f)
        if (i < 0 || size_t(i) >= mesh->mesh.vertices.size()) std::abort();
  }
  return 0;
}
