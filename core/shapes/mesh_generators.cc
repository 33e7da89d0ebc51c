// Shapes of the analytic suite. The profiles reproduce ../shared/meshes/analytic
// (measured from its OBJ files: rings of constant z, radius against z) and the
// answers in its truth.json; the tessellation is our own (arc-length rings).
#include "core/shapes/mesh_generators.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace quadgrasp {
namespace {

constexpr double kPi = std::numbers::pi;

// Counts scale with sqrt(resolution) in both directions, so faces scale linearly.
int scaled_count(int base, double resolution, int minimum) {
  if (!(resolution > 0)) throw std::invalid_argument("mesh resolution must be positive");
  return std::max(minimum, static_cast<int>(std::lround(base * std::sqrt(resolution))));
}
int scaled_rings(int base, double resolution) {
  return scaled_count(base, resolution, 4);
}
int scaled_segments(int base, double resolution) {
  return scaled_count(base, resolution, 8);
}

// One piece of the profile between two knots, tabulated densely enough to place rings
// at equal arc length. The samples crowd towards the ends (cosine spacing) because
// that is where a sphere's profile turns vertical at a pole and r(z) is steep.
struct ArcTable {
  std::vector<double> z, s;  // s: arc length from the piece's start, metres

  ArcTable(const std::function<double(double)>& radius, double z0, double z1) {
    constexpr int kSamples = 2048;
    z.resize(kSamples + 1);
    s.resize(kSamples + 1);
    double r_prev = radius(z0);
    z[0] = z0;
    s[0] = 0;
    for (int k = 1; k <= kSamples; ++k) {
      z[k] = k == kSamples ? z1 : z0 + (z1 - z0) * 0.5 * (1 - std::cos(kPi * k / kSamples));
      const double r = radius(z[k]);
      s[k] = s[k - 1] + std::hypot(z[k] - z[k - 1], r - r_prev);
      r_prev = r;
    }
  }
  double length() const { return s.back(); }
  double z_at(double arc) const {
    const auto it = std::upper_bound(s.begin(), s.end(), arc);
    if (it == s.begin()) return z.front();
    if (it == s.end()) return z.back();
    const size_t k = static_cast<size_t>(it - s.begin());
    const double t = (arc - s[k - 1]) / (s[k] - s[k - 1]);
    return z[k - 1] + t * (z[k] - z[k - 1]);
  }
};

// Splits `total` spans over pieces in proportion to their lengths, at least one each
// (largest remainder, so the sum is exactly max(total, pieces)).
std::vector<int> allocate_spans(const std::vector<double>& lengths, int total) {
  const size_t n = lengths.size();
  double sum = 0;
  for (double l : lengths) sum += l;
  std::vector<int> spans(n, 1);
  int left = total - static_cast<int>(n);
  if (left <= 0) return spans;
  std::vector<double> share(n);
  int given = 0;
  for (size_t i = 0; i < n; ++i) {
    share[i] = left * lengths[i] / sum;
    spans[i] += static_cast<int>(share[i]);
    given += static_cast<int>(share[i]);
    share[i] -= std::floor(share[i]);
  }
  std::vector<size_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return share[a] > share[b]; });
  for (size_t i = 0; given < left; ++i, ++given) ++spans[order[i % n]];
  return spans;
}

// Revolves a meridian about z. The meridian runs from the bottom of the closed
// surface to its top along the outside (bottom centre -> cap rim -> side -> top
// rim -> top centre), so stitching every consecutive pair the same way gives outward
// counter-clockwise faces everywhere. A point with r == 0 is a single vertex (pole or
// cap centre) joined by a fan.
Mesh revolve(const std::vector<Eigen::Vector2d>& meridian_rz, int segments) {
  std::vector<double> cos_phi(segments), sin_phi(segments);
  for (int j = 0; j < segments; ++j) {
    cos_phi[j] = std::cos(2 * kPi * j / segments);
    sin_phi[j] = std::sin(2 * kPi * j / segments);
  }
  Mesh mesh;
  std::vector<int32_t> first;  // index of each meridian point's first vertex
  for (const Eigen::Vector2d& rz : meridian_rz) {
    first.push_back(static_cast<int32_t>(mesh.vertices.size()));
    if (rz.x() == 0) {
      mesh.vertices.emplace_back(0, 0, rz.y());
      continue;
    }
    for (int j = 0; j < segments; ++j)
      mesh.vertices.emplace_back(rz.x() * cos_phi[j], rz.x() * sin_phi[j], rz.y());
  }
  for (size_t i = 0; i + 1 < meridian_rz.size(); ++i) {
    const bool a_point = meridian_rz[i].x() == 0, b_point = meridian_rz[i + 1].x() == 0;
    if (a_point && b_point) throw std::invalid_argument("meridian has two points in a row");
    for (int j = 0; j < segments; ++j) {
      const int j1 = (j + 1) % segments;
      const int32_t a = first[i] + (a_point ? 0 : j), a1 = first[i] + (a_point ? 0 : j1);
      const int32_t b = first[i + 1] + (b_point ? 0 : j), b1 = first[i + 1] + (b_point ? 0 : j1);
      if (!a_point) mesh.faces.push_back({a, a1, b1});
      if (!b_point) mesh.faces.push_back({a, b1, b});
    }
  }
  return mesh;
}

