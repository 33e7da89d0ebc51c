// The pads' pressure fields of a planned grasp (core/planning/pressure_fields.h, issue
// 13): on the bottle's waist (CC2) each field has two separate patches, on a sphere one,
// counted on the grid itself (4-connected cells with g > 0, specks under 2 % of the
// pressed cells ignored, as pad_pressure.h counts them); the plain sum of the field over
// its cells is the pad's force integral within 2 %, the sum of the cells' means (what the
// answer carries) exactly; and the field is the grasp's own:
// the same force integral, patch count and centre of pressure as its contacts.
#include "core/planning/pressure_fields.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/shapes/mesh_generators.h"
#include "tests/support/segmented_mesh.h"

namespace quadgrasp {
namespace {

// 4-connected patches of pressed cells, each at least 2 % of all pressed cells.
int patches(const PressureGrid& grid) {
  std::vector<int> label(grid.g.size(), -1);
  std::vector<int> sizes;
  int pressed = 0;
  for (size_t k = 0; k < grid.g.size(); ++k) pressed += grid.g[k] > 0;
  for (size_t start = 0; start < grid.g.size(); ++start) {
    if (!(grid.g[start] > 0) || label[start] >= 0) continue;
    const int id = int(sizes.size());
    sizes.push_back(0);
    std::vector<size_t> stack = {start};
    label[start] = id;
    while (!stack.empty()) {
      const size_t k = stack.back();
      stack.pop_back();
      ++sizes[id];
      const int iy = int(k % grid.ny), iz = int(k / grid.ny);
      const int dy[] = {1, -1, 0, 0}, dz[] = {0, 0, 1, -1};
      for (int d = 0; d < 4; ++d) {
        const int y = iy + dy[d], z = iz + dz[d];
        if (y < 0 || y >= grid.ny || z < 0 || z >= grid.nz) continue;
        const size_t n = size_t(z) * grid.ny + y;
        if (grid.g[n] > 0 && label[n] < 0) label[n] = id, stack.push_back(n);
      }
    }
  }
  return int(std::count_if(sizes.begin(), sizes.end(), [&](int s) { return s >= 0.02 * pressed; }));
}

// The midpoint sum of the point values, and the sum of the cells' means (what a client
// sums: the answer's values).
double plain_sum(const PressureGrid& grid) {
  double sum = 0;
  for (double g : grid.g) sum += std::max(0.0, g);
  return sum * grid.dy_m * grid.dz_m;
}
double sum_of_means(const PadPressureField& f) {
  double sum = 0;
  for (double m : f.cell_means) sum += m;
  return sum * f.grid.dy_m * f.grid.dz_m;
}

// The best grasp of a plan of the mesh whose contacts are in `condition`.
void expect_fields(Mesh mesh, ContactCondition condition, int expected_patches) {
  const auto s = segment_for_planning(std::move(mesh));
  PlanOptions options;
  options.max_grasps = 10;
  const PlanResult result = plan(s->context, options);
  const Grasp* grasp = nullptr;
  for (const Grasp& g : result.grasps)
    if (!grasp && g.contacts[0].condition == condition && g.contacts[1].condition == condition)
      grasp = &g;
  ASSERT_NE(grasp, nullptr);
  const auto fields = pressure_fields(s->context, *grasp, options.gripper);
  for (int i = 0; i < 2; ++i) {
    const PadPressureField& f = fields[i];
    const PadContact& c = grasp->contacts[i];
    ASSERT_EQ(f.grid.g.size(), size_t(f.grid.ny) * f.grid.nz);
    EXPECT_GT(f.grid.g.size(), 100u);
    EXPECT_LT(f.grid.g.size(), 700u);  // bounded: a few hundred cells
    EXPECT_EQ(patches(f.grid), expected_patches) << "pad " << i;
    EXPECT_EQ(f.regions, c.regions);
    EXPECT_NEAR(f.force_integral_m3, c.force_integral_m3, 1e-9 * c.force_integral_m3);
    ASSERT_EQ(f.cell_means.size(), f.grid.g.size());
    EXPECT_NEAR(sum_of_means(f), c.force_integral_m3, 1e-9 * c.force_integral_m3) << "pad " << i;
    // The point values alone, without the edge cells' sub-points, within 2 %.
    EXPECT_NEAR(plain_sum(f.grid), c.force_integral_m3, 0.02 * c.force_integral_m3) << "pad " << i;
    // The grid's frame: its origin on the first-touch plane, through which the contact's
    // centre of pressure passes, x_P along the closing direction.
    const Eigen::Vector3d cop = f.X_OP.inverse() * c.p_OC;
    EXPECT_NEAR(cop.x(), 0, 1e-9);
    EXPECT_NEAR(cop.y(), c.cop_y_m, 1e-9);
    EXPECT_NEAR(cop.z(), c.cop_z_m, 1e-9);
    EXPECT_LT((f.X_OP.linear().col(0) + c.n_O).norm(), 1e-12);
  }
}

TEST(PressureFields, TheBottlesWaistGraspPressesTwoPatchesUnderEachPad) {
  expect_fields(make_pet_bottle(), ContactCondition::CC2, 2);
}

TEST(PressureFields, ASphereGraspPressesOnePatchUnderEachPad) {
  expect_fields(make_sphere(0.04), ContactCondition::CC1, 1);
}

}  // namespace
}  // namespace quadgrasp
