#include "core/mechanics/contact_model.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "core/geometry/grid_rays.h"
#include "core/mechanics/pad_pressure.h"

namespace quadgrasp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A curvature or a slope is "≈ 0" when it changes h by less than this fraction of δ
// across the pressed region; a fit whose rms residual exceeds it is "general".
constexpr double kShapeTolerance = 0.1;

void check_arguments(double width_m, double length_m, double depth_m, const PadSampling& sampling) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(width_m) || !positive(length_m) || !positive(depth_m))
    throw std::invalid_argument("press_pad: pad width, length and closing depth must be positive");
  if (sampling.coarse_spans < 1 || sampling.fine_cells < 1)
    throw std::invalid_argument("press_pad: sample counts must be at least 1");
}

// Least-squares h ≈ c₀ + c₁Y + c₂Z + c₃Y² + c₄YZ + c₅Z² over the pressed cells (h = δ − g),
// Y, Z centred on the centre of pressure and scaled by L for conditioning. The normal
// equations come from sums over every stride-th cell: ~150 samples pin six coefficients.
StressModel classify_stress_model(const PressureGrid& grid, const PressureStats& stats,
                                  double depth_m) {
  if (stats.regions >= 2) return StressModel::hyperbolic_paraboloid;
  const int stride =
      std::max(1, static_cast<int>(std::ceil(std::sqrt(stats.pressed_cells / 150.0))));
  const double L = 0.5 * std::max(grid.ny * grid.dy_m, grid.nz * grid.dz_m);
  double M[6][6] = {}, rhs[6] = {}, hh = 0;
  int n = 0;
  for (int iz = stride / 2; iz < grid.nz; iz += stride) {
    const double Z = (grid.z_at(iz) - stats.cop_z_m) / L;
    for (int iy = stride / 2; iy < grid.ny; iy += stride) {
      const double g = grid.g[static_cast<size_t>(iz) * grid.ny + iy];
      if (!(g > 0)) continue;
      const double Y = (grid.y_at(iy) - stats.cop_y_m) / L, h = depth_m - g;
      const double p[6] = {1, Y, Z, Y * Y, Y * Z, Z * Z};
      for (int i = 0; i < 6; ++i) {
        for (int j = i; j < 6; ++j) M[i][j] += p[i] * p[j];
        rhs[i] += p[i] * h;
      }
      hh += h * h;
      ++n;
    }
  }
  if (n < 12) return StressModel::general;
  Eigen::Matrix<double, 6, 6> A;
  Eigen::Matrix<double, 6, 1> b;
  for (int i = 0; i < 6; ++i) {
    for (int j = i; j < 6; ++j) A(i, j) = A(j, i) = M[i][j];
    b[i] = rhs[i];
  }
  // Samples on one line (a sliver one cell wide) leave the fit underdetermined: no shape.
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(A);
  if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-12)) return StressModel::general;
  const Eigen::Matrix<double, 6, 1> c = ldlt.solve(b);
  if (!c.allFinite()) return StressModel::general;
  // Least squares: Σe² = Σh² − cᵀb.
  const double tolerance = kShapeTolerance * depth_m;
  if (std::sqrt(std::max(0.0, hh - c.dot(b)) / n) > tolerance) return StressModel::general;

  // Half-extent of the region along a direction v: sqrt(3·variance), exact for a
  // uniform spread. h changes by ½ κ ρ² along a principal direction, by |∇|·2ρ along
  // the slope.
  Eigen::Matrix2d cov;
  const double mY = M[0][1] / n, mZ = M[0][2] / n;
  cov << M[0][3] / n - mY * mY, M[0][4] / n - mY * mZ, M[0][4] / n - mY * mZ, M[0][5] / n - mZ * mZ;
  const double cell = 0.5 * stride * std::max(grid.dy_m, grid.dz_m) / L;
  const auto half_extent = [&](const Eigen::Vector2d& v) {
    return std::sqrt(3 * std::max(0.0, v.dot(cov * v))) + cell;
  };
  Eigen::Matrix2d H;  // Hessian of h in (Y, Z)
  H << 2 * c[3], c[4], c[4], 2 * c[5];
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(H);
  const double k_lo = eig.eigenvalues()[0], k_hi = eig.eigenvalues()[1];
  const double r_lo = half_extent(eig.eigenvectors().col(0)),
               r_hi = half_extent(eig.eigenvectors().col(1));
  const bool flat_lo = std::abs(0.5 * k_lo * r_lo * r_lo) < tolerance;
  const bool flat_hi = std::abs(0.5 * k_hi * r_hi * r_hi) < tolerance;
  if (flat_lo && flat_hi) {
    // A tilted flat face presses a wedge, not a uniform block.
    const Eigen::Vector2d slope(c[1], c[2]);
    const double n_slope = slope.norm();
    const double change = n_slope > 0 ? 2 * n_slope * half_extent(slope / n_slope) : 0;
    return change < tolerance ? StressModel::uniform : StressModel::general;
  }
  if (flat_lo) return k_hi > 0 ? StressModel::parabolic_cylinder : StressModel::general;
  if (flat_hi) return k_lo > 0 ? StressModel::parabolic_cylinder : StressModel::general;
  if (k_lo > 0) return StressModel::paraboloid_of_revolution;
  if (k_hi > 0) return StressModel::hyperbolic_paraboloid;
  return StressModel::general;
}

