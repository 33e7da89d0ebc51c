// Pressing a pad on surfaces with known answers (DESIGN §1.5): spheres, cylinders,
// hyperboloid waists, planes; the quadric model against the mesh model.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <numbers>

#include "core/mechanics/contact_model.h"
#include "core/mechanics/pad_pressure.h"
#include "core/mechanics/stress_closed_forms.h"
#include "core/shapes/mesh_generators.h"

namespace quadgrasp {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();
// The default pad of DESIGN §3.
constexpr double kW = 0.022, kL = 0.038;

// f > 0 outside. Sphere of radius R at the origin; cylinder and one-sheet hyperboloid
// about z.
QuadricCoefficients sphere(double R) {
  QuadricCoefficients f = QuadricCoefficients::Zero();
  f[0] = f[1] = f[2] = 1 / (R * R);
  f[9] = -1;
  return f;
}
QuadricCoefficients cylinder_z(double R) {
  QuadricCoefficients f = QuadricCoefficients::Zero();
  f[0] = f[1] = 1 / (R * R);
  f[9] = -1;
  return f;
}
QuadricCoefficients hyperboloid_z(double a, double c) {
  QuadricCoefficients f = QuadricCoefficients::Zero();
  f[0] = f[1] = 1 / (a * a);
  f[2] = -1 / (c * c);
  f[9] = -1;
  return f;
}
QuadricRaySurface one_piece(const QuadricCoefficients& f) {
  QuadricRaySurface s;
  s.pieces.push_back({f, std::nullopt, std::nullopt});
  return s;
}

// Pad frame: origin p_OP, closing along x_P, length along z_P.
Eigen::Isometry3d pad_frame(const Eigen::Vector3d& p_OP, const Eigen::Vector3d& x_P,
                            const Eigen::Vector3d& z_P) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d x = x_P.normalized(), z = (z_P - z_P.dot(x) * x).normalized();
  X.linear().col(0) = x;
  X.linear().col(1) = z.cross(x);
  X.linear().col(2) = z;
  X.translation() = p_OP;
  return X;
}
// The pad 0.1 m out along −x, closing along +x, its length along z.
Eigen::Isometry3d pad_on_minus_x() {
  return pad_frame({-0.1, 0, 0}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ());
}

// The converged reference: the exact indentation δ − (t − t_min), t(y, z) the pad's
// distance to the surface, integrated on a fine grid over the whole pad.
PressureStats reference(const std::function<double(double y, double z)>& t, double t_min,
                        double depth, double w = kW, double l = kL, int n = 1200) {
  const auto g = [&](double y, double z) { return depth - (t(y, z) - t_min); };
  return integrate_pressure(
      sample_indentation(g, -w / 2, w / 2, -l / 2, l / 2, n, static_cast<int>(n * l / w)));
}

TEST(ContactModel, AnUnnamedStressModelChangesNoOtherFigure) {
  PadSampling unnamed;
  unnamed.name_stress_model = false;
  for (const auto& surface : {one_piece(sphere(0.02)), one_piece(cylinder_z(0.015))}) {
    const PadContact a = press_pad(surface, pad_on_minus_x(), kW, kL, 0.001);
    const PadContact b = press_pad(surface, pad_on_minus_x(), kW, kL, 0.001, unnamed);
    EXPECT_NE(a.stress_model, StressModel::general);
    EXPECT_EQ(b.stress_model, StressModel::general);
    EXPECT_EQ(a.first_touch_m, b.first_touch_m);
    EXPECT_EQ(a.e_n, b.e_n);
    EXPECT_EQ(a.force_integral_m3, b.force_integral_m3);
    EXPECT_EQ(a.area, b.area);
    EXPECT_EQ(a.p_OC, b.p_OC);
    EXPECT_EQ(a.regions, b.regions);
  }
}

