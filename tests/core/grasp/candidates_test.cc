// Grasp candidates (core/candidates.h, DESIGN §1.4) on segmentations with a known
// answer: each cluster is built by hand from a generated mesh (its faces, vertices and
// area are the mesh's; its canonical form is the exact one of the shape), so the
// expected poses follow from the table and nothing else. Every case runs in the
// shape's own frame and after a rigid motion.
//
// The gripper is symmetric under a half turn about its approach (the fingers swap), so
// of the table's 24 (or 8) poses per source half are mirror images of the other half:
// generate_candidates keeps one of each pair and counts the other as a duplicate.
#include <gtest/gtest.h>
#include <numbers>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <set>
#include <vector>

#include "core/grasp/candidates.h"
#include "core/segmentation/segmentation.h"
#include "core/shapes/mesh_generators.h"
#include "tests/support/test_poses.h"

namespace quadgrasp {
namespace {

// The shape's frame L in O: the identity and a generic motion.
const auto poses = testing::identity_and_moved;

class Candidates : public ::testing::TestWithParam<int> {
 protected:
  Eigen::Isometry3d X_OL() const { return poses()[GetParam()].second; }
};
INSTANTIATE_TEST_SUITE_P(Poses, Candidates, ::testing::Values(0, 1),
                         [](const auto& info) { return poses()[info.param].first; });

Eigen::Vector3d face_normal(const Mesh& m, int32_t f) {
  const auto& F = m.faces[f];
  return (m.vertices[F[1]] - m.vertices[F[0]])
      .cross(m.vertices[F[2]] - m.vertices[F[0]])
      .normalized();
}

// A cluster of the faces of mesh_L (a shape in its local frame L) that `keep` selects,
// placed in O by X_OL, with the exact canonical form `form_L` (centre and axes in L).
Cluster cluster_of(const Mesh& mesh_L, const Eigen::Isometry3d& X_OL,
                   const std::function<bool(int32_t)>& keep, CanonicalForm form_L, int32_t id) {
  Cluster c;
  c.id = id;
  std::set<int32_t> vertices;
  for (int32_t f = 0; f < int32_t(mesh_L.faces.size()); ++f) {
    if (!keep(f)) continue;
    c.faces.push_back(f);
    const auto& F = mesh_L.faces[f];
    for (int k = 0; k < 3; ++k) vertices.insert(F[k]);
    c.area_m2 += 0.5 * (mesh_L.vertices[F[1]] - mesh_L.vertices[F[0]])
                           .cross(mesh_L.vertices[F[2]] - mesh_L.vertices[F[0]])
                           .norm();
  }
  c.vertices.assign(vertices.begin(), vertices.end());
  CanonicalForm& form = c.form;
  form = form_L;
  form.center = X_OL * form_L.center;
  form.R_CO = form_L.R_CO * X_OL.linear().transpose();  // rows: axes in O
  form.extent_min.setConstant(1e300);
  form.extent_max.setConstant(-1e300);
  for (int32_t v : c.vertices) {
    const Eigen::Vector3d u = form.to_canonical(X_OL * mesh_L.vertices[v]);
    form.extent_min = form.extent_min.cwiseMin(u);
    form.extent_max = form.extent_max.cwiseMax(u);
  }
  return c;
}

Segmentation one_level(std::vector<Cluster> clusters) {
  Segmentation s;
  s.levels.push_back({0.001, std::move(clusters), {}});
  return s;
}

CanonicalForm form_of(QuadricType type, const Eigen::Vector3d& q) {
  CanonicalForm f;
  f.type = type;
  f.q = q;
  for (int i = 0; i < 3; ++i)
    f.radii[i] = q[i] > 0 ? 1 / std::sqrt(q[i]) : std::numeric_limits<double>::quiet_NaN();
  return f;
}

// The poses the table promises: at each TCP, approach along ± each of `approach_axes`,
// closing along ± each other axis of `closing_axes` (not the approach's own).
std::vector<Eigen::Isometry3d> expected_poses(const std::vector<Eigen::Vector3d>& tcps,
                                              const std::vector<Eigen::Vector3d>& approach_axes,
                                              const std::vector<Eigen::Vector3d>& closing_axes) {
  std::vector<Eigen::Isometry3d> out;
  for (const auto& p : tcps)
    for (const auto& a : approach_axes)
      for (const auto& c : closing_axes) {
        if (std::abs(a.dot(c)) > 0.5) continue;
        for (double sa : {1.0, -1.0})
          for (double sc : {1.0, -1.0}) out.push_back(grasp_pose(p, sa * a, sc * c));
      }
  return out;
}

// Each candidate is a proper rigid pose; together they are the expected poses up to
// mirror images, each exactly once.
void expect_poses_match(const CandidateSet& set, const std::vector<Eigen::Isometry3d>& expected,
                        GraspSourceType type) {
  ASSERT_EQ(set.candidates.size() + set.duplicates, expected.size())
      << "generated before the mirror images went";
  ASSERT_EQ(set.candidates.size(), expected.size() / 2) << "one of each mirror pair";
  for (const GraspCandidate& c : set.candidates) {
    EXPECT_EQ(c.source.type, type);
    const Eigen::Matrix3d R = c.X_OG.linear();
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  }
  for (size_t i = 0; i < set.candidates.size(); ++i)
    for (size_t j = i + 1; j < set.candidates.size(); ++j)
      EXPECT_FALSE(same_grasp_pose(set.candidates[i].X_OG, set.candidates[j].X_OG))
          << "candidates " << i << " and " << j << " repeat each other";
  for (const Eigen::Isometry3d& X : expected) {
    int matches = 0;
    for (const GraspCandidate& c : set.candidates) {
      if (!same_grasp_pose(c.X_OG, X)) continue;
      ++matches;
      // Exact, not merely within same_grasp_pose's 1 mm and 5°.
      EXPECT_LT((c.X_OG.translation() - X.translation()).norm(), 1e-6);
      EXPECT_NEAR(c.X_OG.linear().col(2).dot(X.linear().col(2)), 1.0, 1e-9);  // z = approach
      EXPECT_NEAR(std::abs(c.X_OG.linear().col(0).dot(X.linear().col(0))), 1.0,
                  1e-9);  // x = closing
    }
    EXPECT_EQ(matches, 1) << "expected pose at " << X.translation().transpose() << " approach "
                          << X.linear().col(2).transpose() << " closing "
                          << X.linear().col(0).transpose();
  }
}

Eigen::Vector3d col(const Eigen::Isometry3d& X, int i) {
  return X.linear().col(i);
}

TEST_P(Candidates, EllipsoidGives24PosesAtItsCentreAlongItsAxes) {
  const Eigen::Isometry3d X = X_OL();
  const Eigen::Vector3d radii(0.05, 0.035, 0.025);
  const Mesh mesh_L = make_ellipsoid(radii);
  const Cluster c = cluster_of(
      mesh_L, X, [](int32_t) { return true; },
      form_of(QuadricType::ellipsoid, radii.cwiseInverse().cwiseAbs2()), 0);
  const CandidateSet set =
      generate_candidates(transformed(mesh_L, X), one_level({c}), GripperParams{});
  expect_poses_match(set,
                     expected_poses({X.translation()}, {col(X, 0), col(X, 1), col(X, 2)},
                                    {col(X, 0), col(X, 1), col(X, 2)}),
                     GraspSourceType::ellipsoid);
  for (const GraspCandidate& g : set.candidates) {
    EXPECT_EQ(g.source.level, 0);
    EXPECT_EQ(g.source.clusters, std::vector<int32_t>{0});
    EXPECT_FALSE(g.source.ccp);
  }
}

TEST_P(Candidates, EllipticCylinderGives24PosesAtTheMiddleAndAQuarterLengthEachWay) {
  const Eigen::Isometry3d X = X_OL();
  const double r1 = 0.03, r2 = 0.021, length = 0.12;
  Mesh mesh_L = make_cylinder(r1, length);
  for (auto& v : mesh_L.vertices) v.y() *= r2 / r1;  // elliptic: radii r1 along x, r2 along y
  const Cluster side = cluster_of(
      mesh_L, X, [&](int32_t f) { return std::abs(face_normal(mesh_L, f).z()) < 0.5; },
      form_of(QuadricType::elliptic_cylinder, {1 / (r1 * r1), 1 / (r2 * r2), 0}), 0);
  ASSERT_NEAR(side.form.extent_max[2] - side.form.extent_min[2], length, 1e-9);
  const CandidateSet set =
      generate_candidates(transformed(mesh_L, X), one_level({side}), GripperParams{});
  const Eigen::Vector3d axis = col(X, 2), middle = X.translation();
  expect_poses_match(
      set,
      expected_poses({middle, middle + length / 4 * axis, middle - length / 4 * axis},
                     {col(X, 0), col(X, 1)}, {col(X, 0), col(X, 1)}),
      GraspSourceType::elliptic_cylinder);
  for (const GraspCandidate& g : set.candidates)
    EXPECT_NEAR(g.X_OG.linear().col(2).dot(axis), 0, 1e-12)
        << "an approach along the cylinder's axis";
}

// A quadric given in L by its symmetric 4 × 4 matrix (pᵀQ_L p = 0, p = [x, y, z, 1]),
// in O through X_OL, as the fit's coefficients [x², y², z², xy, yz, zx, x, y, z, 1] of
// f_O(p) = f_L(X_OL⁻¹ p).
QuadricCoefficients coefficients_in_O(const Eigen::Matrix4d& Q_L, const Eigen::Isometry3d& X_OL) {
  const Eigen::Matrix4d T = X_OL.inverse().matrix();
  const Eigen::Matrix4d Q = T.transpose() * Q_L * T;
  QuadricCoefficients f;
  f << Q(0, 0), Q(1, 1), Q(2, 2), 2 * Q(0, 1), 2 * Q(1, 2), 2 * Q(0, 2), 2 * Q(0, 3), 2 * Q(1, 3),
      2 * Q(2, 3), Q(3, 3);
  return f;
}

// x²/a² + y²/b² − (z − z_apex)²/h² = 0 in L: a cone with semi-axes a and b at h from its
// apex.
QuadricCoefficients cone_coefficients(double a, double b, double h, double z_apex,
                                      const Eigen::Isometry3d& X_OL) {
  Eigen::Matrix4d Q_L = Eigen::Matrix4d::Zero();
  Q_L(0, 0) = 1 / (a * a), Q_L(1, 1) = 1 / (b * b), Q_L(2, 2) = -1 / (h * h);
  Q_L(2, 3) = Q_L(3, 2) = z_apex / (h * h), Q_L(3, 3) = -z_apex * z_apex / (h * h);
  return coefficients_in_O(Q_L, X_OL);
}

// A bottle cap, 30 × 24 mm across and 15 mm tall, shorter than the 22 mm pad is wide:
// besides the side poses, approached along its axis at the middle, closing across it.
TEST_P(Candidates, AShortCylinderIsAlsoApproachedAlongItsAxis) {
  const Eigen::Isometry3d X = X_OL();
  const double r1 = 0.015, r2 = 0.012, length = 0.015;
  Mesh mesh_L = make_cylinder(r1, length);
  for (auto& v : mesh_L.vertices) v.y() *= r2 / r1;
  const Cluster side = cluster_of(
      mesh_L, X, [&](int32_t f) { return std::abs(face_normal(mesh_L, f).z()) < 0.5; },
      form_of(QuadricType::elliptic_cylinder, {1 / (r1 * r1), 1 / (r2 * r2), 0}), 0);
  const CandidateSet set =
      generate_candidates(transformed(mesh_L, X), one_level({side}), GripperParams{});
  const Eigen::Vector3d axis = col(X, 2), middle = X.translation();
  auto expected = expected_poses({middle, middle + length / 4 * axis, middle - length / 4 * axis},
                                 {col(X, 0), col(X, 1)}, {col(X, 0), col(X, 1)});
  for (const auto& p : expected_poses({middle}, {axis}, {col(X, 0), col(X, 1)}))
    expected.push_back(p);
  expect_poses_match(set, expected, GraspSourceType::elliptic_cylinder);
}

// A paper towel tube: the walls' outer (22 mm) and inner (20 mm) sides are coaxial
// cylinders, so their poses coincide. They are two surfaces, not one surface at two
// levels: each keeps its 12 (the inner ones are rejected later, off target; before,
// the outer ones were dropped as the inner ones' repeats and the tube got no grasp).
TEST_P(Candidates, CoaxialCylindersAreTwoSurfacesNotRepeats) {
  const Eigen::Isometry3d X = X_OL();
  const double length = 0.25;
  const Mesh outer = make_cylinder(0.022, length);
  Mesh tube = outer;
  const Mesh inner = make_cylinder(0.02, length);
  const int32_t offset = int32_t(tube.vertices.size());
  tube.vertices.insert(tube.vertices.end(), inner.vertices.begin(), inner.vertices.end());
  for (const auto& F : inner.faces)
    tube.faces.push_back({F[0] + offset, F[2] + offset, F[1] + offset});
  const int32_t outer_faces = int32_t(outer.faces.size());
  auto side = [&](int32_t f) { return std::abs(face_normal(tube, f).z()) < 0.5; };
  const auto form = [](double r) {
    return form_of(QuadricType::elliptic_cylinder, {1 / (r * r), 1 / (r * r), 0});
  };
  // The inner wall first, as the segmentation found them (ids are the clusters' indices).
  const Cluster wall_in = cluster_of(
      tube, X, [&](int32_t f) { return f >= outer_faces && side(f); }, form(0.02), 0);
  const Cluster wall_out = cluster_of(
      tube, X, [&](int32_t f) { return f < outer_faces && side(f); }, form(0.022), 1);
  const CandidateSet set =
      generate_candidates(transformed(tube, X), one_level({wall_in, wall_out}), GripperParams{});
  ASSERT_EQ(set.candidates.size(), 24u);
  EXPECT_EQ(set.duplicates, 24u) << "the mirror images only";
  int on_outer = 0;
  for (const GraspCandidate& c : set.candidates)
    on_outer += c.source.clusters == std::vector<int32_t>{1};
  EXPECT_EQ(on_outer, 12);
}

TEST_P(Candidates, HyperboloidWithItsWaistInsideGives8PosesAtTheWaistCentre) {
  const Eigen::Isometry3d X = X_OL();
  const double a = 0.02, c = 0.03, half_height = 0.05;
  const Mesh mesh_L = make_hourglass(a, c, half_height);
  const Cluster side = cluster_of(
      mesh_L, X, [&](int32_t f) { return std::abs(face_normal(mesh_L, f).z()) < 0.9; },
      form_of(QuadricType::one_sheet_hyperboloid, {1 / (a * a), 1 / (a * a), -1 / (c * c)}), 0);
  ASSERT_LT(side.form.extent_min[2], 0);
  ASSERT_GT(side.form.extent_max[2], 0);
  const CandidateSet set =
      generate_candidates(transformed(mesh_L, X), one_level({side}), GripperParams{});
  expect_poses_match(
      set, expected_poses({X.translation()}, {col(X, 0), col(X, 1)}, {col(X, 0), col(X, 1)}),
      GraspSourceType::one_sheet_hyperboloid);
}

TEST_P(Candidates, AHyperboloidWithItsWaistOutsideTheClusterIsATaperNotAWaist) {
  // Only the flaring part above z = 15 mm of an elliptic hourglass: the narrowest
  // section inside the cluster is its lower boundary, not a waist, so no waist pose;
  // it is a tapered side (a cup's cone fitted with noise), held across its axis.
  const Eigen::Isometry3d X = X_OL();
  const double a = 0.02, b = 0.016, c = 0.03, half_height = 0.05;
  Mesh mesh_L = make_hourglass(a, c, half_height);
  for (auto& v : mesh_L.vertices) v.y() *= b / a;
  auto above = [&](int32_t f) {
    if (std::abs(face_normal(mesh_L, f).z()) >= 0.9) return false;
    for (int k = 0; k < 3; ++k)
      if (mesh_L.vertices[mesh_L.faces[f][k]].z() < 0.015) return false;
    return true;
  };
  Cluster upper = cluster_of(
      mesh_L, X, above,
      form_of(QuadricType::one_sheet_hyperboloid, {1 / (a * a), 1 / (b * b), -1 / (c * c)}), 0);
  Eigen::Matrix4d Q_L = Eigen::Matrix4d::Zero();
  Q_L.diagonal() << 1 / (a * a), 1 / (b * b), -1 / (c * c), -1;
  upper.coefficients = coefficients_in_O(Q_L, X);
  ASSERT_GT(upper.form.extent_min[2], 0.01);
  ASSERT_GT(upper.area_m2, 10 * 0.022 * 0.022) << "big enough to hold a pad";
  const CandidateSet set =
      generate_candidates(transformed(mesh_L, X), one_level({upper}), GripperParams{});
  const double lo = upper.form.extent_min[2], hi = upper.form.extent_max[2];
  const Eigen::Vector3d axis = col(X, 2), middle = X * Eigen::Vector3d(0, 0, (lo + hi) / 2);
  expect_poses_match(
      set,
      expected_poses({middle, middle + (hi - lo) / 4 * axis, middle - (hi - lo) / 4 * axis},
                     {col(X, 0), col(X, 1)}, {col(X, 0), col(X, 1)}),
      GraspSourceType::tapered);
}

// A cup's side: a frustum from radius 27 mm (x) × 22 mm (y) at z = 0 to 40 × 32.6 mm at
// z = 90 mm, the apex below it at z = −186.9 mm. Segmentation calls an exact cone
// "other" (DESIGN §1.3); the planner grasps it like a cylinder, on its axis.
TEST_P(Candidates, ATaperedClusterGives24PosesOnItsAxisAtTheMiddleAndAQuarterLengthEachWay) {
  const Eigen::Isometry3d X = X_OL();
  const double r0 = 0.027, r1 = 0.04, height = 0.09, squash = 0.815;
  const double z_apex = -r0 * height / (r1 - r0);
  Mesh mesh_L =
      make_revolution({[&](double z) { return r0 + (r1 - r0) * z / height; }, 0, height}, 30, 96);
  for (auto& v : mesh_L.vertices) v.y() *= squash;
  Cluster side = cluster_of(
      mesh_L, X, [&](int32_t f) { return std::abs(face_normal(mesh_L, f).z()) < 0.9; },
      form_of(QuadricType::other, Eigen::Vector3d::Zero()), 0);
  side.coefficients = cone_coefficients(r0, squash * r0, -z_apex, z_apex, X);
  const CandidateSet set =
      generate_candidates(transformed(mesh_L, X), one_level({side}), GripperParams{});
  const Eigen::Vector3d axis = col(X, 2), middle = X * Eigen::Vector3d(0, 0, height / 2);
  expect_poses_match(
      set,
      expected_poses({middle, middle + height / 4 * axis, middle - height / 4 * axis},
                     {col(X, 0), col(X, 1)}, {col(X, 0), col(X, 1)}),
      GraspSourceType::tapered);
  // The larger radius (x) is the first approach, as a cylinder's.
  ASSERT_FALSE(set.candidates.empty());
  EXPECT_NEAR(std::abs(set.candidates[0].X_OG.linear().col(2).dot(col(X, 0))), 1, 1e-9);
}

// Both nappes of a cone in one cluster (its apex inside): a point, not a side to hold.
TEST_P(Candidates, ATaperedClusterAcrossItsApexGivesNone) {
  const Eigen::Isometry3d X = X_OL();
  const double slope = 0.4, half_height = 0.05;
  const Mesh mesh_L = make_revolution(
      {[&](double z) { return 0.001 + slope * std::abs(z); }, -half_height, half_height, {0.0}}, 40,
      96);
  Cluster side = cluster_of(
      mesh_L, X, [&](int32_t f) { return std::abs(face_normal(mesh_L, f).z()) < 0.9; },
      form_of(QuadricType::other, Eigen::Vector3d::Zero()), 0);
  side.coefficients = cone_coefficients(slope, slope, 1.0, 0.0, X);
  ASSERT_GT(side.area_m2, 10 * 0.022 * 0.022);
  const CandidateSet set =
      generate_candidates(transformed(mesh_L, X), one_level({side}), GripperParams{});
  EXPECT_EQ(set.candidates.size(), 0u);
  EXPECT_EQ(set.duplicates, 0u);
}

// The six faces of a box as planar clusters, outward normals, in the box's frame.
std::vector<Cluster> box_faces(const Mesh& box_L, const Eigen::Isometry3d& X_OL) {
  std::vector<Cluster> out;
  for (int axis = 0; axis < 3; ++axis)
    for (double sign : {1.0, -1.0}) {
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      n[axis] = sign;
      const Eigen::Vector3d u = n.unitOrthogonal(), v = n.cross(u);
      auto on_face = [&](int32_t f) { return face_normal(box_L, f).dot(n) > 0.99; };
      Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
      int count = 0;
      for (int32_t f = 0; f < int32_t(box_L.faces.size()); ++f)
        if (on_face(f))
          for (int k = 0; k < 3; ++k) centroid += box_L.vertices[box_L.faces[f][k]], ++count;
      CanonicalForm form = form_of(QuadricType::plane, Eigen::Vector3d::Zero());
      form.center = centroid / count;
      form.R_CO.row(0) = u.transpose(), form.R_CO.row(1) = v.transpose(),
      form.R_CO.row(2) = n.transpose();
      out.push_back(cluster_of(box_L, X_OL, on_face, form, int32_t(out.size())));
    }
  return out;
}

// The plane pairs of a box in frame X whose x and y sides fit the stroke, at its
// centre: across x (approach along y or z), then across y (along x or z).
std::vector<Eigen::Isometry3d> x_and_y_pair_poses(const Eigen::Isometry3d& X) {
  auto out = expected_poses({X.translation()}, {col(X, 1), col(X, 2)}, {col(X, 0)});
  for (const auto& p : expected_poses({X.translation()}, {col(X, 0), col(X, 2)}, {col(X, 1)}))
    out.push_back(p);
  return out;
}

TEST_P(Candidates, BoxGivesPlanePairsAcrossTheFacesThatFitTheStroke) {
  // 60 × 40 × 100 mm against an 85 mm stroke: the x and y pairs, not the z pair.
  const Eigen::Isometry3d X = X_OL();
  const Mesh box_L = make_box({0.06, 0.04, 0.10});
  const CandidateSet set =
      generate_candidates(transformed(box_L, X), one_level(box_faces(box_L, X)), GripperParams{});
  expect_poses_match(set, x_and_y_pair_poses(X), GraspSourceType::plane_pair);
  for (const GraspCandidate& g : set.candidates) {
    EXPECT_NEAR(g.X_OG.linear().col(0).dot(col(X, 2)), 0, 1e-9)
        << "closing across the 100 mm faces";
    ASSERT_EQ(g.source.clusters.size(), 2u);
  }
}

// A cereal box, 190 × 70 × 280 mm: only its broad sides (±y) fit the 85 mm stroke, and
// from their centre the fingers (60 mm, the pads 38 mm long) cannot reach the middle of
// a 190 or 280 mm side even backed off by a pad length (they reach 79 mm). So besides
// the centre's poses there are poses at each edge of the overlap, the TCP
// finger_length − pad_length/2 − clearance = 36 mm in from it, approach inwards.
TEST_P(Candidates, ABroadBoxIsAlsoHeldAtTheEdgesOfItsBroadSides) {
  const Eigen::Isometry3d X = X_OL();
  const Mesh box_L = make_box({0.19, 0.07, 0.28});
  const GripperParams g;
  const CandidateSet set =
      generate_candidates(transformed(box_L, X), one_level(box_faces(box_L, X)), g);
  const double depth = g.finger_length - g.pad_length / 2 - g.clearance;
  auto expected = expected_poses({X.translation()}, {col(X, 0), col(X, 2)}, {col(X, 1)});
  for (const auto& [axis, half] : {std::pair{0, 0.095}, std::pair{2, 0.14}})
    for (double sa : {1.0, -1.0}) {
      const Eigen::Vector3d approach = sa * col(X, axis);
      const Eigen::Vector3d p = X.translation() - (half - depth) * approach;
      for (double sc : {1.0, -1.0}) expected.push_back(grasp_pose(p, approach, sc * col(X, 1)));
    }
  expect_poses_match(set, expected, GraspSourceType::plane_pair);
}

// An 8 × 8 × 200 mm rod, narrower than the 22 mm pad: each pair of long sides faces
// over 8 mm, more than the quarter pad width (5.5 mm) a contact needs, so both pairs
// are pinched; the 8 mm ends cannot carry a pad. A 5 mm rod gives none.
TEST_P(Candidates, ASquareRodNarrowerThanThePadIsPinchedAcrossBothPairs) {
  const Eigen::Isometry3d X = X_OL();
  const Mesh rod_L = make_box({0.008, 0.008, 0.2});
  const CandidateSet set =
      generate_candidates(transformed(rod_L, X), one_level(box_faces(rod_L, X)), GripperParams{});
  expect_poses_match(set, x_and_y_pair_poses(X), GraspSourceType::plane_pair);
  const Mesh thin_L = make_box({0.005, 0.005, 0.2});
  EXPECT_EQ(
      generate_candidates(transformed(thin_L, X), one_level(box_faces(thin_L, X)), GripperParams{})
          .candidates.size(),
      0u);
}

// A square face's form axes are any two in its plane (its vertices spread alike every
// way), and a fit often gives the diagonals: the poses still approach along its sides,
// as for the same cube with axes along them. A 50 mm cube with its faces' form axes
// turned by 45°: three pairs, each approached along the other two axes.
TEST_P(Candidates, ASquareFaceIsApproachedAlongItsSidesNotItsDiagonals) {
  const Eigen::Isometry3d X = X_OL();
  const Mesh cube_L = make_box({0.05, 0.05, 0.05});
  std::vector<Cluster> faces = box_faces(cube_L, X);
  for (Cluster& c : faces) {
    const Eigen::Vector3d u = c.form.R_CO.row(0), v = c.form.R_CO.row(1);
    c.form.R_CO.row(0) = (u + v).normalized().transpose();
    c.form.R_CO.row(1) = (v - u).normalized().transpose();
  }
  const CandidateSet set = generate_candidates(transformed(cube_L, X), one_level(faces), {});
  const std::vector<Eigen::Vector3d> axes = {col(X, 0), col(X, 1), col(X, 2)};
  expect_poses_match(set, expected_poses({X.translation()}, axes, axes),
                     GraspSourceType::plane_pair);
}

// Many boxes in a row, some 20 mm apart (closer than the stroke), some half a metre:
// each gives its own two pairs and no pair spans two boxes (their facing sides' normals
// point at each other: the gap between boxes is not an object). The plane pairs are
// looked for among nearby planes only: this checks that nothing near is missed.
TEST_P(Candidates, ARowOfBoxesGivesEachBoxsPairsAndNoneAcrossBoxes) {
  const Mesh box_L = make_box({0.06, 0.04, 0.10});
  constexpr int kBoxes = 40;
  Mesh mesh;
  std::vector<Cluster> clusters;
  double x = 0;
  for (int b = 0; b < kBoxes; ++b) {
    Eigen::Isometry3d X = X_OL();
    X.translation() += x * col(X_OL(), 0);
    x += 0.06 + (b % 3 == 2 ? 0.5 : 0.02);
    const int32_t v0 = int32_t(mesh.vertices.size()), f0 = int32_t(mesh.faces.size());
    for (const Eigen::Vector3d& p : box_L.vertices) mesh.vertices.push_back(X * p);
    for (const Face& f : box_L.faces) mesh.faces.push_back({f[0] + v0, f[1] + v0, f[2] + v0});
    for (Cluster c : box_faces(box_L, X)) {
      c.id = int32_t(clusters.size());
      for (int32_t& v : c.vertices) v += v0;
      for (int32_t& f : c.faces) f += f0;
      clusters.push_back(std::move(c));
    }
  }
  const CandidateSet set = generate_candidates(mesh, one_level(clusters), GripperParams{});
  EXPECT_EQ(set.candidates.size() + set.duplicates, size_t(kBoxes) * 16);
  EXPECT_EQ(set.candidates.size(), size_t(kBoxes) * 8);
  for (const GraspCandidate& g : set.candidates) {
    ASSERT_EQ(g.source.clusters.size(), 2u);
    EXPECT_EQ(g.source.clusters[0] / 6, g.source.clusters[1] / 6) << "both sides of one box";
  }
}

// Two 200 mm plates 50 mm apart facing away from each other, offset in-plane so that
// only a 20 mm square of them overlaps: their centres are 259 mm apart, far more than
// the stroke, and they still make a pair (the search's bound is on the plates' sizes,
// not on the stroke alone).
TEST_P(Candidates, FarApartCentresOfOverlappingPlatesStillPair) {
  const Eigen::Isometry3d X = X_OL();
  Mesh plates_L;
  const double h = 0.1, dz = 0.05, off = 0.18;
  plates_L.vertices = {{-h, -h, 0},
                       {h, -h, 0},
                       {h, h, 0},
                       {-h, h, 0},
                       {off - h, off - h, dz},
                       {off + h, off - h, dz},
                       {off + h, off + h, dz},
                       {off - h, off + h, dz}};
  plates_L.faces = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}};  // −z below, +z above
  auto plane = [](const Eigen::Vector3d& center, const Eigen::Vector3d& n) {
    CanonicalForm form = form_of(QuadricType::plane, Eigen::Vector3d::Zero());
    form.center = center;
    const Eigen::Vector3d u = n.unitOrthogonal(), v = n.cross(u);
    form.R_CO.row(0) = u.transpose(), form.R_CO.row(1) = v.transpose();
    form.R_CO.row(2) = n.transpose();
    return form;
  };
  std::vector<Cluster> clusters = {
      cluster_of(
          plates_L, X, [](int32_t f) { return f < 2; },
          plane(Eigen::Vector3d::Zero(), -Eigen::Vector3d::UnitZ()), 0),
      cluster_of(
          plates_L, X, [](int32_t f) { return f >= 2; },
          plane(Eigen::Vector3d(off, off, dz), Eigen::Vector3d::UnitZ()), 1)};
  ASSERT_GT((clusters[0].form.center - clusters[1].form.center).norm(), 0.25);
  const CandidateSet set =
      generate_candidates(transformed(plates_L, X), one_level(clusters), GripperParams{});
  EXPECT_EQ(set.candidates.size() + set.duplicates, 8u);
  for (const GraspCandidate& g : set.candidates)
    EXPECT_NEAR((g.X_OG.translation() - X * Eigen::Vector3d(0.09, 0.09, dz / 2)).norm(), 0, 1e-9)
        << "the middle of the overlap";
}

