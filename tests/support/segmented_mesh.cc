#include "tests/support/segmented_mesh.h"

namespace quadgrasp {

std::unique_ptr<SegmentedMesh> segment_for_planning(Mesh mesh) {
  auto p = std::make_unique<SegmentedMesh>();
  p->mesh = std::move(mesh);
  p->segmentation = segment(p->mesh, SegmentationOptions{});
  p->context = make_planning_context(p->mesh, p->segmentation);
  return p;
}

}  // namespace quadgrasp