// The first touch near a sample (y, z) with value t, refined over the pad
// [−w/2, w/2] × [−l/2, l/2]: along each axis in turn, a parabola through three samples
// a step apart (shifted inwards at the pad's edge, so a minimum on an edge or a corner
// is found too), three rounds with the steps shrinking 4×: at most 24 rays. Never
// returns more than t; y_m, z_m say where it is.
struct FirstTouch {
  double t_m, y_m, z_m;
};
template <class Cast>
FirstTouch refine_first_touch(const Cast& cast, double w, double l, double y, double z, double t,
                              double hy, double hz) {
  double step[2] = {std::min(hy, w / 2), std::min(hz, l / 2)};
  const double lim[2] = {w / 2, l / 2};
  double at[2] = {y, z};
  for (int round = 0; round < 3; ++round) {
    for (int axis = 0; axis < 2; ++axis) {
      const double h = step[axis];
      const double a = std::clamp(at[axis] - h, -lim[axis], lim[axis] - 2 * h);
      double us[3], ts[3];
      for (int k = 0; k < 3; ++k) {
        us[k] = a + k * h;
        double p[2] = {at[0], at[1]};
        p[axis] = us[k];
        ts[k] = us[k] == at[axis] ? t : cast(p[0], p[1], kInf);
      }
      const double curvature = ts[0] - 2 * ts[1] + ts[2];
      double best_u = at[axis], best_t = t;
      for (int k = 0; k < 3; ++k)
        if (ts[k] < best_t) best_u = us[k], best_t = ts[k];
      if (std::isfinite(curvature) && curvature > 0) {
        // The vertex, allowed a step beyond the samples (a seed from a coarse grid may
        // sit more than a step from the minimum), never off the pad.
        const double u = std::clamp(a + h + h * (ts[0] - ts[2]) / (2 * curvature),
                                    std::max(-lim[axis], a - h), std::min(lim[axis], a + 3 * h));
        double p[2] = {at[0], at[1]};
        p[axis] = u;
        const double tu = cast(p[0], p[1], kInf);
        if (tu < best_t) best_u = u, best_t = tu;
      }
      at[axis] = best_u;
      t = best_t;
    }
    step[0] /= 4;
    step[1] /= 4;
  }
  return {t, at[0], at[1]};
}

// The steps of press(), in the order it takes them. cast(y, z, t_max) is the entry
// distance of the pad ray from (0, y, z)_P along +x_P, or anything ≥ t_max;
// cast.row(y0, dy, n, z, t_max, t) the same for n rays from (0, y0 + i·dy, z)_P.

