// Scores: the stability index and the soft-contact Ferrari-Canny epsilon.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "core/mechanics/stability.h"
#include "core/shapes/mesh_generators.h"

namespace quadgrasp {
namespace {

std::vector<SoftContact> antipodal_pinch(double radius, double e_n) {
  return {{{radius, 0, 0}, {-1, 0, 0}, e_n}, {{-radius, 0, 0}, {1, 0, 0}, e_n}};
}

TEST(Stability, IndexIsFrictionTimesTheSumOfEccentricities) {
  EXPECT_DOUBLE_EQ(stability_index(0.5, 0.004, 0.006), 0.005);
}

TEST(Stability, SoftPinchThroughTheCentreIsForceClosure) {
  const double mu = 0.5, e_n = 0.005, r = 0.04;
  const double eps = ferrari_canny_epsilon(antipodal_pinch(r, e_n), mu, Eigen::Vector3d::Zero(), r);
  EXPECT_GT(eps, 0.0);
  // Its weakest direction is the twist about the grasp axis: no sampled wrench has a
  // torque about x beyond μ e_n per unit normal force (|d_z| ≤ 1 on the limit surface),
  // so the ball inside the wrench space is at most μ e_n / r (scaled torque) in radius.
  EXPECT_LE(eps, mu * e_n / r);
  std::printf("epsilon %.5f; twist bound %.5f\n", eps, mu * e_n / r);
}

TEST(Stability, EpsilonIsDimensionlessScalingTheGraspLeavesItUnchanged) {
  // Twice the size everywhere (contact offsets, e_n, torque scale): the same wrenches.
  const double small =
      ferrari_canny_epsilon(antipodal_pinch(0.04, 0.005), 0.5, Eigen::Vector3d::Zero(), 0.04);
  const double large =
      ferrari_canny_epsilon(antipodal_pinch(0.08, 0.010), 0.5, Eigen::Vector3d::Zero(), 0.08);
  EXPECT_NEAR(large, small, 1e-12);
  // Torques not divided by the scale would make a larger object score differently.
  EXPECT_LT(ferrari_canny_epsilon(antipodal_pinch(0.04, 0.005), 0.5, Eigen::Vector3d::Zero(), 0.08),
            small);
}

TEST(Stability, PointContactsCannotResistTwistAboutTheGraspAxis) {
  EXPECT_EQ(ferrari_canny_epsilon(antipodal_pinch(0.04, 0.0), 0.5, Eigen::Vector3d::Zero(), 0.04),
            0.0);
}

TEST(Stability, LargerTorsionalEccentricityNeverLowersEpsilon) {
  double previous = 0;
  for (double e_n : {0.001, 0.003, 0.006, 0.012}) {
    const double eps =
        ferrari_canny_epsilon(antipodal_pinch(0.04, e_n), 0.5, Eigen::Vector3d::Zero(), 0.04);
    EXPECT_GE(eps, previous - 1e-12);
    EXPECT_LE(eps, 0.5 * e_n / 0.04) << "above the twist the pads can resist, e_n " << e_n;
    previous = eps;
  }
}

TEST(Stability, OneContactOrTwoPushingTheSameWayIsNotForceClosure) {
  auto contacts = antipodal_pinch(0.04, 0.005);
  EXPECT_EQ(ferrari_canny_epsilon({contacts[0]}, 0.5, Eigen::Vector3d::Zero(), 0.04), 0.0);
  contacts[1].push_direction_O =
      contacts[0].push_direction_O;  // both pads push towards -x: nothing holds it back
  EXPECT_EQ(ferrari_canny_epsilon(contacts, 0.5, Eigen::Vector3d::Zero(), 0.04), 0.0);
}

TEST(Stability, MassPropertiesOfASphereAndAnOffsetBox) {
  const auto sphere = mass_properties(make_sphere(0.04));
  EXPECT_LT(sphere.p_OOcm.norm(), 1e-6);
  EXPECT_NEAR(sphere.max_radius_m, 0.04, 1e-6);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.1, 0.2, 0.3);
  const auto box = mass_properties(transformed(make_box({0.06, 0.04, 0.1}), X));
  EXPECT_LT((box.p_OOcm - X.translation()).norm(), 1e-9);
  EXPECT_NEAR(box.max_radius_m, 0.5 * std::sqrt(0.06 * 0.06 + 0.04 * 0.04 + 0.1 * 0.1), 1e-9);
}

// The centroid is found about the mesh's own box, not the origin: 1 km away, signed
// tetrahedra about the origin are ~1e9 m³ each and cancel to the bottle's ~1e-3 m³.
TEST(Stability, MassPropertiesDoNotDependOnWhereTheMeshSits) {
  const Mesh bottle = make_pet_bottle(2.0);
  const auto here = mass_properties(bottle);
  for (const double d : {100.0, 1000.0, -1e4}) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Eigen::Vector3d(d, d, d);
    const auto there = mass_properties(transformed(bottle, X));
    EXPECT_LT((there.p_OOcm - X.translation() - here.p_OOcm).norm(), 1e-9) << d;
    EXPECT_NEAR(there.max_radius_m, here.max_radius_m, 1e-9) << d;
    EXPECT_NEAR(there.volume_m3, here.volume_m3, 1e-9 * here.volume_m3) << d;
    EXPECT_TRUE(there.closed) << d;
  }
}

