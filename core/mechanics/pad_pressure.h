// Integrals of a pad's pressure field: normal force, centre of pressure, frictional
// moment about it, eccentricity e_n, pressed area and the number of pressed patches
// (DESIGN §1.5, the paper's eqs. 6-8).
//
// The field is given as the indentation g = δ − h (any sign; the Winkler pressure is
// s = k·max(0, g), reported with k = 1) at the centres of a regular grid of cells over a
// rectangle of the pad plane (pad coordinates y, z, metres). Cells away from the
// pressed region's edge use the midpoint rule plus its leading error term (from the
// neighbours' second differences), for the force, the first moments and the moment
// about the centre of pressure alike. Cells on the edge (g changes sign between
// 4-neighbours) would make the midpoint rule first order in the cell size for the area
// and noisy for the force: there max(0, g) is integrated on 4 × 4 sub-points of the
// local quadratic model of g, and the area fraction is exact for its linear part. On
// smooth fields the errors fall as cell², with small constants (tests/pad_pressure_test.cc).
// A jump of s at the grid's own edges (a pad edge) costs nothing, so callers lay the
// grid's edges on the pad's edges. g = −inf (a ray that missed) is allowed.
//
// r is measured from the centre of pressure, not from the grid's or the pad's centre
// (DESIGN §1.5: a pad touching along one edge resists twisting about that edge only).
//
// Pure functions; integrate_pressure keeps thread_local scratch buffers, so it is
// thread-safe and does not allocate once warmed up.
#pragma once

#include <functional>
#include <vector>

namespace quadgrasp {

struct PressureGrid {
  double y0_m = 0, z0_m = 0;  // lower corner of the rectangle
  double dy_m = 0, dz_m = 0;  // cell size
  int ny = 0, nz = 0;         // cells along y and z
  std::vector<double> g;  // ny·nz indentations δ − h at the cell centres, index iz·ny + iy;
                          // any length unit (the stats below are ratios or carry it);
                          // only ever indentations (a caller keeps ray distances apart)

  double y_at(int iy) const { return y0_m + (iy + 0.5) * dy_m; }
  double z_at(int iz) const { return z0_m + (iz + 0.5) * dz_m; }
};

struct PressureStats {
  double force = 0;                 // ∫∫ max(0, g) dA: unit of g × m²
  double cop_y_m = 0, cop_z_m = 0;  // centre of pressure
  double moment = 0;      // ∫∫ r max(0, g) dA, r from the centre of pressure: unit of g × m³
  double e_n = 0;         // moment / force, m; 0 when nothing is pressed
  double area = 0;        // m², where g > 0
  int pressed_cells = 0;  // cells whose centre has g > 0
  int regions = 0;        // 4-connected patches of pressed cells, not counting specks
                          // under min_region_fraction of the pressed cells
};

// With cell_means, also each cell's mean of max(0, g) as the integration takes it (the
// corrected midpoint value, or the edge cells' sub-point mean; 0 for a cell that carries
// nothing), index iz·ny + iy: their sum times the cell area is the force.
PressureStats integrate_pressure(const PressureGrid& grid, double min_region_fraction = 0.02,
                                 std::vector<double>* cell_means = nullptr);

// g(y, z) sampled at the centres of ny × nz cells over [y_min, y_max] × [z_min, z_max].
PressureGrid sample_indentation(const std::function<double(double y_m, double z_m)>& g,
                                double y_min_m, double y_max_m, double z_min_m, double z_max_m,
                                int ny, int nz);

}  // namespace quadgrasp