// The coarse lattice over the whole pad, nodes on its edges and corners too: node (i, j)
// at (−w/2 + i·hy, −l/2 + j·hz), its entry distance at t[j·(cy + 1) + i].
struct CoarseLattice {
  int cy = 0, cz = 0;     // spans along y and z
  double hy = 0, hz = 0;  // node spacing, m
  double t_min_m = kInf;  // the nearest entry over the nodes, at node k_min
  int k_min = -1;         // −1: no ray hits
};
// Only nodes nearer than t_min + δ matter (pressed_nodes_box), and t_min is at most any
// one node's distance: the corners' and the centre's bound the others' rays, which
// lets a mesh caster walk its BVH once for all of them. A node beyond that bound may
// read +inf instead of its distance.
template <class Cast>
CoarseLattice cast_coarse_lattice(const Cast& cast, double w, double l, double depth,
                                  const PadSampling& sampling, std::vector<double>& t) {
  CoarseLattice c;
  const double span = std::max(w, l) / sampling.coarse_spans;
  c.cy = std::max(1, static_cast<int>(std::lround(w / span)));
  c.cz = std::max(1, static_cast<int>(std::lround(l / span)));
  c.hy = w / c.cy, c.hz = l / c.cz;
  t.resize(static_cast<size_t>(c.cy + 1) * (c.cz + 1));
  thread_local std::vector<double> z;
  z.resize(static_cast<size_t>(c.cz + 1));
  for (int j = 0; j <= c.cz; ++j) z[j] = -l / 2 + j * c.hz;
  double bound = kInf;
  for (const auto& [i, j] :
       {std::pair{0, 0}, {c.cy, 0}, {0, c.cz}, {c.cy, c.cz}, {c.cy / 2, c.cz / 2}})
    bound = std::min(bound, cast(-w / 2 + i * c.hy, z[j], kInf));
  cast.rows(-w / 2, c.hy, c.cy + 1, z.data(), c.cz + 1, bound + depth, t.data());
  for (int k = 0; k < static_cast<int>(t.size()); ++k)
    if (t[k] < c.t_min_m) c.t_min_m = t[k], c.k_min = k;
  return c;
}

// A rectangle of the pad plane, pad coordinates (m).
struct PadRectangle {
  double y_lo, y_hi, z_lo, z_hi;
};

// The box of the nodes nearer than t_cut, grown by a span: the region reaches at most a
// span past its outermost pressed node (it is inside {t < t_coarse + δ} since
// t_min ≤ t_coarse).
PadRectangle pressed_nodes_box(const CoarseLattice& c, const std::vector<double>& t, double w,
                               double l, double t_cut) {
  int i0 = c.cy, i1 = 0, j0 = c.cz, j1 = 0;
  for (int j = 0; j <= c.cz; ++j)
    for (int i = 0; i <= c.cy; ++i)
      if (t[static_cast<size_t>(j) * (c.cy + 1) + i] < t_cut) {
        i0 = std::min(i0, i), i1 = std::max(i1, i);
        j0 = std::min(j0, j), j1 = std::max(j1, j);
      }
  return {-w / 2 + std::max(0, i0 - 1) * c.hy, -w / 2 + std::min(c.cy, i1 + 1) * c.hy,
          -l / 2 + std::max(0, j0 - 1) * c.hz, -l / 2 + std::min(c.cz, j1 + 1) * c.hz};
}

// Fine cells: square-ish, about fine_cells of them over the box (at least 4 across it),
// on a lattice that starts at the pad's edges so that the pad's edges are cell edges (s
// jumps there; the midpoint rule does not mind a jump on a cell edge). One more cell on
// each side of the box that is not a pad edge, so that the region's edge never falls in
// the grid's outermost cells (it needs a neighbour beyond to be seen). Sets the grid's
// cells and casts their rays into t (the ray distances; grid.g is left for
// indent()); rays stop at t_far, a further δ past the cut, so the cells just outside
// the region keep a finite (negative) indentation, which places the region's edge
// inside the edge cells. +inf: no contact.
template <class Cast>
void cast_fine_grid(const Cast& cast, double w, double l, const PadRectangle& box, int fine_cells,
                    double t_far, PressureGrid& grid, std::vector<double>& t) {
  const double Ly = box.y_hi - box.y_lo, Lz = box.z_hi - box.z_lo;
  const double side = std::min({std::sqrt(Ly * Lz / fine_cells), Ly / 4, Lz / 4});
  const int My = std::max(1, static_cast<int>(std::lround(w / side)));
  const int Mz = std::max(1, static_cast<int>(std::lround(l / side)));
  const double dy = w / My, dz = l / Mz;
  const int iy0 = std::max(0, static_cast<int>(std::floor((box.y_lo + w / 2) / dy)) - 1);
  const int iy1 = std::min(My, static_cast<int>(std::ceil((box.y_hi + w / 2) / dy)) + 1);
  const int iz0 = std::max(0, static_cast<int>(std::floor((box.z_lo + l / 2) / dz)) - 1);
  const int iz1 = std::min(Mz, static_cast<int>(std::ceil((box.z_hi + l / 2) / dz)) + 1);
  const int ny = iy1 - iy0, nz = iz1 - iz0;
  grid.y0_m = -w / 2 + iy0 * dy, grid.z0_m = -l / 2 + iz0 * dz;
  grid.ny = ny, grid.nz = nz;
  grid.dy_m = dy, grid.dz_m = dz;
  t.resize(static_cast<size_t>(ny) * nz);
  thread_local std::vector<double> z;
  z.resize(static_cast<size_t>(nz));
  for (int iz = 0; iz < nz; ++iz) z[iz] = grid.z_at(iz);
  cast.rows(grid.y_at(0), grid.dy_m, ny, z.data(), nz, t_far, t.data());
  for (double& ti : t)
    if (!(ti < t_far)) ti = kInf;
}