// Zero-slope raised-cosine blends between knots (z, r): C¹, with each knot a local
// extremum or the end of a flat run. This is how the shared bottles are shaped: their
// ring radii fit r = r0 + (r1 - r0)(1 - cos(π t))/2 to 1e-6 m.
std::function<double(double)> cosine_blend(std::vector<Eigen::Vector2d> knots_zr) {
  return [knots = std::move(knots_zr)](double z) {
    if (z <= knots.front().x()) return knots.front().y();
    for (size_t k = 1; k < knots.size(); ++k) {
      if (z > knots[k].x()) continue;
      const Eigen::Vector2d &p0 = knots[k - 1], &p1 = knots[k];
      const double t = (z - p0.x()) / (p1.x() - p0.x());
      return p0.y() + (p1.y() - p0.y()) * 0.5 * (1 - std::cos(kPi * t));
    }
    return knots.back().y();
  };
}

RevolutionProfile cosine_blend_profile(const std::vector<Eigen::Vector2d>& knots_zr) {
  RevolutionProfile profile{cosine_blend(knots_zr), knots_zr.front().x(), knots_zr.back().x()};
  for (size_t k = 1; k + 1 < knots_zr.size(); ++k) profile.knots_z.push_back(knots_zr[k].x());
  return profile;
}

double sphere_radius_at(double radius, double dz) {
  return std::sqrt(std::max(0.0, radius * radius - dz * dz));
}

}  // namespace

Mesh make_revolution(const RevolutionProfile& profile, int rings, int segments) {
  const double zb = profile.z_bottom, zt = profile.z_top;
  if (!(zt > zb) || segments < 3 || rings < 1 || !profile.radius)
    throw std::invalid_argument("make_revolution: empty profile range or too few rings");
  std::vector<double> cuts = {zb};
  for (double z : profile.knots_z)
    if (z > zb && z < zt) cuts.push_back(z);
  std::sort(cuts.begin() + 1, cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  cuts.push_back(zt);

  std::vector<ArcTable> pieces;
  std::vector<double> lengths;
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    pieces.emplace_back(profile.radius, cuts[i], cuts[i + 1]);
    lengths.push_back(pieces.back().length());
  }
  const std::vector<int> spans = allocate_spans(lengths, rings);

  // A pole where the radius is zero to round-off, relative to the object's size. Near
  // a pole r = sqrt(2 R dz) magnifies an ulp of z to ~1e-9 R, hence the wide margin.
  const double tiny = 1e-6 * (zt - zb);
  auto end_radius = [&](double z) {
    const double r = profile.radius(z);
    return r <= tiny ? 0.0 : r;
  };
  std::vector<Eigen::Vector2d> side = {{end_radius(zb), zb}};
  double side_length = 0;
  for (size_t p = 0; p < pieces.size(); ++p) {
    side_length += lengths[p];
    for (int i = 1; i < spans[p]; ++i) {
      const double z = pieces[p].z_at(lengths[p] * i / spans[p]);
      side.emplace_back(profile.radius(z), z);
    }
    const double z_end = cuts[p + 1];
    side.emplace_back(p + 1 == pieces.size() ? end_radius(z_end) : profile.radius(z_end), z_end);
  }
  for (size_t i = 1; i + 1 < side.size(); ++i)
    if (!(side[i].x() > 0) || !std::isfinite(side[i].x()))
      throw std::invalid_argument("make_revolution: radius not positive inside the profile");

  // Flat caps: concentric rings at about the side's spacing so the cap triangles are
  // no longer than the side's.
  const double ds = side_length / static_cast<int>(side.size() - 1);
  auto cap_rings = [&](double r) { return std::max(1, static_cast<int>(std::lround(r / ds))); };
  std::vector<Eigen::Vector2d> meridian;
  if (side.front().x() > 0) {
    const int n = cap_rings(side.front().x());
    for (int k = 0; k < n; ++k) meridian.emplace_back(side.front().x() * k / n, zb);
  }
  meridian.insert(meridian.end(), side.begin(), side.end());
  if (side.back().x() > 0) {
    const int n = cap_rings(side.back().x());
    for (int k = n - 1; k >= 0; --k) meridian.emplace_back(side.back().x() * k / n, zt);
  }
  return revolve(meridian, segments);
}