// A box's faces are planar grids and a cylinder's mesh is a prism on a regular n-gon
// (every vertex on the circle, flat caps): their polyhedra's volumes are known exactly.
TEST(Stability, MassPropertiesVolumeOfABoxAndOfACylindersPrismAreExact) {
  const auto box = mass_properties(make_box({0.06, 0.04, 0.1}));
  EXPECT_NEAR(box.volume_m3, 0.06 * 0.04 * 0.1, 1e-12 * 2.4e-4);
  EXPECT_TRUE(box.closed);
  const double r = 0.03, h = 0.12;
  const Mesh cylinder = make_cylinder(r, h);
  int n = 0;  // the polygon's sides: the vertices on the top rim
  for (const auto& v : cylinder.vertices)
    if (std::abs(v.z() - h / 2) < 1e-12 && std::abs(v.head<2>().norm() - r) < 1e-12) ++n;
  ASSERT_GE(n, 8);
  const auto mp = mass_properties(cylinder);
  const double prism = 0.5 * n * r * r * std::sin(2 * M_PI / n) * h;
  EXPECT_NEAR(mp.volume_m3, prism, 1e-10 * prism);
  // And the prism is the inscribed polygon's (2π/n)²/6 short of π r² h.
  EXPECT_NEAR(mp.volume_m3 / (M_PI * r * r * h), 1 - std::pow(2 * M_PI / n, 2) / 6, 1e-5);
  EXPECT_TRUE(mp.closed);
  EXPECT_LT(mp.p_OOcm.norm(), 1e-12);
}

// Pieces: faces joined through shared vertices. Two cans side by side in one mesh are
// two, weighed together: the centroid lies midway between them, in neither.
TEST(Stability, MassPropertiesCountTheMeshsSeparateParts) {
  const Mesh can = make_cylinder(0.033, 0.12);
  EXPECT_EQ(mass_properties(can).parts, 1u);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.2, 0, 0);
  const Mesh other = transformed(can, X);
  Mesh both = can;
  const int32_t offset = static_cast<int32_t>(both.vertices.size());
  both.vertices.insert(both.vertices.end(), other.vertices.begin(), other.vertices.end());
  for (Face f : other.faces) both.faces.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
  const MassProperties two = mass_properties(both);
  EXPECT_EQ(two.parts, 2u);
  EXPECT_TRUE(two.closed);
  EXPECT_LT((two.p_OOcm - Eigen::Vector3d(0.1, 0, 0)).norm(), 1e-9);
  // A face whose corners are not all used elsewhere still joins its three vertices; an
  // unused vertex is no part.
  both.vertices.push_back(Eigen::Vector3d(1, 1, 1));
  EXPECT_EQ(mass_properties(both).parts, 2u);
}

