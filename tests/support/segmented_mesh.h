// A mesh with its segmentation (default levels) and planning context, kept together:
// the context points into the other two, so the bundle lives on the heap and is never
// copied. For tests and benchmarks that plan or score on a mesh of their own.
#pragma once

#include <memory>

#include "core/planning/planner.h"

namespace quadgrasp {

struct SegmentedMesh {
  Mesh mesh;
  Segmentation segmentation;
  PlanningContext context;
};

std::unique_ptr<SegmentedMesh> segment_for_planning(Mesh mesh);

}  // namespace quadgrasp