TEST(ContactModel, FlatPadOnASphereMakesACircleOfRadiusSqrt2RDelta) {
  const double R = 0.02, depth = 0.001;
  const PadContact c = press_pad(one_piece(sphere(R)), pad_on_minus_x(), kW, kL, depth);
  ASSERT_TRUE(c.touched);
  EXPECT_NEAR(c.first_touch_m, 0.1 - R, 1e-9);
  EXPECT_TRUE(c.p_OC.isApprox(Eigen::Vector3d(-R, 0, 0), 1e-6));
  EXPECT_TRUE(c.n_O.isApprox(Eigen::Vector3d(-1, 0, 0)));
  EXPECT_EQ(c.regions, 1);
  EXPECT_EQ(c.condition, ContactCondition::CC1);
  EXPECT_EQ(c.stress_model, StressModel::paraboloid_of_revolution);
  // The exact circle has radius² = 2Rδ − δ²; 2Rδ is its first-order form.
  EXPECT_NEAR(c.area / (kPi * (2 * R * depth - depth * depth)), 1, 3e-3);
  EXPECT_NEAR(c.area / (kPi * 2 * R * depth), 1, 0.06);
  // Paraboloid of revolution, a = b = sqrt(2Rδ): e_n = (8/15) sqrt(2Rδ) to first order
  // in δ/R (here 5 %; the exact sphere is 1.0 % under it).
  const double a = std::sqrt(2 * R * depth);
  EXPECT_NEAR(c.e_n / en_paraboloid(a, a), 1, 0.015);
  EXPECT_NEAR(en_paraboloid(a, a), 8.0 / 15.0 * a, 1e-15);
  // And within 0.5 % of the converged integral of the exact sphere.
  const auto t = [&](double y, double z) {
    const double q = R * R - y * y - z * z;
    return q > 0 ? 0.1 - std::sqrt(q) : kInf;
  };
  const PressureStats ref = reference(t, 0.1 - R, depth);
  EXPECT_NEAR(c.e_n / ref.e_n, 1, 5e-3);
  EXPECT_NEAR(c.force_integral_m3 / ref.force, 1, 5e-3);
}

TEST(ContactModel, SphereContactMovesWithThePad) {
  // Off-centre and tilted pad: the contact is where the sphere's normal is −x_P. A
  // shallow press keeps the 6.3 mm circle inside the pad, so the centre of pressure is
  // the touch point.
  const double R = 0.04, depth = 0.0005;
  const Eigen::Vector3d x_P = Eigen::Vector3d(1, 0.3, -0.2).normalized();
  const Eigen::Isometry3d X_OP =
      pad_frame(Eigen::Vector3d(0, 0.001, 0.003) - 0.1 * x_P, x_P, Eigen::Vector3d::UnitZ());
  const PadContact c = press_pad(one_piece(sphere(R)), X_OP, kW, kL, depth);
  ASSERT_TRUE(c.touched);
  EXPECT_NEAR((c.p_OC - (-R * x_P)).norm(), 0, 0.05e-3);
  EXPECT_NEAR(c.e_n / en_paraboloid(std::sqrt(2 * R * depth - depth * depth),
                                    std::sqrt(2 * R * depth - depth * depth)),
              1, 0.01);
}

TEST(ContactModel, PadAlongACylinderIsAParabolicCylinderOfThePadsLength) {
  const double R = 0.03, depth = 0.001;
  const PadContact c = press_pad(one_piece(cylinder_z(R)), pad_on_minus_x(), kW, kL, depth);
  ASSERT_TRUE(c.touched);
  EXPECT_NEAR(c.first_touch_m, 0.1 - R, 1e-9);
  EXPECT_EQ(c.regions, 1);
  EXPECT_EQ(c.stress_model, StressModel::parabolic_cylinder);
  // A strip of half-width sqrt(2Rδ − δ²) across, the pad's whole length along.
  const double half = std::sqrt(2 * R * depth - depth * depth);
  EXPECT_NEAR(c.area / (2 * half * kL), 1, 5e-3);
  // The corrected eq. (12), first order in δ/R, a across and b = l/2 along.
  EXPECT_NEAR(c.e_n / en_parabolic_cylinder(std::sqrt(2 * R * depth), kL / 2), 1, 0.01);
  const auto t = [&](double y, double) {
    const double q = R * R - y * y;
    return q > 0 ? 0.1 - std::sqrt(q) : kInf;
  };
  EXPECT_NEAR(c.e_n / reference(t, 0.1 - R, depth).e_n, 1, 5e-3);
}

