// A shared-store segmentation value (server/service/stored_segmentation.h) on arbitrary
// bytes, for a fixed 12-triangle box (tests/fuzz/make_seeds.py's, as a server imports its
// binary STL: float32 corners, 1 cm): refused, or a segmentation that partitions the
// box's faces at every level. The input is sealed with its own SHA-256 first, so that
// the fuzzer reaches the structural checks behind the digest.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "api/service_request.h"
#include "core/common/sha256.h"
#include "core/import/mesh_canonical.h"
#include "server/service/stored_segmentation.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace quadgrasp;
  static const ImportedMesh box = [] {
    const float cm = 0.01f;
    std::vector<Eigen::Vector3d> v;
    for (int i = 0; i < 8; ++i)
      v.emplace_back(i == 1 || i == 2 || i == 5 || i == 6 ? cm : 0.0f,
                     i == 2 || i == 3 || i == 6 || i == 7 ? cm : 0.0f, i >= 4 ? cm : 0.0f);
    const std::vector<Face> f = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                                 {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
    return canonical_mesh(v, f, LengthUnit::m, {});
  }();
  std::string value(reinterpret_cast<const char*>(data), size);
  const Sha256::Digest digest = sha256(value);
  value.append(reinterpret_cast<const char*>(digest.data()), digest.size());
  const std::vector<double> levels = {0.001, 0.004};
  const auto s =
      server::decode_stored_segmentation(value, box, api::levels_key(levels), levels, nullptr);
  if (s) {
    for (const SegmentationLevel& level : s->levels) {
      size_t faces = 0;
      for (const Cluster& c : level.clusters) faces += c.faces.size();
      if (faces != box.mesh.faces.size()) std::abort();
    }
  }
  return 0;
}
