#include "core/geometry/outline_rectangle.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace quadgrasp {
namespace {

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Andrew's monotone chain: the hull's corners counter-clockwise, collinear points left out.
std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y();
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return {};
  std::vector<Eigen::Vector2d> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h.size() >= 3 ? h : std::vector<Eigen::Vector2d>{};
}

// Area of the rectangle around `hull` with sides along (c, s) and (−s, c).
double area_along(const std::vector<Eigen::Vector2d>& hull, double c, double s) {
  double lo_a = 1e300, hi_a = -1e300, lo_b = 1e300, hi_b = -1e300;
  for (const Eigen::Vector2d& q : hull) {
    const double a = c * q.x() + s * q.y(), b = -s * q.x() + c * q.y();
    lo_a = std::min(lo_a, a), hi_a = std::max(hi_a, a);
    lo_b = std::min(lo_b, b), hi_b = std::max(hi_b, b);
  }
  return (hi_a - lo_a) * (hi_b - lo_b);
}

}  // namespace

std::optional<OutlineRectangle> outline_rectangle(const std::vector<Eigen::Vector2d>& points,
                                                  size_t max_hull_points) {
  const std::vector<Eigen::Vector2d> hull = convex_hull(points);
  if (hull.empty() || hull.size() > max_hull_points) return std::nullopt;
  OutlineRectangle best;
  best.axis_area = best.area = area_along(hull, 1, 0);
  for (size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d e = hull[(i + 1) % hull.size()] - hull[i];
    // The edge's direction folded into (−π/4, π/4]: a rectangle's sides repeat every π/2.
    double angle = std::atan2(e.y(), e.x());
    angle -= std::numbers::pi / 2 * std::ceil(angle / (std::numbers::pi / 2) - 0.5);
    if (angle <= -std::numbers::pi / 4) angle += std::numbers::pi / 2;
    const double area = area_along(hull, std::cos(angle), std::sin(angle));
    if (area < best.area) best.area = area, best.angle = angle;
  }
  return best;
}

}  // namespace quadgrasp