// A pad along the axis of the hyperboloid r(z) = a sqrt(1 + z²/c²), centred on the
// waist: the surface comes nearest at the pad's ends (z = ±l/2).
struct Waist {
  double a, c;
  double t(double y, double z) const {
    const double q = a * a * (1 + z * z / (c * c)) - y * y;
    return q > 0 ? 0.1 - std::sqrt(q) : kInf;
  }
  double t_min() const { return t(0, kL / 2); }
  // How much deeper the waist lies than the pad's ends.
  double depth_of_waist() const { return t(0, 0) - t_min(); }
};

TEST(ContactModel, NarrowWaistPressedShallowIsCC2) {
  const Waist waist{0.02, 0.03};
  ASSERT_GT(waist.depth_of_waist(), 0.002);  // 3.67 mm: a 2 mm press cannot reach it
  const PadContact c =
      press_pad(one_piece(hyperboloid_z(waist.a, waist.c)), pad_on_minus_x(), kW, kL, 0.002);
  ASSERT_TRUE(c.touched);
  EXPECT_NEAR(c.first_touch_m, waist.t_min(), 1e-9);
  EXPECT_EQ(c.regions, 2);
  EXPECT_EQ(c.condition, ContactCondition::CC2);
  EXPECT_EQ(c.stress_model, StressModel::hyperbolic_paraboloid);
  EXPECT_NEAR(c.cop_z_m, 0, 1e-6);  // the two patches balance
  const PressureStats ref =
      reference([&](double y, double z) { return waist.t(y, z); }, waist.t_min(), 0.002);
  EXPECT_EQ(ref.regions, 2);
  EXPECT_NEAR(c.e_n / ref.e_n, 1, 5e-3);
  EXPECT_NEAR(c.area / ref.area, 1, 5e-3);
  // Pressed deeper than the waist lies, the patches join: CC1.
  const PadContact deep =
      press_pad(one_piece(hyperboloid_z(waist.a, waist.c)), pad_on_minus_x(), kW, kL, 0.004);
  EXPECT_EQ(deep.condition, ContactCondition::CC1);
  EXPECT_EQ(deep.stress_model, StressModel::hyperbolic_paraboloid);
}

TEST(ContactModel, ShallowWaistIsCC1) {
  const Waist waist{0.02, 0.06};
  ASSERT_LT(waist.depth_of_waist(), 0.002);  // 0.98 mm
  const PadContact c =
      press_pad(one_piece(hyperboloid_z(waist.a, waist.c)), pad_on_minus_x(), kW, kL, 0.002);
  EXPECT_EQ(c.regions, 1);
  EXPECT_EQ(c.condition, ContactCondition::CC1);
  EXPECT_EQ(c.stress_model, StressModel::hyperbolic_paraboloid);
  const PressureStats ref =
      reference([&](double y, double z) { return waist.t(y, z); }, waist.t_min(), 0.002);
  EXPECT_NEAR(c.e_n / ref.e_n, 1, 5e-3);
}

TEST(ContactModel, WaistResistsTwistingBetterThanASphereOfItsRadius) {
  // DESIGN §1.5: pressure far from the centre raises e_n.
  const PadContact waist =
      press_pad(one_piece(hyperboloid_z(0.02, 0.03)), pad_on_minus_x(), kW, kL, 0.002);
  const PadContact ball = press_pad(one_piece(sphere(0.02)), pad_on_minus_x(), kW, kL, 0.002);
  EXPECT_GT(waist.e_n, 2 * ball.e_n);
}

// The half-space x ≥ x0 − α y − β z as a (degenerate) quadric, f > 0 outside.
QuadricRaySurface plane(double x0, double alpha, double beta) {
  QuadricCoefficients f = QuadricCoefficients::Zero();
  f[6] = -1, f[7] = -alpha, f[8] = -beta, f[9] = x0;
  return one_piece(f);
}

TEST(ContactModel, FlatFacePressedEvenlyIsUniform) {
  const PadContact c = press_pad(plane(0, 0, 0), pad_on_minus_x(), kW, kL, 0.002);
  ASSERT_TRUE(c.touched);
  EXPECT_NEAR(c.first_touch_m, 0.1, 1e-12);
  EXPECT_NEAR(c.area, kW * kL, 1e-12);
  EXPECT_EQ(c.stress_model, StressModel::uniform);
  EXPECT_NEAR(c.e_n / en_uniform_rectangle(kW / 2, kL / 2), 1, 2e-3);
}

