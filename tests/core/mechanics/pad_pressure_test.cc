// The pressure integrator on fields with known integrals: force, centre of pressure,
// e_n about it, area, patches.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "core/mechanics/pad_pressure.h"
#include "core/mechanics/stress_closed_forms.h"

namespace quadgrasp {
namespace {

TEST(PadPressure, UniformFieldIsExact) {
  // A flat face pressed evenly over a 22 × 38 mm pad.
  const PressureGrid grid = sample_indentation([](double, double) { return 0.002; }, -0.011, 0.011,
                                               -0.019, 0.019, 40, 60);
  const PressureStats stats = integrate_pressure(grid);
  EXPECT_NEAR(stats.force, 0.002 * 0.022 * 0.038, 1e-15);
  EXPECT_NEAR(stats.area, 0.022 * 0.038, 1e-15);
  EXPECT_NEAR(stats.cop_y_m, 0, 1e-15);
  EXPECT_NEAR(stats.cop_z_m, 0, 1e-15);
  EXPECT_EQ(stats.regions, 1);
  EXPECT_EQ(stats.pressed_cells, 40 * 60);
  // The grid's edges are the pad's: the jump there costs nothing, only the midpoint
  // rule on r (cone point, curvature) is left.
  EXPECT_NEAR(stats.e_n / en_uniform_rectangle(0.011, 0.019), 1, 1e-3);
}

TEST(PadPressure, LinearWedgeHasItsCentreOfPressureAtAThird) {
  // g falls linearly from the edge y = −a to 0 at y = +a: the centroid of a triangle.
  const double a = 0.01;
  const PressureGrid grid =
      sample_indentation([&](double y, double) { return (a - y) / (2 * a); }, -a, a, -a, a, 50, 50);
  const PressureStats stats = integrate_pressure(grid);
  EXPECT_NEAR(stats.cop_y_m, -a / 3, 1e-6 * a);
  EXPECT_NEAR(stats.cop_z_m, 0, 1e-12);
  EXPECT_NEAR(stats.force, 0.5 * (2 * a) * (2 * a), 1e-12);
}

TEST(PadPressure, ParaboloidEdgeCellsGiveAreaAndForceAtCoarseGrids) {
  // g = ρ² − r² over a box larger than the disc: the region's edge crosses cells.
  const double rho = 0.006;
  const auto g = [&](double y, double z) { return (rho * rho - y * y - z * z) / (rho * rho); };
  for (int n : {16, 24, 48}) {
    const PressureStats stats =
        integrate_pressure(sample_indentation(g, -0.008, 0.008, -0.008, 0.008, n, n));
    EXPECT_NEAR(stats.area / (std::numbers::pi * rho * rho), 1, 5e-3) << n;
    EXPECT_NEAR(stats.force / (std::numbers::pi * rho * rho / 2), 1, 2e-3) << n;
    EXPECT_NEAR(stats.e_n / en_paraboloid(rho, rho), 1, 3e-3) << n;
  }
}

TEST(PadPressure, EnConvergesOnAnOffCentreEllipse) {
  // An elliptic paraboloid off-centre in its box; errors against the closed form.
  const double a = 0.008, b = 0.003;
  const auto g = [&](double y, double z) {
    return 1 - ((y - 0.001) / a) * ((y - 0.001) / a) - ((z + 0.0005) / b) * ((z + 0.0005) / b);
  };
  double previous = 1;
  for (int n : {16, 32, 64, 128}) {
    const PressureStats stats =
        integrate_pressure(sample_indentation(g, -0.0085, 0.0095, -0.004, 0.0035, n, n));
    const double error = std::abs(stats.e_n / en_paraboloid(a, b) - 1);
    EXPECT_NEAR(stats.cop_y_m, 0.001, 2e-6);
    EXPECT_NEAR(stats.cop_z_m, -0.0005, 2e-6);
    EXPECT_LT(error, previous) << n;
    previous = error;
  }
  EXPECT_LT(previous, 2e-4);
}

TEST(PadPressure, TwoPatchesAreTwoRegionsAndSpecksAreNot) {
  // Two bumps at the pad's ends (a flat pad across a waist) and a tiny third one.
  const auto bump = [](double y, double z, double z0, double r) {
    return r * r - y * y - (z - z0) * (z - z0);
  };
  const auto g = [&](double y, double z) {
    return std::max({bump(y, z, -0.012, 0.005), bump(y, z, 0.012, 0.005), bump(y, z, 0, 0.0004)});
  };
  const PressureStats stats =
      integrate_pressure(sample_indentation(g, -0.011, 0.011, -0.019, 0.019, 110, 190));
  EXPECT_EQ(stats.regions, 2);
  EXPECT_NEAR(stats.cop_z_m, 0, 1e-9);
  // Without the speck rule the middle one counts.
  EXPECT_EQ(
      integrate_pressure(sample_indentation(g, -0.011, 0.011, -0.019, 0.019, 110, 190), 0).regions,
      3);
}

// A speck: one pressed cell among cells that press nothing (the tip of a needle
// narrower than a cell, next to a surface 6 mm further away, or next to rays that miss).
// Its one carrier sits at the centre of pressure, r = 0 there: e_n must still be a
// number, between 0 and the cell's size.
TEST(PadPressure, OnePressedCellHasAFiniteEccentricity) {
  for (const double around : {-0.006, -std::numeric_limits<double>::infinity()}) {
    const double cell = 0.0006;
    const auto g = [&](double y, double z) {
      return std::abs(y) < cell / 2 && std::abs(z) < cell / 2 ? 0.0017 : around;
    };
    const PressureStats stats = integrate_pressure(
        sample_indentation(g, -4.5 * cell, 4.5 * cell, -4.5 * cell, 4.5 * cell, 9, 9));
    EXPECT_GT(stats.force, 0) << around;
    EXPECT_TRUE(std::isfinite(stats.e_n)) << around;
    EXPECT_GE(stats.e_n, 0) << around;
    EXPECT_LT(stats.e_n, cell) << around;
    EXPECT_GT(stats.area, 0) << around;
    EXPECT_LE(stats.area, cell * cell * 1.0001) << around;
    EXPECT_EQ(stats.regions, 1) << around;
  }
}

// A sliver one cell wide (a thin fin along z): its carriers lie on a line through the
// centre of pressure, one of them on it. Uniform along its length L (37 cells), e_n is L/4.
TEST(PadPressure, SliverOneCellWideHasTheEccentricityOfItsLength) {
  const double cell = 0.0005, L = 37 * cell;
  const auto g = [&](double y, double z) {
    return std::abs(y) < cell / 2 && std::abs(z) < L / 2 ? 0.002 : -0.004;
  };
  const PressureStats stats = integrate_pressure(
      sample_indentation(g, -5.5 * cell, 5.5 * cell, -38.5 * cell, 38.5 * cell, 11, 77));
  ASSERT_TRUE(std::isfinite(stats.e_n));
  EXPECT_NEAR(stats.e_n, L / 4, 0.05 * L / 4);
}

TEST(PadPressure, NothingPressedIsZero) {
  const PressureStats stats =
      integrate_pressure(sample_indentation([](double, double) { return -1.0; }, 0, 1, 0, 1, 8, 8));
  EXPECT_EQ(stats.force, 0);
  EXPECT_EQ(stats.e_n, 0);
  EXPECT_EQ(stats.area, 0);
  EXPECT_EQ(stats.regions, 0);
  const PressureStats missed = integrate_pressure(sample_indentation(
      [](double, double) { return -std::numeric_limits<double>::infinity(); }, 0, 1, 0, 1, 8, 8));
  EXPECT_EQ(missed.force, 0);
}

}  // namespace
}  // namespace quadgrasp