// 40 spans from pole to pole and 64 around, as the shared sphere: 4992 faces. Equal
// arc length on a sphere is equal latitude steps (4.5°).
Mesh make_sphere(double radius_m, double resolution) {
  if (!(radius_m > 0)) throw std::invalid_argument("make_sphere: radius must be positive");
  RevolutionProfile profile{[radius_m](double z) { return sphere_radius_at(radius_m, z); },
                            -radius_m, radius_m};
  return make_revolution(profile, scaled_rings(40, resolution), scaled_segments(64, resolution));
}

// The unit sphere scaled by the radii: rings at equal latitude steps of the
// parameter, as in the shared ellipsoid (4992 faces).
Mesh make_ellipsoid(const Eigen::Vector3d& radii_m, double resolution) {
  if (!(radii_m.minCoeff() > 0))
    throw std::invalid_argument("make_ellipsoid: radii must be positive");
  Mesh mesh = make_sphere(1.0, resolution);
  for (Eigen::Vector3d& p : mesh.vertices) p = p.cwiseProduct(radii_m);
  return mesh;
}

// r = 30 mm, h = 120 mm: 36 spans of 3.33 mm along the side, 9 rings on each cap,
// 64 around: 6784 faces (shared: 40 spans of 3 mm, 6 cap rings, 6528).
Mesh make_cylinder(double radius_m, double height_m, double resolution) {
  if (!(radius_m > 0) || !(height_m > 0))
    throw std::invalid_argument("make_cylinder: radius and height must be positive");
  RevolutionProfile profile{[radius_m](double) { return radius_m; }, -height_m / 2, height_m / 2};
  return make_revolution(profile, scaled_rings(36, resolution), scaled_segments(64, resolution));
}

// r(z) = a sqrt(1 + z²/c²). The shared hourglass is a = 20 mm, c = 30 mm (its ring at
// z = 30 mm has r = 28.284 mm = a√2), capped at |z| = 50 mm (r = 38.87 mm). A knot at
// the waist puts a ring at z = 0. 36 spans, 13 rings on each cap, 64 around: 7808
// faces (shared: 50 spans of 2 mm, 6 cap rings, also 7808).
Mesh make_hourglass(double waist_radius_m, double c_m, double half_height_m, double resolution) {
  if (!(waist_radius_m > 0) || !(c_m > 0) || !(half_height_m > 0))
    throw std::invalid_argument("make_hourglass: sizes must be positive");
  RevolutionProfile profile{
      [=](double z) { return waist_radius_m * std::sqrt(1 + z * z / (c_m * c_m)); },
      -half_height_m,
      half_height_m,
      {0.0}};
  return make_revolution(profile, scaled_rings(36, resolution), scaled_segments(64, resolution));
}