TEST(Candidates, ThePairSearchStopsAtTheDeadline) {
  const Mesh box = make_box({0.06, 0.04, 0.10});
  const Deadline passed(Deadline::Clock::now() - std::chrono::seconds(1));
  EXPECT_THROW(generate_candidates(box, one_level(box_faces(box, Eigen::Isometry3d::Identity())),
                                   GripperParams{}, passed),
               DeadlineExceeded);
}

TEST(Candidates, SegmentedBoxGivesTheSamePlanePairsOnceAcrossItsLevels) {
  const Mesh box = make_box({0.06, 0.04, 0.10});
  const Segmentation s = segment(box, SegmentationOptions{});
  ASSERT_EQ(s.levels.size(), 4u);
  size_t generated = 0;
  for (const auto& level : s.levels) {
    ASSERT_EQ(level.clusters.size(), 6u);
    generated += 16;  // two facing pairs × 8 poses per level
  }
  const CandidateSet set = generate_candidates(box, s, GripperParams{});
  auto expected = expected_poses({Eigen::Vector3d::Zero()},
                                 {Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()},
                                 {Eigen::Vector3d::UnitX()});
  for (const auto& p : expected_poses({Eigen::Vector3d::Zero()},
                                      {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ()},
                                      {Eigen::Vector3d::UnitY()}))
    expected.push_back(p);
  EXPECT_EQ(set.candidates.size() + set.duplicates, generated);
  ASSERT_EQ(set.candidates.size(), expected.size() / 2);
  for (const GraspCandidate& g : set.candidates)
    EXPECT_EQ(g.source.level, 0) << "the finest level's is kept";
  for (const auto& X : expected) {
    int matches = 0;
    for (const GraspCandidate& g : set.candidates) matches += same_grasp_pose(g.X_OG, X);
    EXPECT_EQ(matches, 1);
  }
}

