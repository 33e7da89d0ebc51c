#include "core/geometry/ray_surfaces.h"

#include <algorithm>

namespace quadgrasp {
namespace {

// f(x) = [x; 1]ᵀ M [x; 1] with M symmetric 4×4, over p = [x², y², z², xy, yz, zx, x, y, z, 1].
Eigen::Matrix4d to_matrix(const QuadricCoefficients& f) {
  Eigen::Matrix4d M;
  M << f[0], f[3] / 2, f[5] / 2, f[6] / 2,  //
      f[3] / 2, f[1], f[4] / 2, f[7] / 2,   //
      f[5] / 2, f[4] / 2, f[2], f[8] / 2,   //
      f[6] / 2, f[7] / 2, f[8] / 2, f[9];
  return M;
}

QuadricCoefficients from_matrix(const Eigen::Matrix4d& M) {
  QuadricCoefficients f;
  f << M(0, 0), M(1, 1), M(2, 2), 2 * M(0, 1), 2 * M(1, 2), 2 * M(0, 2), 2 * M(0, 3), 2 * M(1, 3),
      2 * M(2, 3), M(3, 3);
  return f;
}

}  // namespace

OrientedBox canonical_box(const CanonicalForm& form, double margin_m) {
  OrientedBox box;
  box.R_BS = form.R_CO;
  box.p_SB = form.center;
  box.lo = form.extent_min.array() - margin_m;
  box.hi = form.extent_max.array() + margin_m;
  return box;
}

MeshRaySurface make_mesh_ray_surface(const Mesh& mesh) {
  return {build_triangle_bvh(mesh)};
}

QuadricCoefficients orient_outward(const QuadricCoefficients& f, const Mesh& mesh,
                                   const std::vector<int32_t>& faces) {
  // Σ (area-weighted outward normal) · ∇f at each face's centroid; (b − a) × (c − a) is
  // twice the area times the outward normal, and only the sign matters.
  double agreement = 0;
  for (int32_t k : faces) {
    const Face& face = mesh.faces[k];
    const Eigen::Vector3d &a = mesh.vertices[face[0]], &b = mesh.vertices[face[1]],
                          &c = mesh.vertices[face[2]];
    agreement += (b - a).cross(c - a).dot(gradient(f, (a + b + c) / 3));
  }
  return agreement < 0 ? QuadricCoefficients(-f) : f;
}

QuadricCoefficients expressed_in(const QuadricCoefficients& f_O, const Eigen::Isometry3d& X_OP) {
  // [x_O; 1] = T [x_P; 1], so M_P = Tᵀ M_O T.
  const Eigen::Matrix4d T = X_OP.matrix();
  return from_matrix(T.transpose() * to_matrix(f_O) * T);
}

QuadricRaySurface expressed_in(const QuadricRaySurface& surface_O, const Eigen::Isometry3d& X_OP) {
  const Eigen::Matrix3d R_OP = X_OP.linear();
  const Eigen::Vector3d p_OP = X_OP.translation();
  QuadricRaySurface surface_P;
  surface_P.pieces.reserve(surface_O.pieces.size());
  for (const QuadricPiece& piece : surface_O.pieces) {
    QuadricPiece out;
    out.f = expressed_in(piece.f, X_OP);
    if (piece.box) {
      // u = R_BO·(R_OP p_PQ + p_OP − p_OB) = (R_BO R_OP)·(p_PQ − R_OPᵀ(p_OB − p_OP)).
      OrientedBox box = *piece.box;
      box.R_BS = piece.box->R_BS * R_OP;
      box.p_SB = R_OP.transpose() * (piece.box->p_SB - p_OP);
      out.box = box;
    }
    if (piece.half_space) {
      // n·(R x_P + p) ≥ c  ⇔  (Rᵀn)·x_P ≥ c − n·p.
      out.half_space = HalfSpace{R_OP.transpose() * piece.half_space->n,
                                 piece.half_space->c - piece.half_space->n.dot(p_OP)};
    }
    surface_P.pieces.push_back(std::move(out));
  }
  return surface_P;
}

double ray_entry(const QuadricPiece& piece, const Eigen::Vector3d& p, const Eigen::Vector3d& d) {
  const QuadricCoefficients& f = piece.f;
  // f(p + t d) = A t² + B t + C with A = dᵀQd, B = ∇f(p)·d, C = f(p).
  const double A = f[0] * d.x() * d.x() + f[1] * d.y() * d.y() + f[2] * d.z() * d.z() +
                   f[3] * d.x() * d.y() + f[4] * d.y() * d.z() + f[5] * d.z() * d.x();
  const double B = gradient(f, p).dot(d);
  const double C = evaluate(f, p);
  if (C < 0 && piece.valid(p)) return 0;
  const double t = quadratic_entry(A, B, C);
  if (!(t >= 0) || t == kNoHit) return kNoHit;
  return piece.valid(p + t * d) ? t : kNoHit;
}

void ray_entries_along_x(const QuadricRaySurface& surface_P, double y0, double dy, int n, double z,
                         double* t) {
  std::fill(t, t + n, kNoHit);
  constexpr int kChunk = 64;
  double row[kChunk];
  for (const QuadricPiece& piece : surface_P.pieces) {
    const QuadricCoefficients& f = piece.f;
    const double A = f[0], two_A = 2 * f[0];
    // B and C along the row: B = B0 + B1 y, C = (C2 y + C1) y + C0.
    const double B0 = f[5] * z + f[6], B1 = f[3];
    const double C0 = (f[2] * z + f[8]) * z + f[9], C1 = f[4] * z + f[7], C2 = f[1];
    const bool constrained = piece.box || piece.half_space;
    for (int first = 0; first < n; first += kChunk) {
      const int m = std::min(kChunk, n - first);
      for (int i = 0; i < m; ++i) {
        const double y = y0 + (first + i) * dy;
        const double B = B0 + B1 * y, C = (C2 * y + C1) * y + C0;
        const double disc = B * B - 4 * A * C;
        const double s = std::sqrt(std::max(disc, 0.0));
        // quadratic_entry without branches: one division of selected operands.
        const bool falling = B <= 0;
        const double num = falling ? 2 * C : -(B + s), den = falling ? s - B : two_A;
        double r = num / den;
        r = disc > 0 && den != 0 && r >= 0 ? r : kNoHit;
        row[i] = C < 0 ? 0 : r;
      }
      for (int i = 0; i < m; ++i) {
        double r = row[i];
        // Off the box or behind the half-space (or an invalid origin inside): redo
        // that ray the careful way.
        if (constrained && r != kNoHit && !piece.valid({r, y0 + (first + i) * dy, z}))
          r = ray_entry_along_x(piece, y0 + (first + i) * dy, z);
        t[first + i] = std::min(t[first + i], r);
      }
    }
  }
}

double ray_entry(const QuadricRaySurface& surface, const Eigen::Vector3d& p,
                 const Eigen::Vector3d& d) {
  double best = kNoHit;
  for (const QuadricPiece& piece : surface.pieces) best = std::min(best, ray_entry(piece, p, d));
  return best;
}

double ray_entry(const MeshRaySurface& surface, const Eigen::Vector3d& p_OS,
                 const Eigen::Vector3d& d_O, double t_max) {
  return first_front_hit(surface.bvh, p_OS, d_O, t_max).t;
}

}  // namespace quadgrasp
