// The acceptance checks of segmentation and planning on ../shared/meshes (analytic
// meshes with truth.json, real scans). Skipped when ../shared is absent: the same
// properties are pinned on generated meshes by segmentation_test and planner_test.
#include <gtest/gtest.h>
#include <numbers>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "core/import/mesh_import.h"
#include "core/planning/planner.h"
#include "core/segmentation/segmentation.h"
#include "tests/support/test_meshes.h"

namespace quadgrasp {
namespace {

ImportedMesh load(const std::string& path, LengthUnit unit = LengthUnit::m) {
  ImportOptions options;
  options.format = *mesh_format_from_filename(path);
  options.unit = unit;
  return import_mesh(testing::read_file(path), options);
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * 180 /
         std::numbers::pi;
}

// A hyperboloid at some level with its waist at z (within dz) and radius r (within dr).
bool has_waist(const Segmentation& s, double z, double r, double dz, double dr) {
  for (const auto& level : s.levels)
    for (const auto& c : level.clusters) {
      const auto& f = c.form;
      if (f.type != QuadricType::one_sheet_hyperboloid ||
          !(f.extent_min[2] < 0 && f.extent_max[2] > 0))
        continue;
      if (std::abs(f.center.z() - z) < dz && std::hypot(f.center.x(), f.center.y()) < 1e-3 &&
          angle_deg(f.R_CO.row(2).transpose(), Eigen::Vector3d::UnitZ()) < 3 &&
          std::abs(f.radii[0] - r) < dr * r && std::abs(f.radii[1] - r) < dr * r)
        return true;
    }
  return false;
}

TEST(SharedMeshes, AnalyticMeshesSegmentAsTheirTruthSays) {
  const auto shared = testing::shared_dir();
  if (!shared) GTEST_SKIP() << "../shared is absent";
  const std::string dir = *shared + "/meshes/analytic/";
  const auto truth = nlohmann::json::parse(testing::read_file(dir + "truth.json"));
  for (const char* ext : {".stl", ".obj", ".ply"}) {
    const auto seg = [&](const char* name) {
      return segment(load(dir + name + ext).mesh, SegmentationOptions{});
    };
    {
      const auto s = seg("hourglass");
      EXPECT_TRUE(has_waist(s, 0.0, truth["hourglass"]["waist_radius"], 0.001, 0.03)) << ext;
    }
    {
      const auto s = seg("pet_bottle");
      EXPECT_TRUE(has_waist(s, truth["pet_bottle"]["waist_z"], truth["pet_bottle"]["waist_radius"],
                            0.005, 0.10))
          << ext;
    }
    {
      const auto s = seg("tokkuri");
      EXPECT_TRUE(
          has_waist(s, truth["tokkuri"]["neck_z"], truth["tokkuri"]["neck_radius"], 0.010, 0.10))
          << ext;
    }
    {
      const auto s = seg("box");
      for (const auto& level : s.levels) {
        ASSERT_EQ(level.clusters.size(), 6u) << ext;
        for (const auto& c : level.clusters) EXPECT_EQ(c.form.type, QuadricType::plane) << ext;
      }
    }
    {
      const auto s = seg("cylinder");
      bool found = false;
      for (const auto& c : s.levels[0].clusters)
        if (c.form.type == QuadricType::elliptic_cylinder &&
            std::abs(c.form.radii[0] - 0.03) < 0.0006 &&
            angle_deg(c.form.R_CO.row(2).transpose(), Eigen::Vector3d::UnitZ()) < 3)
          found = true;
      EXPECT_TRUE(found) << ext;
    }
    // The dumbbell's and the snowman's spheres at the finest level.
    for (const auto& [name, spheres] :
         std::vector<std::pair<const char*, std::vector<std::pair<double, double>>>>{
             {"dumbbell", {{0.03, 0.045}, {0.03, -0.045}}},
             {"snowman", {{0.035, 0.0}, {0.026, 0.05}}}}) {
      const auto s = seg(name);
      for (const auto& [r, z] : spheres) {
        bool found = false;
        for (const auto& c : s.levels[0].clusters)
          if (c.form.type == QuadricType::ellipsoid &&
              (c.form.center - Eigen::Vector3d(0, 0, z)).norm() < 0.03 * r &&
              (c.form.radii.array() - r).abs().maxCoeff() < 0.03 * r)
            found = true;
        EXPECT_TRUE(found) << name << ext << " sphere r = " << r;
      }
    }
    for (const char* name : {"sphere", "ellipsoid"}) {
      const auto s = seg(name);
      const Eigen::Vector3d radii = std::string(name) == "sphere"
                                        ? Eigen::Vector3d::Constant(0.04)
                                        : Eigen::Vector3d(0.05, 0.03, 0.02);
      ASSERT_EQ(s.levels[0].clusters[0].form.type, QuadricType::ellipsoid) << name << ext;
      for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(s.levels[0].clusters[0].form.radii[i], radii[i], 0.02 * radii[i]) << name;
    }
  }
}

TEST(SharedMeshes, MillimetreFileReadWithUnitMmGivesTheSameAnswer) {
  const auto shared = testing::shared_dir();
  if (!shared) GTEST_SKIP() << "../shared is absent";
  // Rewrite the shared bottle in millimetres (scaled vertices, same faces) as OBJ text.
  const ImportedMesh m = load(*shared + "/meshes/analytic/pet_bottle.stl");
  std::string obj;
  char line[128];
  for (const auto& v : m.mesh.vertices) {
    std::snprintf(line, sizeof line, "v %.9g %.9g %.9g\n", 1000 * v.x(), 1000 * v.y(),
                  1000 * v.z());
    obj += line;
  }
  for (const auto& f : m.mesh.faces) {
    std::snprintf(line, sizeof line, "f %d %d %d\n", f[0] + 1, f[1] + 1, f[2] + 1);
    obj += line;
  }
  ImportOptions options;
  options.format = MeshFormat::obj;
  options.unit = LengthUnit::mm;
  const ImportedMesh mm = import_mesh(obj, options);
  EXPECT_TRUE(has_waist(segment(mm.mesh, SegmentationOptions{}), 0.085, 0.028, 0.005, 0.10));
}

// The real scans of ../shared/meshes/real, imported and segmented once for the tests
// below (empty without ../shared).
struct RealScan {
  std::string path;
  Mesh mesh;
  Segmentation segmentation;
  PlanningContext context;
};
const std::vector<std::unique_ptr<RealScan>>& real_scans() {
  static const auto scans = [] {
    std::vector<std::unique_ptr<RealScan>> out;
    const auto shared = testing::shared_dir();
    if (!shared) return out;
    std::vector<std::string> paths;
    for (const auto& entry : std::filesystem::directory_iterator(*shared + "/meshes/real"))
      if (mesh_format_from_filename(entry.path().string())) paths.push_back(entry.path().string());
    std::sort(paths.begin(), paths.end());
    for (const std::string& path : paths) {
      auto scan = std::make_unique<RealScan>();
      scan->path = path;
      const auto start = std::chrono::steady_clock::now();
      scan->mesh = load(path).mesh;
      scan->segmentation = segment(scan->mesh, SegmentationOptions{});
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::printf("%s: import and segment %.2f s\n", path.c_str(), seconds);  // timing: tests/bench
      scan->context = make_planning_context(scan->mesh, scan->segmentation);
      out.push_back(std::move(scan));
    }
    return out;
  }();
  return scans;
}

TEST(SharedMeshes, EveryRealMeshSegmentsAndPlans) {
  const auto shared = testing::shared_dir();
  if (!shared) GTEST_SKIP() << "../shared is absent";
  int with_grasps = 0, meshes = 0;
  for (const auto& scan : real_scans()) {
    ++meshes;
    EXPECT_FALSE(scan->segmentation.levels.empty()) << scan->path;
    const PlanResult r = plan(scan->context, PlanOptions{});
    with_grasps += !r.grasps.empty();
  }
  if (meshes == 0) GTEST_SKIP() << *shared << "/meshes/real holds no mesh";
  EXPECT_GE(2 * with_grasps, meshes) << "most real meshes should get grasps";
  std::printf("%d of %d real meshes get grasps\n", with_grasps, meshes);
}

// Issue 11 item 6: the quadric model ranks candidates, but every returned pad's e_n is
// the mesh contact model's at the returned pose, here evaluated again independently of
// the plan (evaluate_grasp on the mesh model, no target: what the pads touch there).
TEST(SharedMeshes, EveryReturnedPadOfTheTopFiveOnRealScansIsTheMeshModelsWithinFivePercent) {
  if (real_scans().empty()) GTEST_SKIP() << "../shared/meshes/real is absent or empty";
  const GripperParams gripper;
  int pads = 0, within_5 = 0;
  for (const auto& scan : real_scans()) {
    PlanOptions options;
    options.max_grasps = 5;
    const PlanResult r = plan(scan->context, options);
    GraspSurfaces mesh_model;
    mesh_model.mesh = &scan->mesh;
    mesh_model.mesh_surface = &scan->context.mesh_surface;
    mesh_model.model = ContactModelKind::mesh;
    for (const Grasp& g : r.grasps) {
      const GraspEvaluation e = evaluate_grasp(g.X_OG, mesh_model, gripper);
      ASSERT_EQ(e.reject, RejectReason::none) << scan->path << " rank " << g.rank;
      for (int i = 0; i < 2; ++i) {
        const double reference = e.contacts[i].e_n, reported = g.contacts[i].e_n;
        ++pads;
        const bool close = std::abs(reported - reference) <= 0.05 * reference;
        within_5 += close;
        EXPECT_TRUE(close) << scan->path << " rank " << g.rank << " pad " << i << ": e_n "
                           << 1e3 * reported << " mm, the mesh model " << 1e3 * reference << " mm";
      }
    }
  }
  std::printf("e_n against the mesh model: %d of %d pads within 5 %%\n", within_5, pads);
}

}  // namespace
}  // namespace quadgrasp