TEST(GraspPose, ZIsTheApproachXTheClosingAxisAndTheFrameIsARotation) {
  const Eigen::Vector3d p(0.01, -0.02, 0.3);
  // Neither unit nor orthogonal: the closing axis loses its component along the approach.
  const Eigen::Isometry3d X = grasp_pose(p, {0, 0, -2}, {3, 0, 1});
  EXPECT_LT((X.translation() - p).norm(), 1e-15);
  EXPECT_LT((X.linear().col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-15);
  EXPECT_LT((X.linear().col(0) - Eigen::Vector3d(1, 0, 0)).norm(), 1e-15);
  EXPECT_LT((X.linear().col(1) - Eigen::Vector3d(0, -1, 0)).norm(), 1e-15) << "y = z × x";
  EXPECT_NEAR(X.linear().determinant(), 1.0, 1e-15);
}

TEST(SameGraspPose, MirrorImagesAreTheSameGraspWithinOneMillimetreAndFiveDegrees) {
  const Eigen::Isometry3d A = grasp_pose({0, 0, 0}, {0, 0, -1}, {1, 0, 0});
  EXPECT_TRUE(same_grasp_pose(A, A));
  EXPECT_TRUE(same_grasp_pose(A, grasp_pose({0, 0, 0}, {0, 0, -1}, {-1, 0, 0})))
      << "a half turn about the approach";
  EXPECT_FALSE(same_grasp_pose(A, grasp_pose({0, 0, 0}, {0, 0, 1}, {1, 0, 0})))
      << "the opposite approach";
  EXPECT_FALSE(same_grasp_pose(A, grasp_pose({0, 0, 0}, {0, 0, -1}, {0, 1, 0})))
      << "closing a quarter turn off";
  EXPECT_TRUE(same_grasp_pose(A, grasp_pose({0.0009, 0, 0}, {0, 0, -1}, {1, 0, 0})));
  EXPECT_FALSE(same_grasp_pose(A, grasp_pose({0.0011, 0, 0}, {0, 0, -1}, {1, 0, 0})));
  auto tilted = [](double deg) {
    const double t = deg * std::numbers::pi / 180;
    return grasp_pose({0, 0, 0}, {0, std::sin(t), -std::cos(t)},
                      {1, 0, 0});  // approach tilted about x
  };
  EXPECT_TRUE(same_grasp_pose(A, tilted(4)));
  EXPECT_FALSE(same_grasp_pose(A, tilted(6)));
  auto twisted = [](double deg) {
    const double t = deg * std::numbers::pi / 180;
    return grasp_pose({0, 0, 0}, {0, 0, -1},
                      {std::cos(t), std::sin(t), 0});  // closing turned about z
  };
  EXPECT_TRUE(same_grasp_pose(A, twisted(4)));
  EXPECT_FALSE(same_grasp_pose(A, twisted(6)));
  EXPECT_TRUE(same_grasp_pose(A, twisted(176))) << "a mirror image 4° off";
}

}  // namespace
}  // namespace quadgrasp
