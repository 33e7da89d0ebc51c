// The smallest-area rectangle around a set of points in a plane (2-D, any unit): the
// direction of one of its sides, as an angle. One side of the smallest rectangle lies
// along an edge of the points' convex hull (Freeman and Shapira 1975), so the hull's
// edges are the directions tried.
//
// What it is for: a plane cluster's in-plane axes come from its canonical form, which
// for a square face (or a regular polygon) is degenerate: any two orthogonal directions
// in the plane, often the diagonals. A grasp planned along them comes in at 45° to the
// face's sides. The outline's rectangle gives the sides.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

namespace quadgrasp {

struct OutlineRectangle {
  double angle = 0;      // of a side against the points' x axis, in (-π/4, π/4]
  double area = 0;       // of the smallest rectangle
  double axis_area = 0;  // of the rectangle along the x and y axes (angle 0)
};

// Nullopt for fewer than three points not on one line, or a hull of more than
// max_hull_points corners (a circle's, which no rectangle describes; the caller keeps
// its axes).
std::optional<OutlineRectangle> outline_rectangle(const std::vector<Eigen::Vector2d>& points,
                                                  size_t max_hull_points = 256);

}  // namespace quadgrasp
