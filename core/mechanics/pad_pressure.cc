#include "core/mechanics/pad_pressure.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace quadgrasp {
namespace {

inline double square_pos(double x) {
  return x > 0 ? x * x / 2 : 0;
}

// The fraction of a cell where g > 0 for g linear over it, g = g0 + ay·u + az·v with
// u, v uniform on [−1, 1]: P(g0 + ay U + az V > 0). The sum of two uniforms has a
// trapezoidal density, whose distribution function is a second difference of
// max(0, ·)²/2. Exact, unlike counting sub-points.
double linear_fraction(double g0, double ay, double az) {
  ay = std::abs(ay), az = std::abs(az);
  if (ay < az) std::swap(ay, az);
  if (!(ay > 0)) return g0 > 0 ? 1 : 0;
  if (az < 1e-6 * ay) return std::clamp((g0 + ay) / (2 * ay), 0.0, 1.0);
  return std::clamp((square_pos(g0 + ay + az) - square_pos(g0 + ay - az) -
                     square_pos(g0 - ay + az) + square_pos(g0 - ay - az)) /
                        (4 * ay * az),
                    0.0, 1.0);
}

// Changes of g across one cell along a line of cells (cell units: h·g' and h²·g''),
// from the finite neighbours: central where both are there, one-sided at the grid's
// border or next to a ray that missed; 0 where there is nothing to difference.
struct Differences {
  double first = 0, second = 0;
};
inline Differences differences(const double* g, int i, int n, int stride) {
  if (i > 0 && i + 1 < n) {  // the common case, kept short
    const double m = g[(i - 1) * stride], c = g[i * stride], p = g[(i + 1) * stride];
    if (std::isfinite(m) && std::isfinite(p)) return {(p - m) / 2, m - 2 * c + p};
  }
  const auto at = [&](int j) {
    return j >= 0 && j < n && std::isfinite(g[j * stride]) ? &g[j * stride] : nullptr;
  };
  const double c = g[i * stride];
  const double *m = at(i - 1), *p = at(i + 1);
  Differences d;
  if (m && p) {
    d.first = (*p - *m) / 2;
    d.second = *m - 2 * c + *p;
  } else if (p) {
    d.first = *p - c;
    if (const double* pp = at(i + 2)) d.second = c - 2 * *p + *pp;
  } else if (m) {
    d.first = c - *m;
    if (const double* mm = at(i - 2)) d.second = *mm - 2 * *m + c;
  }
  return d;
}

// 4-connected patches of pressed cells by runs: each row's runs of pressed cells are
// joined (union-find) to the overlapping runs of the row below. Returns the patches of
// at least min_cells cells (all specks: one patch, there is contact).
int count_patches(const PressureGrid& grid, int min_cells) {
  struct Run {
    int begin, end;  // [begin, end) columns
  };
  thread_local std::vector<Run> tls_runs;
  thread_local std::vector<int> tls_parent, tls_size;
  std::vector<Run>& runs = tls_runs;
  std::vector<int>&parent = tls_parent, &run_size = tls_size;
  runs.clear();
  parent.clear();
  run_size.clear();
  const auto find = [&](int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  int prev_first = 0, prev_last = 0;  // runs of the previous row: [prev_first, prev_last)
  for (int iz = 0; iz < grid.nz; ++iz) {
    const double* row = grid.g.data() + static_cast<size_t>(iz) * grid.ny;
    const int first = static_cast<int>(runs.size());
    for (int iy = 0; iy < grid.ny;) {
      if (!(row[iy] > 0)) {
        ++iy;
        continue;
      }
      const int begin = iy;
      while (iy < grid.ny && row[iy] > 0) ++iy;
      const int id = static_cast<int>(runs.size());
      runs.push_back({begin, iy});
      parent.push_back(id);
      run_size.push_back(iy - begin);
      for (int p = prev_first; p < prev_last; ++p) {
        if (runs[p].end <= begin || runs[p].begin >= iy) continue;
        const int a = find(p), b = find(id);
        if (a == b) continue;
        parent[b] = a;
        run_size[a] += run_size[b];
      }
    }
    prev_first = first;
    prev_last = static_cast<int>(runs.size());
  }
  int patches = 0;
  for (int k = 0; k < static_cast<int>(runs.size()); ++k)
    if (parent[k] == k && run_size[k] >= min_cells) ++patches;
  return patches == 0 && !runs.empty() ? 1 : patches;
}

}  // namespace

PressureStats integrate_pressure(const PressureGrid& grid, double min_region_fraction,
                                 std::vector<double>* cell_means) {
  PressureStats stats;
  const int ny = grid.ny, nz = grid.nz;
  if (cell_means) cell_means->assign(static_cast<size_t>(ny) * nz, 0.0);
  const double dy_m = grid.dy_m, dz_m = grid.dz_m, cell_area = dy_m * dz_m;
  // The cells that carry pressure (structure of arrays, written by index: no
  // temporaries to copy): mean pressure, the point r is measured to, and the changes
  // of g across the cell for the moment's correction (interior cells; 0 on the edge).
  struct Carriers {
    std::vector<double> w, y, z, gy, gz, interior;
  };
  thread_local Carriers tls_carriers;
  Carriers& cs = tls_carriers;  // one TLS lookup, not one per cell
  for (std::vector<double>* v : {&cs.w, &cs.y, &cs.z, &cs.gy, &cs.gz, &cs.interior})
    v->resize(static_cast<size_t>(ny) * nz);
  int count = 0;
  double sum = 0, sum_y = 0, sum_z = 0, covered = 0;
  int pressed = 0;
  const auto carry = [&](double w, double y, double z, double gy, double gz, bool interior,
                         double fraction) {
    cs.w[count] = w, cs.y[count] = y, cs.z[count] = z;
    cs.gy[count] = gy, cs.gz[count] = gz, cs.interior[count] = interior;
    ++count;
    sum += w;
    // The first moments' own midpoint correction, mean of y·g = y·mean(g) + h_y² g_y/12
    // (gy = h_y g_y; 0 on the edge, where (y, z) is already the sub-points' centroid).
    sum_y += w * y + gy * dy_m * (1.0 / 12);
    sum_z += w * z + gz * dz_m * (1.0 / 12);
    covered += fraction;
  };
  for (int iz = 0; iz < nz; ++iz) {
    const double* row = grid.g.data() + static_cast<size_t>(iz) * ny;
    const double* below = iz > 0 ? row - ny : nullptr;
    const double* above = iz + 1 < nz ? row + ny : nullptr;
    const double z = grid.z_at(iz);
    for (int iy = 0; iy < ny; ++iy) {
      const double g = row[iy];
      const bool in = g > 0;
      const bool inner_cell = iy > 0 && iy + 1 < ny && below && above;
      if (in && inner_cell && row[iy - 1] > 0 && row[iy + 1] > 0 && below[iy] > 0 &&
          above[iy] > 0) {
        // The common case: pressed, and so are its four neighbours. Midpoint rule plus
        // its leading error term: the mean of g over a cell is g + (h_y² g_yy + h_z² g_zz)/24,
        // which makes the interior fourth order.
        ++pressed;
        const double gyy = row[iy - 1] - 2 * g + row[iy + 1], gzz = below[iy] - 2 * g + above[iy];
        const double w = std::max(0.0, g + (gyy + gzz) * (1.0 / 24));
        if (w > 0)
          carry(w, grid.y_at(iy), z, (row[iy + 1] - row[iy - 1]) * 0.5,
                (above[iy] - below[iy]) * 0.5, true, 1);
        if (cell_means) (*cell_means)[static_cast<size_t>(iz) * ny + iy] = w;
        continue;
      }
      // On the edge when a 4-neighbour is on the other side of g = 0.
      const bool edge = (iy > 0 && (row[iy - 1] > 0) != in) ||
                        (iy + 1 < ny && (row[iy + 1] > 0) != in) ||
                        (below && (below[iy] > 0) != in) || (above && (above[iy] > 0) != in);
      if (!in && !edge) continue;
      pressed += in;
      if (!std::isfinite(g)) continue;
      const double y = grid.y_at(iy);
      const Differences dy = differences(row, iy, ny, 1);
      const Differences dz = differences(grid.g.data() + iy, iz, nz, ny);
      if (!edge) {  // pressed, neighbours pressed, but at the grid's border
        const double w = std::max(0.0, g + (dy.second + dz.second) * (1.0 / 24));
        if (w > 0) carry(w, y, z, dy.first, dz.first, true, 1);
        if (cell_means) (*cell_means)[static_cast<size_t>(iz) * ny + iy] = w;
        continue;
      }
      // The edge of the pressed region crosses the cell: max(0, g) has a kink, which
      // the midpoint rule would see only as in or out (first order in the cell size).
      // Integrate the local quadratic model of g on 4 × 4 sub-points instead; four
      // accumulators (one per column) so the sums do not wait on each other.
      constexpr double kSub[4] = {-0.375, -0.125, 0.125, 0.375};
      double w[4] = {}, wu[4] = {}, wv[4] = {};
      for (double v : kSub) {
        const double gv = g + dz.first * v + 0.5 * dz.second * v * v;
        for (int k = 0; k < 4; ++k) {
          const double u = kSub[k];
          // max, not a branch: the sign is a coin toss on the edge.
          const double gl = std::max(0.0, gv + dy.first * u + 0.5 * dy.second * u * u);
          w[k] += gl;
          wu[k] += gl * u;
          wv[k] += gl * v;
        }
      }
      const double w_sum = (w[0] + w[1]) + (w[2] + w[3]);
      if (!(w_sum > 0)) continue;
      const double wu_sum = (wu[0] + wu[1]) + (wu[2] + wu[3]),
                   wv_sum = (wv[0] + wv[1]) + (wv[2] + wv[3]);
      carry(w_sum / 16, y + dy_m * wu_sum / w_sum, z + dz_m * wv_sum / w_sum, 0, 0, false,
            linear_fraction(g, dy.first / 2, dz.first / 2));
      if (cell_means) (*cell_means)[static_cast<size_t>(iz) * ny + iy] = w_sum / 16;
    }
  }
  stats.pressed_cells = pressed;
  if (!(sum > 0)) return stats;
  stats.force = sum * cell_area;
  stats.cop_y_m = sum_y / sum;
  stats.cop_z_m = sum_z / sum;
  stats.area = covered * cell_area;

  // Second pass: the moment needs the centre of pressure. In interior cells r·s gets
  // the midpoint rule's leading error term too: the mean of r s over a cell exceeds
  // r·mean(s) by (h_y²(2 r_y s_y + s r_yy) + h_z²(2 r_z s_z + s r_zz))/24, with
  // r_y = Δy/r, r_yy = Δz²/r³ (and y ↔ z). Skipped within a cell of the centre of
  // pressure, where r has its cone point.
  // 1/r is bounded by 1/near: the correction is off within `near` anyway, and a select by
  // multiplication needs finite operands (0 · inf is NaN). A carrier exactly at the centre
  // of pressure is common, not rare: a speck of one pressed cell, a sliver one cell wide.
  double sum_r = 0;
  const double near2 = dy_m * dy_m + dz_m * dz_m, near = std::sqrt(near2);
  for (int k = 0; k < count; ++k) {
    const double w = cs.w[k], dy = cs.y[k] - stats.cop_y_m, dz = cs.z[k] - stats.cop_z_m;
    const double r2 = dy * dy + dz * dz, r = std::sqrt(r2);
    const double on = cs.interior[k] > 0 && r2 > near2 ? 1.0 : 0.0;  // a select, not a branch
    const double inv_r = 1 / std::max(r, near), inv_r3 = inv_r * inv_r * inv_r;
    sum_r += w * r + on *
                         (2 * inv_r * (dy * cs.gy[k] * dy_m + dz * cs.gz[k] * dz_m) +
                          w * inv_r3 * (dy_m * dy_m * dz * dz + dz_m * dz_m * dy * dy)) *
                         (1.0 / 24);
  }
  stats.moment = sum_r * cell_area;
  stats.e_n = sum_r / sum;
  const int min_cells = std::max(1, static_cast<int>(std::ceil(min_region_fraction * pressed)));
  stats.regions = count_patches(grid, min_cells);
  return stats;
}

PressureGrid sample_indentation(const std::function<double(double, double)>& g, double y_min_m,
                                double y_max_m, double z_min_m, double z_max_m, int ny, int nz) {
  PressureGrid grid;
  grid.y0_m = y_min_m;
  grid.z0_m = z_min_m;
  grid.ny = ny;
  grid.nz = nz;
  grid.dy_m = (y_max_m - y_min_m) / ny;
  grid.dz_m = (z_max_m - z_min_m) / nz;
  grid.g.resize(static_cast<size_t>(ny) * nz);
  for (int iz = 0; iz < nz; ++iz)
    for (int iy = 0; iy < ny; ++iy)
      grid.g[static_cast<size_t>(iz) * ny + iy] = g(grid.y_at(iy), grid.z_at(iz));
  return grid;
}

}  // namespace quadgrasp