// The index of the nearest finite ray distance, −1 when none is.
int nearest_ray(const std::vector<double>& t) {
  int k_min = -1;
  for (int k = 0; k < static_cast<int>(t.size()); ++k)
    if (k_min < 0 ? t[k] < kInf : t[k] < t[k_min]) k_min = k;
  return k_min;
}

// The grid's indentations from its rays' distances, the pad δ past the first touch at
// t_min: g = δ − (t − t_min), +inf → −inf: no contact.
void indent(PressureGrid& grid, const std::vector<double>& t, double depth, double t_min) {
  grid.g.resize(t.size());
  for (size_t k = 0; k < t.size(); ++k) grid.g[k] = depth - (t[k] - t_min);
}

// A speck or a short sliver (a needle's tip, a thin rib, a sharp edge met end-on) is
// smaller than the box the coarse lattice gave: its few cells resolve neither e_n nor
// the area (one cell has e_n = 0), and one narrower than a cell is not seen at all
// although the pad is δ into it at the first touch. Sample again over the cells that
// are pressed and the first touch, grown by a cell, until enough cells carry it (or
// the passes run out: then it is integrated as it is, a finite speck). An eighth of
// the cells asked for: a region that fills less of its box than that is a speck to the
// grid (the shape fit wants 12 samples, the area's edge a few rows). The finer grid may
// see the surface closer than the first touch did: *t_min follows it.
template <class Cast>
PressureStats resample_small_region(const Cast& cast, double w, double l, double depth,
                                    const PadSampling& sampling, double t_far,
                                    const FirstTouch& touch, PressureGrid& grid,
                                    std::vector<double>& t, double* t_min, PressureStats stats) {
  constexpr int kMaxResamplings = 3;
  const int min_pressed_cells = std::max(16, sampling.fine_cells / 8);
  for (int pass = 0; pass < kMaxResamplings && stats.pressed_cells < min_pressed_cells; ++pass) {
    double lo_y = touch.y_m, hi_y = touch.y_m, lo_z = touch.z_m, hi_z = touch.z_m;
    for (int iz = 0; iz < grid.nz; ++iz)
      for (int iy = 0; iy < grid.ny; ++iy)
        if (grid.g[static_cast<size_t>(iz) * grid.ny + iy] > 0) {
          lo_y = std::min(lo_y, grid.y_at(iy)), hi_y = std::max(hi_y, grid.y_at(iy));
          lo_z = std::min(lo_z, grid.z_at(iz)), hi_z = std::max(hi_z, grid.z_at(iz));
        }
    const double grow_y = 1.5 * grid.dy_m, grow_z = 1.5 * grid.dz_m;
    const PadRectangle box{std::max(-w / 2, lo_y - grow_y), std::min(w / 2, hi_y + grow_y),
                           std::max(-l / 2, lo_z - grow_z), std::min(l / 2, hi_z + grow_z)};
    cast_fine_grid(cast, w, l, box, sampling.fine_cells, t_far, grid, t);
    const int k = nearest_ray(t);
    if (k >= 0) *t_min = std::min(*t_min, t[k]);
    indent(grid, t, depth, *t_min);
    stats = integrate_pressure(grid);
  }
  return stats;
}