// Curved surfaces: an inscribed tessellation is short by O(h²), so the error at four
// times the resolution (edges half as long) is about a quarter of it.
TEST(Stability, MassPropertiesVolumeOfCurvedShapesWithinTheTessellationsError) {
  const double r = 0.04, exact = 4.0 / 3.0 * M_PI * r * r * r;
  const double err1 = 1 - mass_properties(make_sphere(r)).volume_m3 / exact;
  const double err4 = 1 - mass_properties(make_sphere(r, 4.0)).volume_m3 / exact;
  EXPECT_GT(err1, 0);  // inscribed: never more than the sphere
  EXPECT_LT(err1, 0.005);
  EXPECT_NEAR(err4 / err1, 0.25, 0.05);
  // The ellipsoid is the unit sphere's mesh scaled by its radii: volume × abc exactly.
  const Eigen::Vector3d radii(0.05, 0.03, 0.02);
  EXPECT_NEAR(mass_properties(make_ellipsoid(radii)).volume_m3,
              mass_properties(make_sphere(1.0)).volume_m3 * radii.prod(), 1e-12);
  // Hourglass r = a √(1 + z²/c²) over |z| ≤ H: π a² (2H + 2H³/(3c²)).
  const double a = 0.02, c = 0.03, H = 0.05;
  const double hourglass = M_PI * a * a * (2 * H + 2 * H * H * H / (3 * c * c));
  EXPECT_NEAR(mass_properties(make_hourglass(a, c, H)).volume_m3, hourglass, 0.003 * hourglass);
  // The PET bottle against ∫ π r(z)² dz of its own profile (Simpson, 20000 steps).
  const RevolutionProfile profile = pet_bottle_profile();
  const int steps = 20000;
  const double dz = (profile.z_top - profile.z_bottom) / steps;
  double integral = 0;
  for (int i = 0; i <= steps; ++i) {
    const double z = profile.z_bottom + i * dz, w = (i == 0 || i == steps) ? 1 : (i % 2 ? 4 : 2);
    integral += w * M_PI * std::pow(profile.radius(z), 2) * dz / 3;
  }
  // Its rings are regular n-gons, short of their circles by sin(2π/n) n / (2π); what
  // is left is the profile's chords.
  const Mesh bottle_mesh = make_pet_bottle();
  int n = 0;
  for (const auto& v : bottle_mesh.vertices)
    if (std::abs(v.z()) < 1e-12 && std::abs(v.head<2>().norm() - profile.radius(0)) < 1e-12) ++n;
  ASSERT_GE(n, 8);
  const double polygon = std::sin(2 * M_PI / n) * n / (2 * M_PI);
  const auto bottle = mass_properties(bottle_mesh);
  EXPECT_NEAR(bottle.volume_m3, polygon * integral, 0.0005 * integral);
  EXPECT_TRUE(bottle.closed);
}

Mesh inside_out(Mesh mesh) {
  for (Face& f : mesh.faces) std::swap(f[1], f[2]);
  return mesh;
}

TEST(Stability, MassPropertiesOfAnInsideOutMeshAreTheSame) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.3, -0.1, 0.2);
  const Mesh bottle = transformed(make_pet_bottle(), X);
  const auto out = mass_properties(bottle), in = mass_properties(inside_out(bottle));
  EXPECT_GT(out.volume_m3, 1e-4);
  EXPECT_NEAR(in.volume_m3, out.volume_m3, 1e-12 * out.volume_m3);
  EXPECT_LT((in.p_OOcm - out.p_OOcm).norm(), 1e-12);
  EXPECT_TRUE(in.closed);  // reversed everywhere is still consistent
}

// Where it is open: the edges that make it so (used by one face, or twice in one
// direction), counted as the faces use them, and one of them by its corners.
TEST(Stability, AMeshWithAHoleOrAFlippedFaceIsNotClosed) {
  const Mesh sphere = make_sphere(0.04);
  const MassProperties whole = mass_properties(sphere);
  ASSERT_TRUE(whole.closed);
  EXPECT_EQ(whole.open_edges, 0u);
  const auto corner_of = [&](const Face& f, const Eigen::Vector3d& p) {
    return p == sphere.vertices[f[0]] || p == sphere.vertices[f[1]] || p == sphere.vertices[f[2]];
  };
  // A hole of one face: its three edges each used by one face only.
  Mesh holed = sphere;
  holed.faces.erase(holed.faces.begin() + 17);
  const MassProperties h = mass_properties(holed);
  EXPECT_FALSE(h.closed);
  EXPECT_EQ(h.open_edges, 3u);
  EXPECT_TRUE(corner_of(sphere.faces[17], h.an_open_edge[0]));
  EXPECT_TRUE(corner_of(sphere.faces[17], h.an_open_edge[1]));
  EXPECT_NE(h.an_open_edge[0], h.an_open_edge[1]);
  // A flipped face runs its three edges the way its neighbours do: twice each in one
  // direction, none the other way.
  Mesh flipped = sphere;
  std::swap(flipped.faces[17][1], flipped.faces[17][2]);
  const MassProperties f = mass_properties(flipped);
  EXPECT_FALSE(f.closed);
  EXPECT_EQ(f.open_edges, 6u);
  EXPECT_TRUE(corner_of(sphere.faces[17], f.an_open_edge[0]));
  EXPECT_TRUE(corner_of(sphere.faces[17], f.an_open_edge[1]));
  // The same faces twice (two coincident shells) use every edge four times: each
  // direction twice, so every use after the first in a direction.
  Mesh doubled = sphere;
  doubled.faces.insert(doubled.faces.end(), sphere.faces.begin(), sphere.faces.end());
  const MassProperties d = mass_properties(doubled);
  EXPECT_FALSE(d.closed);
  EXPECT_EQ(d.open_edges, 3 * sphere.faces.size());
  EXPECT_FALSE(mass_properties(Mesh{}).closed);
}

}  // namespace
}  // namespace quadgrasp
