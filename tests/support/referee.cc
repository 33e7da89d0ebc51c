#include "tests/support/referee.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace quadgrasp::testing {
namespace {

RefereePad press(const Mesh& mesh, const Eigen::Isometry3d& X_OG, int k, const GripperParams& g,
                 double cell) {
  // Pad coordinates: depth d along the closing direction from the open pad face,
  // (y, z) across it; the pad's closing direction is -k x_G.
  const Eigen::Vector3d x_G = X_OG.linear().col(0), y_G = X_OG.linear().col(1),
                        z_G = X_OG.linear().col(2);
  const Eigen::Vector3d origin = X_OG * Eigen::Vector3d(k * g.max_opening / 2, 0, 0);
  const Eigen::Vector3d close = -k * x_G;
  const int ny = int(std::ceil(g.pad_width / cell)), nz = int(std::ceil(g.pad_length / cell));
  const double dy = g.pad_width / ny, dz = g.pad_length / nz;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> depth(size_t(ny) * nz, inf);
  for (const Face& f : mesh.faces) {
    Eigen::Vector3d p[3];
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d r = mesh.vertices[f[i]] - origin;
      p[i] = {r.dot(close), r.dot(y_G), r.dot(z_G)};
    }
    // Only faces that face the pad (their outward normal against the closing direction;
    // taken in O, since (close, y, z) is left-handed for one of the pads).
    const Eigen::Vector3d& a = mesh.vertices[f[0]];
    if (!((mesh.vertices[f[1]] - a).cross(mesh.vertices[f[2]] - a).dot(close) < 0)) continue;
    const double ylo = std::min({p[0].y(), p[1].y(), p[2].y()}),
                 yhi = std::max({p[0].y(), p[1].y(), p[2].y()});
    const double zlo = std::min({p[0].z(), p[1].z(), p[2].z()}),
                 zhi = std::max({p[0].z(), p[1].z(), p[2].z()});
    const int iy0 = std::max(0, int(std::floor((ylo + g.pad_width / 2) / dy - 0.5)));
    const int iy1 = std::min(ny - 1, int(std::ceil((yhi + g.pad_width / 2) / dy - 0.5)));
    const int iz0 = std::max(0, int(std::floor((zlo + g.pad_length / 2) / dz - 0.5)));
    const int iz1 = std::min(nz - 1, int(std::ceil((zhi + g.pad_length / 2) / dz - 0.5)));
    const double det = (p[1].y() - p[0].y()) * (p[2].z() - p[0].z()) -
                       (p[2].y() - p[0].y()) * (p[1].z() - p[0].z());
    if (std::abs(det) < 1e-30) continue;
    for (int iz = iz0; iz <= iz1; ++iz)
      for (int iy = iy0; iy <= iy1; ++iy) {
        const double y = -g.pad_width / 2 + (iy + 0.5) * dy,
                     z = -g.pad_length / 2 + (iz + 0.5) * dz;
        const double b1 =
            ((y - p[0].y()) * (p[2].z() - p[0].z()) - (p[2].y() - p[0].y()) * (z - p[0].z())) / det;
        const double b2 =
            ((p[1].y() - p[0].y()) * (z - p[0].z()) - (y - p[0].y()) * (p[1].z() - p[0].z())) / det;
        if (b1 < -1e-12 || b2 < -1e-12 || b1 + b2 > 1 + 1e-12) continue;
        const double d = p[0].x() + b1 * (p[1].x() - p[0].x()) + b2 * (p[2].x() - p[0].x());
        if (d >= 0) depth[size_t(iz) * ny + iy] = std::min(depth[size_t(iz) * ny + iy], d);
      }
  }
  RefereePad pad;
  const double t_min = *std::min_element(depth.begin(), depth.end());
  if (!std::isfinite(t_min)) return pad;
  pad.touched = true;
  pad.first_touch_m = t_min;
  std::vector<double> s(depth.size());
  double force = 0, my = 0, mz = 0;
  int pressed = 0;
  for (int iz = 0; iz < nz; ++iz)
    for (int iy = 0; iy < ny; ++iy) {
      const size_t i = size_t(iz) * ny + iy;
      s[i] = std::max(0.0, g.closing_depth - (depth[i] - t_min));
      if (s[i] <= 0) continue;
      ++pressed;
      force += s[i];
      my += s[i] * (iy + 0.5) * dy;
      mz += s[i] * (iz + 0.5) * dz;
    }
  const double cy = my / force, cz = mz / force;
  double moment = 0;
  for (int iz = 0; iz < nz; ++iz)
    for (int iy = 0; iy < ny; ++iy) {
      const size_t i = size_t(iz) * ny + iy;
      if (s[i] > 0) moment += s[i] * std::hypot((iy + 0.5) * dy - cy, (iz + 0.5) * dz - cz);
    }
  pad.e_n_m = moment / force;
  pad.area_m2 = pressed * dy * dz;
  // Connected patches (4-neighbours), ignoring specks under 2 % of the pressed cells.
  std::vector<int> label(s.size(), -1);
  std::vector<size_t> stack;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] <= 0 || label[i] >= 0) continue;
    int size = 0;
    stack.assign(1, i);
    label[i] = 1;
    while (!stack.empty()) {
      const size_t j = stack.back();
      stack.pop_back();
      ++size;
      const int jy = int(j % ny), jz = int(j / ny);
      const int ny4[4] = {jy - 1, jy + 1, jy, jy}, nz4[4] = {jz, jz, jz - 1, jz + 1};
      for (int q = 0; q < 4; ++q) {
        if (ny4[q] < 0 || ny4[q] >= ny || nz4[q] < 0 || nz4[q] >= nz) continue;
        const size_t m = size_t(nz4[q]) * ny + ny4[q];
        if (s[m] > 0 && label[m] < 0) label[m] = 1, stack.push_back(m);
      }
    }
    if (size >= 0.02 * pressed) ++pad.regions;
  }
  return pad;
}

}  // namespace

RefereeGrasp referee_score(const Mesh& mesh, const Eigen::Isometry3d& X_OG,
                           const GripperParams& gripper, double cell_m) {
  RefereeGrasp r;
  r.contacts[0] = press(mesh, X_OG, 1, gripper, cell_m);
  r.contacts[1] = press(mesh, X_OG, -1, gripper, cell_m);
  r.width_m = gripper.max_opening - r.contacts[0].first_touch_m - r.contacts[1].first_touch_m;
  r.stability_index = gripper.friction * (r.contacts[0].e_n_m + r.contacts[1].e_n_m);
  return r;
}

}  // namespace quadgrasp::testing