// The pressing proper: the coarse lattice finds the first touch and the pressed box,
// a fine grid over the box the indentation; the first touch is refined from the better
// seed of the two, with that grid's spacing as the first step.
template <class Cast>
PadContact press(const Cast& cast, const Eigen::Isometry3d& X_OP, double w, double l, double depth,
                 const PadSampling& sampling, PressureGrid* field = nullptr) {
  PadContact out;
  out.n_O = -X_OP.linear().col(0);

  thread_local std::vector<double> tls_coarse_t;
  const CoarseLattice coarse = cast_coarse_lattice(cast, w, l, depth, sampling, tls_coarse_t);
  if (coarse.k_min < 0) return out;
  const double t_cut = coarse.t_min_m + depth;
  const PadRectangle box = pressed_nodes_box(coarse, tls_coarse_t, w, l, t_cut);

  thread_local PressureGrid tls_grid;
  thread_local std::vector<double> tls_fine_t;
  PressureGrid& grid = tls_grid;
  std::vector<double>& t = tls_fine_t;  // the fine grid's ray distances
  const double t_far = t_cut + depth;
  cast_fine_grid(cast, w, l, box, sampling.fine_cells, t_far, grid, t);
  const int k_fine = nearest_ray(t);
  const FirstTouch touch =
      k_fine >= 0 && t[k_fine] < coarse.t_min_m
          ? refine_first_touch(cast, w, l, grid.y_at(k_fine % grid.ny), grid.z_at(k_fine / grid.ny),
                               t[k_fine], grid.dy_m, grid.dz_m)
          : refine_first_touch(cast, w, l, -w / 2 + (coarse.k_min % (coarse.cy + 1)) * coarse.hy,
                               -l / 2 + (coarse.k_min / (coarse.cy + 1)) * coarse.hz,
                               coarse.t_min_m, coarse.hy, coarse.hz);
  double t_min = touch.t_m;
  indent(grid, t, depth, t_min);
  const PressureStats stats = resample_small_region(cast, w, l, depth, sampling, t_far, touch, grid,
                                                    t, &t_min, integrate_pressure(grid));

  out.touched = true;
  out.first_touch_m = t_min;
  out.force_integral_m3 = stats.force;
  out.e_n = stats.e_n;
  out.area = stats.area;
  out.regions = stats.regions;
  out.condition = stats.regions >= 2 ? ContactCondition::CC2 : ContactCondition::CC1;
  out.cop_y_m = stats.cop_y_m;
  out.cop_z_m = stats.cop_z_m;
  out.p_OC = X_OP * Eigen::Vector3d(t_min, stats.cop_y_m, stats.cop_z_m);
  out.stress_model = stats.force > 0 && sampling.name_stress_model
                         ? classify_stress_model(grid, stats, depth)
                         : StressModel::general;
  if (field) *field = grid;
  return out;
}

// The casters press() takes: a ray along +x_P from (0, y, z)_P, one, a row, or rows
// (t[j·ny + i] from (0, y0 + i·dy, z[j])_P).
template <class Caster>
void cast_rows(const Caster& cast, double y0, double dy, int ny, const double* z, int nz,
               double t_max, double* t) {
  for (int j = 0; j < nz; ++j) cast.row(y0, dy, ny, z[j], t_max, &t[j * ny]);
}

struct QuadricCaster {
  QuadricRaySurface surface_P;  // in the pad frame: every ray is (0, y, z) + t·x̂
  double operator()(double y, double z, double) const { return ray_entry_along_x(surface_P, y, z); }
  void row(double y0, double dy, int n, double z, double, double* t) const {
    ray_entries_along_x(surface_P, y0, dy, n, z, t);
  }
  void rows(double y0, double dy, int ny, const double* z, int nz, double t_max, double* t) const {
    cast_rows(*this, y0, dy, ny, z, nz, t_max, t);
  }
};