// Cells as square as the sizes allow: the cell edge is chosen so the box has about
// 1728 faces at resolution 1 (the shared box's count; it uses 12 cells per edge
// whatever the edge's length). 60 x 40 x 100 mm -> 11 x 7 x 19 cells, 1676 faces.
Mesh make_box(const Eigen::Vector3d& size_m, double resolution) {
  if (!(size_m.minCoeff() > 0)) throw std::invalid_argument("make_box: sizes must be positive");
  if (!(resolution > 0)) throw std::invalid_argument("mesh resolution must be positive");
  const double area =
      2 * (size_m.x() * size_m.y() + size_m.y() * size_m.z() + size_m.z() * size_m.x());
  const double cell = std::sqrt(2 * area / (1728 * resolution));  // two faces per cell
  std::array<int, 3> n;
  for (int a = 0; a < 3; ++a) n[a] = std::max(1, static_cast<int>(std::lround(size_m[a] / cell)));

  // Vertices live on the integer lattice (i, j, k); a lattice point on several faces
  // gets one index, so the faces share their edge vertices.
  Mesh mesh;
  std::vector<int32_t> index((n[0] + 1) * (n[1] + 1) * (n[2] + 1), -1);
  auto vertex = [&](const std::array<int, 3>& ijk) {
    int32_t& id = index[(ijk[2] * (n[1] + 1) + ijk[1]) * (n[0] + 1) + ijk[0]];
    if (id < 0) {
      id = static_cast<int32_t>(mesh.vertices.size());
      Eigen::Vector3d p;
      for (int a = 0; a < 3; ++a) p[a] = size_m[a] * (static_cast<double>(ijk[a]) / n[a] - 0.5);
      mesh.vertices.push_back(p);
    }
    return id;
  };
  for (int a = 0; a < 3; ++a) {
    // (b, c) follow a cyclically, so e_b x e_c = e_a: a cell (u, v) -> (u+1, v+1) is
    // counter-clockwise seen from +a, and reversed on the -a face.
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    for (int side = 0; side < 2; ++side) {
      for (int u = 0; u < n[b]; ++u) {
        for (int v = 0; v < n[c]; ++v) {
          std::array<int32_t, 4> q;
          const int du[4] = {0, 1, 1, 0}, dv[4] = {0, 0, 1, 1};
          for (int m = 0; m < 4; ++m) {
            std::array<int, 3> ijk;
            ijk[a] = side * n[a];
            ijk[b] = u + du[m];
            ijk[c] = v + dv[m];
            q[m] = vertex(ijk);
          }
          if (side == 1) {
            mesh.faces.push_back({q[0], q[1], q[2]});
            mesh.faces.push_back({q[0], q[2], q[3]});
          } else {
            mesh.faces.push_back({q[0], q[2], q[1]});
            mesh.faces.push_back({q[0], q[3], q[2]});
          }
        }
      }
    }
  }
  return mesh;
}

namespace {

// The neck is a cylinder of radius a between the spheres, as in the shared dumbbell,
// but joined to them by torus fillets of radius rho instead of creases, so the
// surface is smooth (G¹). In the (r, z) half-plane the fillet circle has its centre
// at (a + rho, z_f), touching the neck line r = a at z_f and the sphere circle (centre
// (0, d), radius R) from outside: (a + rho)² + (d - z_f)² = (R + rho)². It meets the
// sphere on the line between the two centres, at z_s = d + R (z_f - d) / (R + rho).
RevolutionProfile dumbbell_profile(double R, double d, double a) {
  if (!(R > 0) || !(d > 0) || !(a > 0) || !(a < R))
    throw std::invalid_argument("make_dumbbell: need 0 < neck radius < sphere radius");
  const double rho = R / 6;  // 5 mm for the 30 mm spheres of the suite
  const double z_f = d - std::sqrt((R + rho) * (R + rho) - (a + rho) * (a + rho));
  if (!(z_f > 0))
    throw std::invalid_argument("make_dumbbell: spheres too close for a neck of that radius");
  const double z_s = d + R * (z_f - d) / (R + rho);
  return {[=](double z) {
            const double u = std::abs(z);
            if (u <= z_f) return a;
            if (u < z_s)
              return a + rho - std::sqrt(std::max(0.0, rho * rho - (u - z_f) * (u - z_f)));
            return sphere_radius_at(R, u - d);
          },
          -(d + R),
          d + R,
          {-z_s, -z_f, 0.0, z_f, z_s}};
}

// The union of the spheres: the larger of the two radii at each z, with a crease where
// the circles cross, z_c = (D² + r1² - r2²) / (2D).
RevolutionProfile snowman_profile(double r1, double r2, double D) {
  if (!(r1 > 0) || !(r2 > 0) || !(D > std::abs(r1 - r2)) || !(D < r1 + r2))
    throw std::invalid_argument("make_snowman: the spheres must cross (|r1 - r2| < D < r1 + r2)");
  const double z_c = (D * D + r1 * r1 - r2 * r2) / (2 * D);
  return {[=](double z) {
            const double lower = std::abs(z) < r1 ? sphere_radius_at(r1, z) : 0.0;
            const double upper = std::abs(z - D) < r2 ? sphere_radius_at(r2, z - D) : 0.0;
            return std::max(lower, upper);
          },
          -r1,
          D + r2,
          {z_c}};
}

}  // namespace

// Shared dumbbell: spheres r = 30 mm at z = ±45 mm (it spans ±75 mm) and a neck
// cylinder r = 12 mm for |z| < 17.5 mm, with creases where they meet. Ours rounds the
// creases with the 5 mm fillets above: straight neck for |z| < 14.41 mm, fillet to
// |z| = 18.78 mm (r = 14.57 mm), then the spheres. Within 1.1 mm of the shared
// profile everywhere (the worst at its crease corners, |z| = 17.5 mm); the fillets add
// 0.1 % volume (240.5 against 240.2 cm³). 88 spans and 64 around: 11136 faces, as the
// shared one.
Mesh make_dumbbell(double sphere_radius_m, double center_offset_m, double neck_radius_m,
                   double resolution) {
  return make_revolution(dumbbell_profile(sphere_radius_m, center_offset_m, neck_radius_m),
                         scaled_rings(88, resolution), scaled_segments(64, resolution));
}