TEST(ContactModel, CentreOfPressureRuleOnATiltedPlane) {
  // A plane tilted about both pad axes touches first at the corner (w/2, l/2) and is
  // pressed over a triangle there (legs δ/α = δ/β = 10 mm). Measured from the pad's
  // centre, r would be ~17 mm and reward this poor contact; from the centre of
  // pressure it is a few mm.
  const double alpha = 0.2, beta = 0.2, depth = 0.002;
  const PadContact c = press_pad(plane(0, alpha, beta), pad_on_minus_x(), kW, kL, depth);
  ASSERT_TRUE(c.touched);
  const auto t = [&](double y, double z) { return 0.1 - alpha * y - beta * z; };
  const double t_min = t(kW / 2, kL / 2);
  EXPECT_NEAR(c.first_touch_m, t_min, 1e-9);
  const PressureStats ref = reference(t, t_min, depth);
  EXPECT_NEAR(c.e_n / ref.e_n, 1, 5e-3);
  EXPECT_NEAR(c.area / (0.5 * 0.01 * 0.01), 1, 5e-3);
  EXPECT_NEAR(c.cop_y_m, kW / 2 - 0.01 / 4, 0.02e-3);  // a linear wedge on a triangle
  EXPECT_NEAR(c.cop_z_m, kL / 2 - 0.01 / 4, 0.02e-3);
  EXPECT_EQ(c.stress_model, StressModel::general);  // flat, but not uniform
  // The pad-centre value, ∫∫ |(y, z)| s / ∫∫ s, from the same reference field.
  const PressureGrid grid =
      sample_indentation([&](double y, double z) { return depth - (t(y, z) - t_min); }, -kW / 2,
                         kW / 2, -kL / 2, kL / 2, 600, 1000);
  double num = 0, den = 0;
  for (int iz = 0; iz < grid.nz; ++iz)
    for (int iy = 0; iy < grid.ny; ++iy) {
      const double s = std::max(0.0, grid.g[iz * grid.ny + iy]);
      num += s * std::hypot(grid.y_at(iy), grid.z_at(iz));
      den += s;
    }
  const double about_pad_center = num / den;
  EXPECT_GT(about_pad_center, 0.015);
  EXPECT_LT(c.e_n, 0.25 * about_pad_center);

  // Tilted about one axis only: pressed along the edge y = w/2, a 10 mm strip.
  const PadContact edge = press_pad(plane(0, alpha, 0), pad_on_minus_x(), kW, kL, depth);
  const auto t_edge = [&](double y, double) { return 0.1 - alpha * y; };
  EXPECT_NEAR(edge.e_n / reference(t_edge, t_edge(kW / 2, 0), depth).e_n, 1, 5e-3);
  EXPECT_NEAR(edge.cop_y_m, kW / 2 - 0.01 / 3, 0.02e-3);
}

TEST(ContactModel, PadThatTouchesNothing) {
  // The sphere is 0.1 m off to the side of the pad's path.
  const Eigen::Isometry3d X_OP =
      pad_frame({-0.1, 0.1, 0}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ());
  const PadContact c = press_pad(one_piece(sphere(0.02)), X_OP, kW, kL, 0.002);
  EXPECT_FALSE(c.touched);
  EXPECT_EQ(c.e_n, 0);
  EXPECT_EQ(c.regions, 0);
  // Pads closing away from the object touch nothing either.
  const Eigen::Isometry3d away =
      pad_frame({-0.1, 0, 0}, -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ());
  EXPECT_FALSE(press_pad(one_piece(sphere(0.02)), away, kW, kL, 0.002).touched);
}

TEST(ContactModel, PadHangingOverTheEdgeOfACylinder) {
  // The cylinder's silhouette cuts through the pad: half its rays miss.
  const double R = 0.01;
  const Eigen::Isometry3d X_OP =
      pad_frame({-0.1, 0.008, 0}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ());
  const PadContact c = press_pad(one_piece(cylinder_z(R)), X_OP, kW, kL, 0.002);
  ASSERT_TRUE(c.touched);
  const auto t = [&](double y, double) {
    const double q = R * R - (y + 0.008) * (y + 0.008);
    return q > 0 ? 0.1 - std::sqrt(q) : kInf;
  };
  // First touch at the cylinder's front (y_P = −8 mm), well inside the pad.
  EXPECT_NEAR(c.first_touch_m, 0.1 - R, 1e-9);
  EXPECT_NEAR(c.e_n / reference(t, 0.1 - R, 0.002).e_n, 1, 5e-3);
}

