#include "clients/render_scene.h"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/common/thread_pool.h"

namespace quadgrasp::render {
namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::stringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// The default levels plus the drawn one, and that one's index among them.
SegmentationOptions options_with_level(double level_m, size_t& level) {
  SegmentationOptions options;
  auto& levels = options.levels_m;
  if (std::find(levels.begin(), levels.end(), level_m) == levels.end()) {
    levels.push_back(level_m);
    std::sort(levels.begin(), levels.end());
  }
  level = size_t(std::find(levels.begin(), levels.end(), level_m) - levels.begin());
  return options;
}

// A plane through the mesh's lowest point for the planner, and the floor drawn: the
// footprint, grown by half its size on each side.
void stand_on_table(const Mesh& mesh, PlanOptions& plan_options,
                    std::vector<Eigen::Vector3d>& floor_O) {
  using Eigen::Vector3d;
  Vector3d lo_O = mesh.vertices.at(0), hi_O = lo_O;
  for (const Vector3d& p : mesh.vertices) lo_O = lo_O.cwiseMin(p), hi_O = hi_O.cwiseMax(p);
  plan_options.scene.obstacles.push_back(
      ObstaclePlane{Vector3d(0, 0, lo_O.z()), Vector3d::UnitZ()});
  const Vector3d c = (lo_O + hi_O) / 2, half = (hi_O - lo_O).cwiseMax(0.02);
  const int corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  for (const auto& k : corners)
    floor_O.push_back(Vector3d(c.x() + k[0] * half.x(), c.y() + k[1] * half.y(), lo_O.z()));
}

}  // namespace

RenderScene plan_render_scene(const std::string& mesh_path, const ImportOptions& options,
                              double level_m, bool table) {
  RenderScene scene;
  scene.mesh = import_mesh(read_file(mesh_path), options).mesh;
  scene.segmentation = segment(scene.mesh, options_with_level(level_m, scene.level));
  const PlanningContext context = make_planning_context(scene.mesh, scene.segmentation);
  scene.cluster_of_face = context.cluster_of_face.at(scene.level);

  PlanOptions plan_options;
  if (table) stand_on_table(scene.mesh, plan_options, scene.floor_O);
  ThreadPool pool(2);
  PlanResult result = run_in_pool(pool, [&] { return plan(context, plan_options, &pool); });
  if (result.grasps.empty()) throw std::runtime_error("the planner found no grasp on " + mesh_path);
  scene.best = std::move(result.grasps.front());
  scene.gripper = plan_options.gripper;
  return scene;
}

}  // namespace quadgrasp::render
