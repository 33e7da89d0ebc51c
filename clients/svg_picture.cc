#include "clients/svg_picture.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "core/geometry/triangle_bvh.h"
#include "core/planning/collision_filter.h"

namespace quadgrasp::render {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

struct Rgb {
  double r, g, b;
};

// Distinct colours for the largest clusters (ids are by decreasing size), then hues by
// the golden angle.
Rgb cluster_colour(int32_t id) {
  static const Rgb kPalette[] = {{0.26, 0.52, 0.80}, {0.93, 0.60, 0.20}, {0.36, 0.70, 0.36},
                                 {0.80, 0.33, 0.40}, {0.58, 0.45, 0.78}, {0.55, 0.75, 0.80},
                                 {0.86, 0.78, 0.35}, {0.60, 0.42, 0.32}, {0.90, 0.55, 0.75},
                                 {0.50, 0.55, 0.60}};
  constexpr int n = int(sizeof kPalette / sizeof kPalette[0]);
  if (id >= 0 && id < n) return kPalette[id];
  const double h = std::fmod(id * 0.618033988749895, 1.0) * 6, s = 0.45, v = 0.85;
  const int i = int(h) % 6;
  const double f = h - std::floor(h), p = v * (1 - s), q = v * (1 - s * f),
               t = v * (1 - s * (1 - f));
  switch (i) {
    case 0:
      return {v, t, p};
    case 1:
      return {q, v, p};
    case 2:
      return {p, v, t};
    case 3:
      return {p, q, v};
    case 4:
      return {t, p, v};
    default:
      return {v, p, q};
  }
}

std::string hex(const Rgb& c, double shade) {
  auto byte = [&](double x) {
    return std::clamp(int(std::lround(255 * std::clamp(x * shade, 0.0, 1.0))), 0, 255);
  };
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", byte(c.r), byte(c.g), byte(c.b));
  return buf;
}

// The camera: object points to screen (x right, y down, pixels) and depth (larger =
// nearer).
struct View {
  Vector3d towards_camera, right, up;
  double scale = 1, x0 = 0, y0 = 0;
  Vector2d screen(const Vector3d& p) const {
    return {x0 + scale * p.dot(right), y0 - scale * p.dot(up)};
  }
  double depth(const Vector3d& p) const { return p.dot(towards_camera); }
};

View view_of_grasp(const Eigen::Isometry3d& X_OG) {
  const Vector3d z_up(0, 0, 1);
  // Horizontal parts of the approach (palm -> object) and closing axes.
  auto horizontal = [&](Vector3d v) {
    v -= v.dot(z_up) * z_up;
    return v.norm() > 1e-6 ? Vector3d(v.normalized()) : Vector3d(1, 0, 0);
  };
  const Vector3d back = horizontal(-X_OG.linear().col(2));  // from the object towards the palm
  Vector3d side = X_OG.linear().col(0);
  side -= side.dot(back) * back + side.dot(z_up) * z_up;
  side = side.norm() > 1e-6 ? Vector3d(side.normalized()) : Vector3d(z_up.cross(back));
  const double around = 40 * std::numbers::pi / 180, above = 25 * std::numbers::pi / 180;
  View v;
  const Vector3d horizontal_dir = std::cos(around) * back + std::sin(around) * side;
  v.towards_camera = (std::cos(above) * horizontal_dir + std::sin(above) * z_up).normalized();
  v.right = z_up.cross(v.towards_camera).normalized();
  v.up = v.towards_camera.cross(v.right);
  return v;
}

struct Segment3 {
  Vector3d a, b;
};

// The 12 edges of a box.
std::vector<Segment3> box_edges(const Eigen::Isometry3d& X_OB, const Vector3d& size) {
  std::vector<Vector3d> corners;
  for (int i = 0; i < 8; ++i)
    corners.push_back(X_OB * Vector3d((i & 1 ? 0.5 : -0.5) * size.x(),
                                      (i & 2 ? 0.5 : -0.5) * size.y(),
                                      (i & 4 ? 0.5 : -0.5) * size.z()));
  std::vector<Segment3> edges;
  for (int i = 0; i < 8; ++i)
    for (int bit : {1, 2, 4})
      if (!(i & bit)) edges.push_back({corners[i], corners[i | bit]});
  return edges;
}

// The gripper's outlines, in O.
std::vector<Segment3> gripper_edges(const RenderScene& scene) {
  std::vector<Segment3> edges;
  for (const GripperBox& box : gripper_boxes(scene.gripper, scene.best.width_m))
    for (const Segment3& e : box_edges(scene.best.X_OG * box.X_GB, box.size)) edges.push_back(e);
  return edges;
}

bool hidden(const TriangleBvh& bvh, const Vector3d& p, const Vector3d& towards_camera) {
  return first_front_hit(bvh, p + 1e-5 * towards_camera, towards_camera).face >= 0;
}

// The picture's size in pixels; the caption's band is below the drawing.
struct Canvas {
  double margin_px = 0, caption_px = 72, width_px = 0, height_px = 0;
};

// Scales and centres the view so that the mesh, the gripper and the floor fit, at least
// as wide as the caption needs.
Canvas fit_view(View& view, const RenderScene& scene, const std::vector<Segment3>& edges,
                double size_px) {
  Vector2d lo(1e30, 1e30), hi(-1e30, -1e30);
  auto grow = [&](const Vector3d& p) {
    const Vector2d s(p.dot(view.right), -p.dot(view.up));
    lo = lo.cwiseMin(s);
    hi = hi.cwiseMax(s);
  };
  for (const Vector3d& p : scene.mesh.vertices) grow(p);
  for (const Segment3& e : edges) grow(e.a), grow(e.b);
  for (const Vector3d& p : scene.floor_O) grow(p);
  Canvas canvas;
  canvas.margin_px = 0.06 * size_px;
  const double extent = std::max(hi.x() - lo.x(), hi.y() - lo.y());
  view.scale = (size_px - 2 * canvas.margin_px) / extent;
  const double drawing_px = view.scale * (hi.x() - lo.x());
  canvas.width_px = std::max(drawing_px + 2 * canvas.margin_px, 0.85 * size_px);
  canvas.height_px = view.scale * (hi.y() - lo.y()) + 2 * canvas.margin_px + canvas.caption_px;
  view.x0 = (canvas.width_px - drawing_px) / 2 - view.scale * lo.x();
  view.y0 = canvas.margin_px - view.scale * lo.y();
  return canvas;
}

struct Painted {
  double depth;
  int32_t face;
  double shade;
};

// The triangles facing the camera, flat-shaded, far to near.
std::vector<Painted> paint_order(const Mesh& mesh, const View& view) {
  const Vector3d light = (view.towards_camera + 0.6 * view.up - 0.5 * view.right).normalized();
  std::vector<Painted> painted;
  for (int32_t f = 0; f < int32_t(mesh.faces.size()); ++f) {
    const Vector3d& a = mesh.vertices[mesh.faces[f][0]];
    const Vector3d& b = mesh.vertices[mesh.faces[f][1]];
    const Vector3d& c = mesh.vertices[mesh.faces[f][2]];
    const Vector3d n = (b - a).cross(c - a).normalized();
    if (n.dot(view.towards_camera) <= 0) continue;
    painted.push_back({view.depth((a + b + c) / 3), f, 0.45 + 0.55 * std::max(0.0, n.dot(light))});
  }
  std::sort(painted.begin(), painted.end(),
            [](const Painted& x, const Painted& y) { return x.depth < y.depth; });
  return painted;
}

// "M x y L x y ... Z" through the points.
std::string polygon_path(const View& view, const std::vector<Vector3d>& points) {
  std::string d = "M";
  char buf[64];
  for (size_t k = 0; k < points.size(); ++k) {
    const Vector2d s = view.screen(points[k]);
    std::snprintf(buf, sizeof buf, "%s%.1f %.1f", k ? "L" : "", s.x(), s.y());
    d += buf;
  }
  return d + "Z";
}

void draw_surfaces(std::ostream& svg, const RenderScene& scene, const View& view,
                   const std::vector<Painted>& painted) {
  svg << "<g stroke-width=\"0.6\" stroke-linejoin=\"round\">\n";
  if (!scene.floor_O.empty())
    svg << "<path d=\"" << polygon_path(view, scene.floor_O)
        << "\" fill=\"#e4e4e4\" stroke=\"#c8c8c8\"/>\n";
  const Mesh& mesh = scene.mesh;
  for (const Painted& p : painted) {
    const std::string colour = hex(cluster_colour(scene.cluster_of_face[p.face]), p.shade);
    const auto& face = mesh.faces[p.face];
    svg << "<path d=\""
        << polygon_path(view,
                        {mesh.vertices[face[0]], mesh.vertices[face[1]], mesh.vertices[face[2]]})
        << "\" fill=\"" << colour << "\" stroke=\"" << colour << "\"/>\n";
  }
  svg << "</g>\n";
}

// Gripper edges: judged in 1 mm pieces, drawn in runs of equal visibility (solid where
// seen, dashed where the mesh hides them).
void draw_gripper(std::ostream& svg, const std::vector<Segment3>& edges, const TriangleBvh& bvh,
                  const View& view) {
  std::ostringstream seen, unseen;
  char buf[128];
  for (const Segment3& e : edges) {
    const int pieces = std::max(1, int(std::ceil((e.b - e.a).norm() / 0.001)));
    auto at = [&](int i) { return Vector3d(e.a + (e.b - e.a) * (double(i) / pieces)); };
    int run_start = 0;
    bool run_hidden = hidden(bvh, (at(0) + at(1)) / 2, view.towards_camera);
    for (int i = 1; i <= pieces; ++i) {
      const bool h = i < pieces && hidden(bvh, (at(i) + at(i + 1)) / 2, view.towards_camera);
      if (i < pieces && h == run_hidden) continue;
      const Vector2d sa = view.screen(at(run_start)), sb = view.screen(at(i));
      std::snprintf(buf, sizeof buf, "M%.1f %.1fL%.1f %.1f", sa.x(), sa.y(), sb.x(), sb.y());
      (run_hidden ? unseen : seen) << buf;
      run_start = i;
      run_hidden = h;
    }
  }
  svg << "<path d=\"" << unseen.str()
      << "\" fill=\"none\" stroke=\"#303030\" stroke-opacity=\"0.45\" stroke-width=\"1.2\" "
         "stroke-dasharray=\"4 3\"/>\n"
      << "<path d=\"" << seen.str()
      << "\" fill=\"none\" stroke=\"#202020\" stroke-width=\"1.8\"/>\n";
}

// The pads' contact points, faded where the mesh hides them.
void draw_contacts(std::ostream& svg, const Grasp& best, const TriangleBvh& bvh, const View& view) {
  char buf[256];
  for (const PadContact& c : best.contacts) {
    if (!c.touched) continue;
    const Vector2d s = view.screen(c.p_OC);
    const bool behind = hidden(bvh, c.p_OC + 0.001 * c.n_O, view.towards_camera);
    std::snprintf(buf, sizeof buf,
                  "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"5\" fill=\"#e0202a\" fill-opacity=\"%s\" "
                  "stroke=\"#ffffff\" "
                  "stroke-width=\"1.5\"/>\n",
                  s.x(), s.y(), behind ? "0.5" : "1");
    svg << buf;
  }
}

void draw_caption(std::ostream& svg, const RenderScene& scene, const Canvas& canvas,
                  const std::string& title, double level_m, bool table) {
  const Grasp& best = scene.best;
  const std::string source = best.source ? std::string(to_string(best.source->type)) : "pose";
  char buf[256];
  std::snprintf(buf, sizeof buf, "stability index %.1f mm, width %.1f mm, %s + %s",
                best.stability_index * 1000, best.width_m * 1000,
                std::string(to_string(best.contacts[0].condition)).c_str(),
                std::string(to_string(best.contacts[1].condition)).c_str());
  const std::string lines[3] = {
      title + ": " + std::to_string(scene.mesh.faces.size()) + " faces, " +
          std::to_string(scene.segmentation.levels[scene.level].clusters.size()) + " clusters at " +
          std::to_string(int(std::lround(level_m * 1000))) + " mm" + (table ? ", on a table" : ""),
      "best grasp: " + source + " (level " +
          (best.source ? std::to_string(best.source->level) : "-") + ")",
      buf};
  for (int k = 0; k < 3; ++k) {
    std::snprintf(buf, sizeof buf,
                  "<text x=\"%.0f\" y=\"%.0f\" font-family=\"sans-serif\" font-size=\"14\" "
                  "fill=\"#202020\">",
                  canvas.margin_px, canvas.height_px - canvas.caption_px + 16 + 20 * k);
    svg << buf << lines[k] << "</text>\n";
  }
}

}  // namespace

SvgPicture draw_svg(const RenderScene& scene, double size_px, const std::string& caption_title,
                    double level_m, bool table) {
  View view = view_of_grasp(scene.best.X_OG);
  const std::vector<Segment3> edges = gripper_edges(scene);
  const Canvas canvas = fit_view(view, scene, edges, size_px);
  const std::vector<Painted> painted = paint_order(scene.mesh, view);
  const TriangleBvh bvh = build_triangle_bvh(scene.mesh);

  std::ostringstream svg;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
                "viewBox=\"0 0 %.0f %.0f\">\n",
                canvas.width_px, canvas.height_px, canvas.width_px, canvas.height_px);
  svg << buf << "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
  draw_surfaces(svg, scene, view, painted);
  draw_gripper(svg, edges, bvh, view);
  draw_contacts(svg, scene.best, bvh, view);
  draw_caption(svg, scene, canvas, caption_title, level_m, table);
  svg << "</svg>\n";
  return {svg.str(), painted.size()};
}

}  // namespace quadgrasp::render