// On a mesh, rows of rays are cast together (grid_rays.h: one BVH walk for all when
// t_max bounds them, the same answers as one walk per ray), and the grids of one press
// from one walk: the first (the coarse lattice, to t_min + δ at most) gathers the front
// faces under the whole pad to δ further, which covers the fine grids after it (they
// reach t_min + 2δ, over part of the pad).
struct MeshCaster {
  const MeshRaySurface& surface_O;
  Eigen::Matrix3d R_OP;
  Eigen::Vector3d p_OP;
  double w, l, depth;
  GridRayCandidates& grids;  // cleared for each press
  double operator()(double y, double z, double t_max) const {
    return ray_entry(surface_O, p_OP + y * R_OP.col(1) + z * R_OP.col(2), R_OP.col(0), t_max);
  }
  void row(double y0, double dy, int n, double z, double t_max, double* t) const {
    for (int i = 0; i < n; ++i) t[i] = (*this)(y0 + i * dy, z, t_max);
  }
  void rows(double y0, double dy, int ny, const double* z, int nz, double t_max, double* t) const {
    if (!grids.gathered() && ny > 0 && nz > 0 && t_max < kInf) {
      constexpr double kSide = 1e-6;  // past the pad's edges, against rounding
      const double y1 = y0 + (ny - 1) * dy;
      const Eigen::Vector3d lo(0, std::min({y0, y1, -w / 2}) - kSide,
                               std::min(z[0], -l / 2) - kSide);
      const Eigen::Vector3d hi(t_max + depth, std::max({y0, y1, w / 2}) + kSide,
                               std::max(z[nz - 1], l / 2) + kSide);
      grids.gather(surface_O.bvh, R_OP, p_OP, lo, hi);
    }
    if (grids.gathered())
      grids.cast(y0, dy, ny, z, nz, t_max, t);
    else
      front_hits_on_grid(surface_O.bvh, R_OP, p_OP, y0, dy, ny, z, nz, t_max, t);
  }
};

template <class Ray>  // Ray(p_OS, d_O, t_max) → t
struct FrameCaster {
  const Ray& ray;
  Eigen::Matrix3d R_OP;
  Eigen::Vector3d p_OP;
  double operator()(double y, double z, double t_max) const {
    return ray(p_OP + y * R_OP.col(1) + z * R_OP.col(2), R_OP.col(0), t_max);
  }
  void row(double y0, double dy, int n, double z, double t_max, double* t) const {
    for (int i = 0; i < n; ++i) t[i] = (*this)(y0 + i * dy, z, t_max);
  }
  void rows(double y0, double dy, int ny, const double* z, int nz, double t_max, double* t) const {
    cast_rows(*this, y0, dy, ny, z, nz, t_max, t);
  }
};

}  // namespace

std::string_view to_string(ContactCondition condition) {
  return condition == ContactCondition::CC2 ? "CC2" : "CC1";
}

std::string_view to_string(StressModel model) {
  switch (model) {
    case StressModel::paraboloid_of_revolution:
      return "paraboloid_of_revolution";
    case StressModel::parabolic_cylinder:
      return "parabolic_cylinder";
    case StressModel::hyperbolic_paraboloid:
      return "hyperbolic_paraboloid";
    case StressModel::uniform:
      return "uniform";
    case StressModel::general:
      return "general";
  }
  return "general";
}

PadContact press_pad(const QuadricRaySurface& surface_O, const Eigen::Isometry3d& X_OP,
                     double width_m, double length_m, double closing_depth_m,
                     const PadSampling& sampling, PressureGrid* field) {
  check_arguments(width_m, length_m, closing_depth_m, sampling);
  if (field) *field = {};
  const QuadricCaster cast{expressed_in(surface_O, X_OP)};
  return press(cast, X_OP, width_m, length_m, closing_depth_m, sampling, field);
}

PadContact press_pad(const MeshRaySurface& surface_O, const Eigen::Isometry3d& X_OP, double width_m,
                     double length_m, double closing_depth_m, const PadSampling& sampling,
                     PressureGrid* field) {
  check_arguments(width_m, length_m, closing_depth_m, sampling);
  if (field) *field = {};
  thread_local GridRayCandidates grids;  // a press is not re-entered on one thread
  grids.clear();
  const MeshCaster cast{surface_O,       X_OP.linear(), X_OP.translation(), width_m, length_m,
                        closing_depth_m, grids};
  return press(cast, X_OP, width_m, length_m, closing_depth_m, sampling, field);
}

PadContact press_pad(const RayCaster& ray, const Eigen::Isometry3d& X_OP, double width_m,
                     double length_m, double closing_depth_m, const PadSampling& sampling) {
  check_arguments(width_m, length_m, closing_depth_m, sampling);
  const FrameCaster<RayCaster> cast{ray, X_OP.linear(), X_OP.translation()};
  return press(cast, X_OP, width_m, length_m, closing_depth_m, sampling);
}

}  // namespace quadgrasp