TEST(ContactModel, RejectsNonsense) {
  const QuadricRaySurface s = one_piece(sphere(0.02));
  EXPECT_THROW(press_pad(s, pad_on_minus_x(), 0, kL, 0.002), std::invalid_argument);
  EXPECT_THROW(press_pad(s, pad_on_minus_x(), kW, kL, -0.001), std::invalid_argument);
  EXPECT_THROW(press_pad(s, pad_on_minus_x(), kW, std::nan(""), 0.002), std::invalid_argument);
  EXPECT_THROW(press_pad(s, pad_on_minus_x(), kW, kL, 0.002, {0, 256}), std::invalid_argument);
}

TEST(ContactModel, AnyRayCasterWorksToo) {
  const QuadricRaySurface s = one_piece(sphere(0.02));
  const RayCaster cast = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& d, double) {
    return ray_entry(s, p, d);
  };
  const PadContact a = press_pad(cast, pad_on_minus_x(), kW, kL, 0.001);
  const PadContact b = press_pad(s, pad_on_minus_x(), kW, kL, 0.001);
  EXPECT_NEAR(a.e_n, b.e_n, 1e-12);
  EXPECT_NEAR(a.first_touch_m, b.first_touch_m, 1e-12);
}

// A spike standing 6 mm proud of a flat face, the pad closing on its tip, narrower than
// a fine cell of the box the coarse lattice gives (0.4 mm cells over 6 mm). Before, the
// tip was one pressed cell whose e_n came out NaN (Wuson.stl at unit cm, issue 9), or
// no cell at all. A sharp paraboloid tip h = r²/2R (R = 20 µm) is pressed on a disc of
// radius a = sqrt(2Rδ) = 0.28 mm: e_n = 8a/15, area πa², force πa²δ/2 (DESIGN §1.5's
// closed form with b = a). A flat-topped needle of radius a carries δ uniformly:
// e_n = 2a/3, area πa², force πa²δ; its rim is a 6 mm step in h, which the edge cells'
// smooth model blurs: 10 % on the area there.
TEST(ContactModel, SpikeTipNarrowerThanACellIsResolved) {
  const double depth = 0.002, x_tip = -0.05, x_face = x_tip + 0.006;
  struct Spike {
    const char* name;
    double a, e_n, force, area_tolerance;
    std::function<double(double r)> h;
  };
  const double R = 20e-6, a_tip = std::sqrt(2 * R * depth);
  std::vector<Spike> spikes = {
      {"paraboloid tip", a_tip, 8 * a_tip / 15, kPi * a_tip * a_tip * depth / 2, 0.02,
       [&](double r) { return std::min(r * r / (2 * R), x_face - x_tip); }}};
  for (const double a : {0.0001, 0.00015, 0.0003})
    spikes.push_back({"flat needle", a, 2 * a / 3, kPi * a * a * depth, 0.10,
                      [=](double r) { return r < a ? 0 : x_face - x_tip; }});
  for (const Spike& spike : spikes) {
    // On a coarse node of the default lattice (8 × 13 nodes on the 22 × 38 mm pad; one
    // between nodes can be missed, contact_model.h), and off the node by half a radius.
    const double y_node = -kW / 2 + 3 * kW / 7;
    for (const Eigen::Vector2d& c :
         {Eigen::Vector2d(y_node, 0), Eigen::Vector2d(y_node + spike.a / 2, -spike.a / 2)}) {
      const RayCaster cast = [&](const Eigen::Vector3d& p, const Eigen::Vector3d&, double) {
        return x_tip + spike.h((Eigen::Vector2d(p.y(), p.z()) - c).norm()) - p.x();
      };
      const PadContact pad = press_pad(cast, pad_on_minus_x(), kW, kL, depth);
      const std::string what = std::string(spike.name) + ", a = " + std::to_string(spike.a) +
                               ", at " + std::to_string(c.x()) + " " + std::to_string(c.y());
      ASSERT_TRUE(pad.touched) << what;
      EXPECT_NEAR(pad.first_touch_m, x_tip + 0.1, 1e-6) << what;
      ASSERT_TRUE(std::isfinite(pad.e_n)) << what;
      EXPECT_NEAR(pad.e_n, spike.e_n, 0.05 * spike.e_n) << what;
      EXPECT_NEAR(pad.area, kPi * spike.a * spike.a, spike.area_tolerance * kPi * spike.a * spike.a)
          << what;
      EXPECT_NEAR(pad.force_integral_m3, spike.force, spike.area_tolerance * spike.force) << what;
      EXPECT_NEAR(pad.cop_y_m, c.x(), 0.05 * spike.a) << what;
      EXPECT_NEAR(pad.cop_z_m, c.y(), 0.05 * spike.a) << what;
      EXPECT_EQ(pad.regions, 1) << what;
    }
  }
}

