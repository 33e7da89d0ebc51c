// What quadgrasp-render-svg draws, computed by core's own steps: the mesh imported,
// segmented with the drawn level among the default ones, and the best grasp of plan()
// with the default gripper. With a table the object stands on a plane obstacle through
// its lowest point (normal +z), so that grasps from below are rejected as they would be
// in a real scene. clients/ may not use api/ or server/ (scripts/check-layering.sh),
// hence this small copy of their import -> segment -> plan path.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/import/mesh_import.h"
#include "core/planning/planner.h"
#include "core/segmentation/segmentation.h"

namespace quadgrasp::render {

struct RenderScene {
  Mesh mesh;
  Segmentation segmentation;
  size_t level = 0;                      // the drawn level's index in segmentation.levels
  std::vector<int32_t> cluster_of_face;  // at that level
  GripperParams gripper;
  Grasp best;
  std::vector<Eigen::Vector3d> floor_O;  // the table drawn, a rectangle; empty without one
};

// Throws std::runtime_error when the file cannot be read or no grasp is found, and
// whatever import_mesh() throws for a bad file.
RenderScene plan_render_scene(const std::string& mesh_path, const ImportOptions& options,
                              double level_m, bool table);

}  // namespace quadgrasp::render
