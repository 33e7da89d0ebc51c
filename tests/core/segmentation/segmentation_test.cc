// Segmentation of meshes with known answers (made by the project's own generators,
// so these run without ../shared), in their own frame and after a rigid motion.
#include <gtest/gtest.h>
#include <numbers>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <functional>

#include "core/common/thread_pool.h"
#include "core/segmentation/segmentation.h"
#include "core/shapes/mesh_generators.h"
#include "tests/support/test_poses.h"

namespace quadgrasp {
namespace {

// Poses of the object frame O in the frame N the mesh is given in.
const auto poses = testing::identity_and_moved;

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * 180 /
         std::numbers::pi;
}

// A cluster found, expressed back in the object frame O.
struct Found {
  const Cluster* cluster = nullptr;
  double level = 0;
  Eigen::Vector3d center_O;
  Eigen::Vector3d axis_O;  // axes[2]
};

// All clusters of a type, at every level, mapped back to O.
std::vector<Found> clusters_of(const Segmentation& s, QuadricType type,
                               const Eigen::Isometry3d& X_NO) {
  std::vector<Found> out;
  const Eigen::Isometry3d X_ON = X_NO.inverse();
  for (const auto& level : s.levels)
    for (const auto& c : level.clusters)
      if (c.form.type == type)
        out.push_back({&c, level.max_error_m, X_ON * c.form.center,
                       X_ON.linear() * c.form.R_CO.row(2).transpose()});
  return out;
}

Segmentation segment_posed(const Mesh& mesh_O, const Eigen::Isometry3d& X_NO) {
  return segment(transformed(mesh_O, X_NO), SegmentationOptions{});
}

class PosedSegmentation : public ::testing::TestWithParam<int> {
 protected:
  Eigen::Isometry3d X_NO() const { return poses()[GetParam()].second; }
};

TEST_P(PosedSegmentation, SphereIsOneEllipsoidWithItsRadius) {
  const auto s = segment_posed(make_sphere(0.04), X_NO());
  for (const auto& level : s.levels) {
    ASSERT_EQ(level.clusters.size(), 1u);
    const auto& c = level.clusters[0];
    EXPECT_EQ(c.form.type, QuadricType::ellipsoid);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(c.form.radii[i], 0.04, 0.02 * 0.04);
    EXPECT_LT((X_NO().inverse() * c.form.center).norm(), 1e-3);
  }
}

TEST_P(PosedSegmentation, EllipsoidRadiiWithinTwoPercent) {
  const auto s = segment_posed(make_ellipsoid({0.05, 0.03, 0.02}), X_NO());
  const auto found = clusters_of(s, QuadricType::ellipsoid, X_NO());
  ASSERT_EQ(found.size(), s.levels.size());
  for (const auto& f : found) {
    const Eigen::Vector3d r = f.cluster->form.radii;
    EXPECT_NEAR(r[0], 0.05, 0.001);
    EXPECT_NEAR(r[1], 0.03, 0.0006);
    EXPECT_NEAR(r[2], 0.02, 0.0004);
    EXPECT_LT(angle_deg(f.axis_O, Eigen::Vector3d::UnitZ()), 3);  // smallest radius along z
  }
}

TEST_P(PosedSegmentation, CylinderSideIsAnEllipticCylinderAlongZ) {
  const auto s = segment_posed(make_cylinder(0.03, 0.12), X_NO());
  for (const auto& level : s.levels) {
    int cylinders = 0, planes = 0;
    for (const auto& c : level.clusters) {
      if (c.form.type == QuadricType::plane) ++planes;
      if (c.form.type != QuadricType::elliptic_cylinder) continue;
      ++cylinders;
      EXPECT_NEAR(c.form.radii[0], 0.03, 0.0006);
      EXPECT_NEAR(c.form.radii[1], 0.03, 0.0006);
      const Eigen::Vector3d axis_O = X_NO().linear().transpose() * c.form.R_CO.row(2).transpose();
      EXPECT_LT(angle_deg(axis_O, Eigen::Vector3d::UnitZ()), 3);
      EXPECT_NEAR(c.form.extent_max[2] - c.form.extent_min[2], 0.12, 0.002);
    }
    EXPECT_EQ(cylinders, 1);
    EXPECT_EQ(planes, 2);  // the caps
  }
}

TEST_P(PosedSegmentation, HyperboloidWaistFoundOnHourglass) {
  const auto s = segment_posed(make_hourglass(0.02, 0.03, 0.05), X_NO());
  const auto found = clusters_of(s, QuadricType::one_sheet_hyperboloid, X_NO());
  ASSERT_FALSE(found.empty());
  for (const auto& f : found) {
    EXPECT_LT(f.center_O.norm(), 1e-3);
    EXPECT_LT(angle_deg(f.axis_O, Eigen::Vector3d::UnitZ()), 3);
    EXPECT_NEAR(f.cluster->form.radii[0], 0.02, 0.03 * 0.02);
    EXPECT_NEAR(f.cluster->form.radii[1], 0.02, 0.03 * 0.02);
    EXPECT_LT(f.cluster->form.extent_min[2], 0);  // the waist lies inside the cluster
    EXPECT_GT(f.cluster->form.extent_max[2], 0);
  }
}

TEST_P(PosedSegmentation, BoxIsSixPlanesAtEveryLevel) {
  const Eigen::Vector3d size(0.06, 0.04, 0.10);
  const auto s = segment_posed(make_box(size), X_NO());
  for (const auto& level : s.levels) {
    ASSERT_EQ(level.clusters.size(), 6u);
    Eigen::Vector3d seen = Eigen::Vector3d::Zero();
    for (const auto& c : level.clusters) {
      ASSERT_EQ(c.form.type, QuadricType::plane);
      const Eigen::Vector3d n_O = X_NO().linear().transpose() * c.form.R_CO.row(2).transpose();
      const Eigen::Vector3d p_O = X_NO().inverse() * c.form.center;
      int axis;
      n_O.cwiseAbs().maxCoeff(&axis);
      EXPECT_LT(angle_deg(n_O, Eigen::Vector3d::Unit(axis)), 0.1);
      EXPECT_NEAR(std::abs(p_O[axis]), size[axis] / 2, 1e-6);
      seen[axis] += 1;
    }
    EXPECT_EQ(seen, Eigen::Vector3d(2, 2, 2));
    EXPECT_EQ(level.boundaries.size(), 12u);  // each face meets four others
  }
}

// The waist of a bottle: a hyperboloid centred on it at some level.
void expect_waist(const Segmentation& s, const Eigen::Isometry3d& X_NO, WaistTruth truth,
                  double center_tolerance_m, double radius_tolerance) {
  bool found = false;
  for (const auto& f : clusters_of(s, QuadricType::one_sheet_hyperboloid, X_NO)) {
    const auto& form = f.cluster->form;
    const bool waist_inside = form.extent_min[2] < 0 && form.extent_max[2] > 0;
    if (waist_inside && std::abs(f.center_O.z() - truth.z_m) < center_tolerance_m &&
        std::hypot(f.center_O.x(), f.center_O.y()) < 1e-3 &&
        angle_deg(f.axis_O, Eigen::Vector3d::UnitZ()) < 3 &&
        std::abs(form.radii[0] - truth.radius_m) < radius_tolerance * truth.radius_m &&
        std::abs(form.radii[1] - truth.radius_m) < radius_tolerance * truth.radius_m)
      found = true;
  }
  EXPECT_TRUE(found) << "no hyperboloid with its waist at z = " << truth.z_m
                     << " m, r = " << truth.radius_m;
}

TEST_P(PosedSegmentation, PetBottleWaistIsAHyperboloid) {
  expect_waist(segment_posed(make_pet_bottle(), X_NO()), X_NO(), pet_bottle_waist(), 0.005, 0.10);
}

TEST_P(PosedSegmentation, TokkuriNeckIsAHyperboloid) {
  // The neck is nearly straight from 130 to 153 mm; its narrowest point, 150 mm, is
  // where the lip starts to flare, so the fitted waist sits inside the neck below it.
  expect_waist(segment_posed(make_tokkuri(), X_NO()), X_NO(), tokkuri_neck(), 0.010, 0.10);
}

// Two spheres as two ellipsoids with their radii and centres, at the finest level and
// at all but the coarsest (at 8 mm a dumbbell is fairly one fat cylinder).
void expect_spheres(const Segmentation& s, const Eigen::Isometry3d& X_NO,
                    const std::vector<std::pair<double, double>>& radius_and_z) {
  for (const auto& [r, z] : radius_and_z) {
    int levels_with_it = 0;
    bool at_finest = false;
    for (const auto& f : clusters_of(s, QuadricType::ellipsoid, X_NO)) {
      const auto& radii = f.cluster->form.radii;
      if ((f.center_O - Eigen::Vector3d(0, 0, z)).norm() < 0.03 * r &&
          (radii.array() - r).abs().maxCoeff() < 0.03 * r) {
        ++levels_with_it;
        at_finest |= f.level == s.levels.front().max_error_m;
      }
    }
    EXPECT_TRUE(at_finest) << "sphere r = " << r << " at z = " << z;
    EXPECT_GE(levels_with_it, int(s.levels.size()) - 1) << "sphere r = " << r << " at z = " << z;
  }
}

TEST_P(PosedSegmentation, DumbbellSpheresWithinThreePercent) {
  expect_spheres(segment_posed(make_dumbbell(0.03, 0.045, 0.012), X_NO()), X_NO(),
                 {{0.03, 0.045}, {0.03, -0.045}});
}

TEST_P(PosedSegmentation, SnowmanSpheresWithinThreePercent) {
  expect_spheres(segment_posed(make_snowman(0.035, 0.026, 0.05), X_NO()), X_NO(),
                 {{0.035, 0.0}, {0.026, 0.05}});
}

INSTANTIATE_TEST_SUITE_P(Poses, PosedSegmentation, ::testing::Values(0, 1),
                         [](const auto& info) { return poses()[info.param].first; });

TEST(Segmentation, LevelsArePrefixesOfOneMergeOrder) {
  const Mesh mesh = make_pet_bottle(0.5);
  SegmentationOptions options;
  options.levels_m = {0.0005, 0.001, 0.002, 0.004, 0.008};
  const auto s = segment(mesh, options);
  ASSERT_EQ(s.levels.size(), 5u);
  for (size_t i = 1; i < s.levels.size(); ++i) {
    EXPECT_LE(s.levels[i].clusters.size(), s.levels[i - 1].clusters.size());
    // Every finer cluster lies inside one coarser cluster.
    std::vector<int32_t> coarse_of_face(mesh.faces.size());
    for (const auto& c : s.levels[i].clusters)
      for (int32_t f : c.faces) coarse_of_face[f] = c.id;
    for (const auto& c : s.levels[i - 1].clusters)
      for (int32_t f : c.faces) EXPECT_EQ(coarse_of_face[f], coarse_of_face[c.faces[0]]);
  }
  // Every face in exactly one cluster, at every level.
  for (const auto& level : s.levels) {
    size_t faces = 0;
    for (const auto& c : level.clusters) faces += c.faces.size();
    EXPECT_EQ(faces, mesh.faces.size());
  }
}

// The same bits (NaN radii included, which == would call different).
template <class M>
bool same_bits(const Eigen::MatrixBase<M>& a, const Eigen::MatrixBase<M>& b) {
  const typename M::PlainObject x = a, y = b;
  return std::memcmp(x.data(), y.data(), sizeof(double) * size_t(x.size())) == 0;
}

// With a pool the levels are cut in parallel (and part of the tree is built on it):
// every level the same, bit for bit, as on one thread.
TEST(Segmentation, ThePoolCutsTheSameLevelsBitForBit) {
  const Mesh mesh = make_pet_bottle(0.5);
  SegmentationOptions options;
  options.levels_m = {0.0005, 0.001, 0.002, 0.004, 0.008};
  ThreadPool pool(2);
  const Segmentation alone = segment(mesh, options);
  const Segmentation pooled = run_in_pool(pool, [&] { return segment(mesh, options, {}, &pool); });
  ASSERT_EQ(pooled.levels.size(), alone.levels.size());
  EXPECT_EQ(pooled.merges, alone.merges);
  EXPECT_EQ(pooled.fits, alone.fits);
  for (size_t k = 0; k < alone.levels.size(); ++k) {
    const SegmentationLevel &a = alone.levels[k], &p = pooled.levels[k];
    EXPECT_EQ(p.max_error_m, a.max_error_m);
    ASSERT_EQ(p.clusters.size(), a.clusters.size()) << "level " << k;
    ASSERT_GT(a.clusters.size(), 1u);
    for (size_t i = 0; i < a.clusters.size(); ++i) {
      const Cluster &x = a.clusters[i], &y = p.clusters[i];
      EXPECT_EQ(y.id, x.id);
      EXPECT_EQ(y.faces, x.faces) << "level " << k << " cluster " << i;
      EXPECT_EQ(y.vertices, x.vertices);
      EXPECT_TRUE(same_bits(y.coefficients, x.coefficients));
      EXPECT_EQ(std::memcmp(&y.rms_error_m, &x.rms_error_m, sizeof(double)), 0);
      EXPECT_EQ(std::memcmp(&y.area_m2, &x.area_m2, sizeof(double)), 0);
      EXPECT_EQ(y.form.type, x.form.type);
      for (auto [u, v] : {std::pair{&y.form.center, &x.form.center},
                          {&y.form.q, &x.form.q},
                          {&y.form.radii, &x.form.radii},
                          {&y.form.extent_min, &x.form.extent_min},
                          {&y.form.extent_max, &x.form.extent_max}})
        EXPECT_TRUE(same_bits(*u, *v)) << "level " << k << " cluster " << i;
      EXPECT_TRUE(same_bits(y.form.R_CO, x.form.R_CO));
    }
    ASSERT_EQ(p.boundaries.size(), a.boundaries.size());
    for (size_t b = 0; b < a.boundaries.size(); ++b) {
      EXPECT_EQ(p.boundaries[b].a, a.boundaries[b].a);
      EXPECT_EQ(p.boundaries[b].b, a.boundaries[b].b);
      EXPECT_EQ(p.boundaries[b].vertices, a.boundaries[b].vertices);
    }
  }
}

TEST(Segmentation, BoundaryVerticesAreSharedByBothClusters) {
  const Mesh mesh = make_dumbbell(0.03, 0.045, 0.012);
  const auto s = segment(mesh, SegmentationOptions{});
  const auto& level = s.levels[0];
  ASSERT_FALSE(level.boundaries.empty());
  for (const auto& b : level.boundaries) {
    ASSERT_LT(b.a, b.b);
    const auto& va = level.clusters[b.a].vertices;
    const auto& vb = level.clusters[b.b].vertices;
    for (int32_t v : b.vertices) {
      EXPECT_TRUE(std::binary_search(va.begin(), va.end(), v));
      EXPECT_TRUE(std::binary_search(vb.begin(), vb.end(), v));
    }
  }
}

TEST(Segmentation, CoefficientsArePositiveOutsideAndPlaneNormalsPointOut) {
  const auto s = segment(make_cylinder(0.03, 0.12), SegmentationOptions{});
  for (const auto& c : s.levels[0].clusters) {
    if (c.form.type == QuadricType::plane) {
      const Eigen::Vector3d n = c.form.R_CO.row(2).transpose();
      EXPECT_GT(n.dot(c.form.center), 0.05);  // the caps' normals point away from the middle
      EXPECT_NEAR(c.form.R_CO.determinant(), 1.0, 1e-9);
    } else {
      EXPECT_GT(evaluate(c.coefficients, {0.05, 0, 0}), 0);
      EXPECT_LT(evaluate(c.coefficients, {0.0, 0, 0.01}), 0);
    }
  }
}

TEST(Segmentation, RejectsThresholdsThatAreNotPositive) {
  SegmentationOptions options;
  options.levels_m = {0.001, -1};
  EXPECT_THROW(segment(make_sphere(0.04, 0.2), options), std::exception);
  options.levels_m = {};
  EXPECT_THROW(segment(make_sphere(0.04, 0.2), options), std::exception);
}

TEST(Segmentation, StopsAtAnExpiredDeadline) {
  EXPECT_THROW(segment(make_sphere(0.04), SegmentationOptions{}, Deadline(Deadline::Clock::now())),
               DeadlineExceeded);
}

}  // namespace
}  // namespace quadgrasp