// Shared snowman: r1 = 35 mm at z = 0 and r2 = 26 mm at z = 50 mm (it spans -35 to
// 76 mm), so z_c = 30.49 mm and the crease radius is sqrt(35² - 30.49²) = 17.186 mm,
// as in truth.json. 96 spans and 72 around: 13680 faces, as the shared one.
Mesh make_snowman(double r1_m, double r2_m, double center_distance_m, double resolution) {
  return make_revolution(snowman_profile(r1_m, r2_m, center_distance_m),
                         scaled_rings(96, resolution), scaled_segments(72, resolution));
}

// The shared pet bottle, z from 0 to 230 mm, flat bottom and top (knots z, r in mm):
// body r 34 to z 60; grip waist down to r 28 at z 85 and back to r 34 at z 110;
// body to z 150; shoulder down to the neck r 13 at z 190; neck to z 205; flare to the
// cap r 16 at z 210; cap to z 230.
RevolutionProfile pet_bottle_profile() {
  const double mm = 1e-3;
  return cosine_blend_profile({{0 * mm, 34 * mm},
                               {60 * mm, 34 * mm},
                               {85 * mm, 28 * mm},
                               {110 * mm, 34 * mm},
                               {150 * mm, 34 * mm},
                               {190 * mm, 13 * mm},
                               {205 * mm, 13 * mm},
                               {210 * mm, 16 * mm},
                               {230 * mm, 16 * mm}});
}
WaistTruth pet_bottle_waist() {
  return {0.085, 0.028};
}

// The shared tokkuri, z from 0 to 170 mm, flat foot and lip (knots z, r in mm): foot
// r 30 swelling to the bulb's widest r 45 at z 40; r 35 at z 90 (the bulb's waist
// shoulder); neck r 12 at z 130 narrowing to the throat r 11 at z 150; lip flaring to
// r 17 at z 170.
RevolutionProfile tokkuri_profile() {
  const double mm = 1e-3;
  return cosine_blend_profile({{0 * mm, 30 * mm},
                               {40 * mm, 45 * mm},
                               {90 * mm, 35 * mm},
                               {130 * mm, 12 * mm},
                               {150 * mm, 11 * mm},
                               {170 * mm, 17 * mm}});
}
WaistTruth tokkuri_neck() {
  return {0.150, 0.011};
}

// 72 around as the shared bottles; spans chosen so the total is near their 18864
// faces (they use 120 equal z steps and 6 cap rings; our caps are finer): pet bottle
// 110 spans, 16 + 7 cap rings, 19008 faces; tokkuri 105 spans, 17 + 10, 18864 faces.
Mesh make_pet_bottle(double resolution) {
  return make_revolution(pet_bottle_profile(), scaled_rings(110, resolution),
                         scaled_segments(72, resolution));
}
Mesh make_tokkuri(double resolution) {
  return make_revolution(tokkuri_profile(), scaled_rings(105, resolution),
                         scaled_segments(72, resolution));
}

Mesh transformed(const Mesh& mesh, const Eigen::Isometry3d& X_NO) {
  Mesh out;
  out.vertices.reserve(mesh.vertices.size());
  for (const Eigen::Vector3d& p_OQ : mesh.vertices) out.vertices.push_back(X_NO * p_OQ);
  out.faces = mesh.faces;
  // An Isometry3d may hold a reflection; flip the winding so faces stay outward.
  if (X_NO.linear().determinant() < 0)
    for (Face& f : out.faces) std::swap(f[1], f[2]);
  return out;
}

std::vector<std::pair<std::string, Mesh>> example_meshes() {
  return {{"sphere", make_sphere(0.04)},
          {"ellipsoid", make_ellipsoid({0.05, 0.03, 0.02})},
          {"cylinder", make_cylinder(0.03, 0.12)},
          {"hourglass", make_hourglass(0.02, 0.03, 0.05)},
          {"box", make_box({0.06, 0.04, 0.10})},
          {"dumbbell", make_dumbbell(0.03, 0.045, 0.012)},
          {"snowman", make_snowman(0.035, 0.026, 0.05)},
          {"pet_bottle", make_pet_bottle()},
          {"tokkuri", make_tokkuri()}};
}

}  // namespace quadgrasp
