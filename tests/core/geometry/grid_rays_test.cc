// Rays cast together from a grid (grid_rays.h) against the same rays cast one by one:
// identical distances, on a bottle, for grids tilted every way, with and
// without a reach, with grids that miss the mesh or start inside it, and with several
// grids cast from one walk.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "core/geometry/grid_rays.h"
#include "core/geometry/triangle_bvh.h"
#include "core/shapes/mesh_generators.h"

namespace quadgrasp {
namespace {

// A random pad-like plane frame looking at the point c from distance `away`.
Eigen::Isometry3d looking_at(const Eigen::Vector3d& c, double away, std::mt19937& rng) {
  std::normal_distribution<double> n01;
  const Eigen::Vector3d x = Eigen::Vector3d(n01(rng), n01(rng), n01(rng)).normalized();
  const Eigen::Vector3d y = x.unitOrthogonal(), z = x.cross(y);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() << x, y, z;
  X.translation() = c - away * x;
  return X;
}

// Counts the grids' rays, the hits and the mismatches against one cast per ray.
struct Tally {
  int rays = 0, hits = 0, mismatches = 0;
};

// A grid's distances t (ray (i, j) at t[j·ny + i]) against one cast per ray.
void tally_against_single_casts(const TriangleBvh& bvh, const Eigen::Isometry3d& X_OP, double y0,
                                double dy, int ny, const std::vector<double>& z, double t_max,
                                const std::vector<double>& t, Tally& tally) {
  const Eigen::Matrix3d R = X_OP.linear();
  const Eigen::Vector3d p = X_OP.translation();
  for (size_t j = 0; j < z.size(); ++j)
    for (int i = 0; i < ny; ++i) {
      const double alone =
          first_front_hit(bvh, p + (y0 + i * dy) * R.col(1) + z[j] * R.col(2), R.col(0), t_max).t;
      const double together = t[j * ny + i];
      ++tally.rays;
      if (alone < t_max) ++tally.hits;
      // Bit for bit: the same arithmetic on the same ray.
      if (!(alone == together || (std::isinf(alone) && std::isinf(together)))) ++tally.mismatches;
    }
}

void compare(const TriangleBvh& bvh, const Eigen::Isometry3d& X_OP, double y0, double dy, int ny,
             const std::vector<double>& z, double t_max, Tally& tally) {
  std::vector<double> t(static_cast<size_t>(ny) * z.size());
  front_hits_on_grid(bvh, X_OP.linear(), X_OP.translation(), y0, dy, ny, z.data(),
                     static_cast<int>(z.size()), t_max, t.data());
  tally_against_single_casts(bvh, X_OP, y0, dy, ny, z, t_max, t, tally);
}

std::vector<double> rows(double z0, double dz, int nz) {
  std::vector<double> z(static_cast<size_t>(nz));
  for (int j = 0; j < nz; ++j) z[j] = z0 + (j + 0.5) * dz;
  return z;
}

TEST(GridRays, EveryRayIsTheSingleCastsOnABottle) {
  const Mesh mesh = make_pet_bottle(0.5);
  const TriangleBvh bvh = build_triangle_bvh(mesh);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> height(0.01, 0.2), reach(0.005, 0.08);
  Tally tally;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Isometry3d X_OP = looking_at({0, 0, height(rng)}, 0.06, rng);
    const int ny = 9 + trial % 13, nz = 7 + trial % 17;
    const double dy = (trial % 2 ? 1 : -1) * 0.024 / ny;  // either direction along y
    compare(bvh, X_OP, -0.012, dy, ny, rows(-0.019, 0.038 / nz, nz), reach(rng), tally);
  }
  EXPECT_EQ(tally.mismatches, 0) << tally.rays << " rays";
  // The comparison means something: most grids reach the bottle.
  EXPECT_GT(tally.hits, tally.rays / 4);
  EXPECT_LT(tally.hits, tally.rays);
}

TEST(GridRays, UnboundedReachAndStartsInsideAgreeToo) {
  // Rays that start inside the bottle (their first front face is beyond a back face)
  // and rays with no reach limit (one walk per ray).
  const Mesh mesh = make_pet_bottle(1.0);
  const TriangleBvh bvh = build_triangle_bvh(mesh);
  std::mt19937 rng(17);
  Tally tally;
  for (int trial = 0; trial < 40; ++trial) {
    const double away = trial % 4 == 0 ? 0.0 : 0.05;  // every fourth starts inside
    const Eigen::Isometry3d X_OP = looking_at({0.002, -0.001, 0.05 + 0.003 * trial}, away, rng);
    const double t_max = trial % 3 == 0 ? std::numeric_limits<double>::infinity() : 0.07;
    compare(bvh, X_OP, -0.01, 0.02 / 11, 12, rows(-0.02, 0.04 / 15, 15), t_max, tally);
  }
  EXPECT_EQ(tally.mismatches, 0) << tally.rays << " rays";
  EXPECT_GT(tally.hits, tally.rays / 4);
}

// A pad's grids from one walk (GridRayCandidates): a gather over the pad to some depth,
// then grids over the whole pad, over parts of it, shorter, and one reaching past the
// gathered depth (which walks on its own): every ray the single cast's, bit for bit.
TEST(GridRays, GridsCastFromOneGatherAreTheSingleCasts) {
  const Mesh mesh = make_pet_bottle(0.5);
  const TriangleBvh bvh = build_triangle_bvh(mesh);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> height(0.01, 0.2), unit(0, 1);
  Tally tally;
  int covered = 0, past = 0;
  GridRayCandidates grids;
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Isometry3d X_OP = looking_at({0, 0, height(rng)}, 0.06, rng);
    // Every fourth gather stops short of most of the bottle's near side (~0.02-0.04 m).
    const double w = 0.024, l = 0.038,
                 reach = trial % 4 == 0 ? 0.02 + 0.01 * unit(rng) : 0.05 + 0.03 * unit(rng);
    grids.gather(bvh, X_OP.linear(), X_OP.translation(), Eigen::Vector3d(0, -w / 2, -l / 2),
                 Eigen::Vector3d(reach, w / 2, l / 2));
    for (int grid = 0; grid < 4; ++grid) {
      // A box within the pad (or the whole of it), to the gathered reach or less; the
      // last grid of every fourth trial reaches past it.
      const double y_lo = grid == 0 ? -w / 2 : -w / 2 + 0.5 * w * unit(rng);
      const double y_hi = grid == 0 ? w / 2 : y_lo + (w / 2 - y_lo) * unit(rng);
      const double z_lo = grid == 0 ? -l / 2 : -l / 2 + 0.5 * l * unit(rng);
      const double z_hi = grid == 0 ? l / 2 : z_lo + (l / 2 - z_lo) * unit(rng);
      const bool beyond = grid == 3 && trial % 4 == 0;
      const double t_max = beyond ? 0.1 : reach * (0.5 + 0.5 * unit(rng));
      const int ny = 5 + (trial + grid) % 9, nz = 4 + (trial + 2 * grid) % 11;
      const double dy = ny > 1 ? (y_hi - y_lo) / (ny - 1) : 0.001;
      std::vector<double> z(static_cast<size_t>(nz));
      for (int j = 0; j < nz; ++j) z[j] = z_lo + (z_hi - z_lo) * j / std::max(1, nz - 1);
      std::vector<double> t(static_cast<size_t>(ny) * nz);
      grids.cast(y_lo, dy, ny, z.data(), nz, t_max, t.data());
      (beyond ? past : covered) += 1;
      tally_against_single_casts(bvh, X_OP, y_lo, dy, ny, z, t_max, t, tally);
    }
  }
  EXPECT_EQ(tally.mismatches, 0) << tally.rays << " rays";
  EXPECT_GT(tally.hits, tally.rays / 4);
  EXPECT_LT(tally.hits, tally.rays);
  EXPECT_GT(past, 0);
  EXPECT_GT(covered, past);
}

TEST(GridRays, AGridBesideTheMeshHitsNothing) {
  const Mesh mesh = make_pet_bottle(0.5);
  const TriangleBvh bvh = build_triangle_bvh(mesh);
  Eigen::Isometry3d X_OP = Eigen::Isometry3d::Identity();
  X_OP.translation() = Eigen::Vector3d(-0.2, 0.5, 0.1);  // rays along +x, well clear of it
  std::vector<double> t(6 * 4, 0.0);
  const std::vector<double> z = rows(-0.01, 0.005, 4);
  front_hits_on_grid(bvh, X_OP.linear(), X_OP.translation(), -0.01, 0.004, 6, z.data(), 4, 1.0,
                     t.data());
  for (double ti : t) EXPECT_TRUE(std::isinf(ti));
}

}  // namespace
}  // namespace quadgrasp