// The mesh model is the reference for the quadric one (DESIGN §5: within 5 %).
void expect_models_agree(const QuadricRaySurface& quadric, const Mesh& mesh,
                         const Eigen::Isometry3d& X_OP, double depth, const char* what) {
  const MeshRaySurface mesh_surface = make_mesh_ray_surface(mesh);
  const PadContact q = press_pad(quadric, X_OP, kW, kL, depth);
  const PadContact m = press_pad(mesh_surface, X_OP, kW, kL, depth);
  ASSERT_TRUE(q.touched && m.touched) << what;
  EXPECT_NEAR(q.first_touch_m, m.first_touch_m, 0.2e-3) << what;
  EXPECT_NEAR(q.e_n / m.e_n, 1, 0.05) << what;
  EXPECT_EQ(q.condition, m.condition) << what;
  EXPECT_NEAR((q.p_OC - m.p_OC).norm(), 0, 1e-3) << what;
}

TEST(ContactModel, QuadricAndMeshModelsAgreeOnASphere) {
  const double R = 0.04;
  const Mesh mesh = make_sphere(R);
  for (double angle : {0.0, 0.3, 1.1, 2.5}) {
    const Eigen::Vector3d x_P(std::cos(angle), std::sin(angle), 0.15 * angle - 0.2);
    const Eigen::Isometry3d X_OP =
        pad_frame(-0.1 * x_P.normalized(), x_P, Eigen::Vector3d::UnitZ());
    expect_models_agree(one_piece(sphere(R)), mesh, X_OP, 0.002, "sphere");
  }
}

TEST(ContactModel, QuadricAndMeshModelsAgreeAlongACylinder) {
  const double R = 0.03;
  const Mesh mesh = make_cylinder(R, 0.12);
  for (double angle : {0.0, 0.4, 2.0}) {
    const Eigen::Vector3d x_P(std::cos(angle), std::sin(angle), 0);
    const Eigen::Isometry3d X_OP =
        pad_frame(-0.1 * x_P + Eigen::Vector3d(0, 0, 0.01 * angle), x_P, Eigen::Vector3d::UnitZ());
    expect_models_agree(one_piece(cylinder_z(R)), mesh, X_OP, 0.002, "cylinder");
  }
}

TEST(ContactModel, QuadricAndMeshModelsAgreeOnAnHourglassWaist) {
  const Mesh mesh = make_hourglass(0.02, 0.03, 0.05);
  for (double angle : {0.0, 0.7, 3.0}) {
    const Eigen::Vector3d x_P(std::cos(angle), std::sin(angle), 0);
    const Eigen::Isometry3d X_OP = pad_frame(-0.1 * x_P, x_P, Eigen::Vector3d::UnitZ());
    expect_models_agree(one_piece(hyperboloid_z(0.02, 0.03)), mesh, X_OP, 0.002, "hourglass waist");
    const PadContact m = press_pad(make_mesh_ray_surface(mesh), X_OP, kW, kL, 0.002);
    EXPECT_EQ(m.condition, ContactCondition::CC2);
  }
  // Off the waist the hourglass is pressed on one side of the pad only: CC1.
  const Eigen::Isometry3d X_OP =
      pad_frame({-0.1, 0, 0.015}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ());
  expect_models_agree(one_piece(hyperboloid_z(0.02, 0.03)), mesh, X_OP, 0.002,
                      "hourglass above the waist");
}

}  // namespace
}  // namespace quadgrasp
