// quadgrasp-render-svg MESH OUT.svg [--unit U] [--level METRES] [--size PIXELS] [--table]
//
// A picture of what quadgrasp does, made by its own code: the mesh segmented (core
// segment(), coloured by cluster id at one level, 1 mm by default), the best grasp of
// plan() with its two finger boxes and palm (gripper_boxes(), in G, placed by X_OG)
// drawn as outlines, and the pads' contact points. With --table the object stands on a
// table (a plane obstacle through its lowest point, normal +z), drawn as a grey floor,
// so that grasps from below are rejected as they would be in a real scene.
//
// Orthographic 3/4 view chosen from the grasp: the camera looks at the object from the
// palm's side, 40° around the approach axis towards the closing axis and 25° above the
// horizontal, so both fingers and the palm stand beside or in front of the object.
// Triangles facing away are culled; the rest are flat-shaded and painted far to near
// (painter's algorithm, by centroid depth; exact for a convex-ish closed surface, and
// the ones that overlap wrongly are hidden by nearer ones anyway). Gripper edges are
// drawn over the mesh, solid where a ray towards the camera is free and dashed where
// the mesh hides them (first_front_hit on the mesh's BVH).
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "core/common/parse_number.h"
#include "core/geometry/triangle_bvh.h"
#include "core/import/mesh_import.h"
#include "core/planning/collision_filter.h"
#include "core/planning/planner.h"
#include "core/segmentation/segmentation.h"

namespace {

using namespace quadgrasp;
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

// The camera: world points to screen (x right, y down, pixels) and depth (larger = nearer).
struct View {
  Vector3d towards_camera, right, up;
  double scale = 1, x0 = 0, y0 = 0;
  Eigen::Vector2d screen(const Vector3d& p) const {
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

bool hidden(const TriangleBvh& bvh, const Vector3d& p, const Vector3d& towards_camera) {
  return first_front_hit(bvh, p + 1e-5 * towards_camera, towards_camera).face >= 0;
}

int usage() {
  std::cerr << "usage: quadgrasp-render-svg MESH OUT.svg [--unit m|cm|mm|in] [--level METRES] "
               "[--size PIXELS] "
               "[--table]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> positional;
  std::string unit_name = "m";
  double level_m = 0.001, size_px = 640;
  bool table = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--unit" && i + 1 < argc)
      unit_name = argv[++i];
    else if (arg == "--level" && i + 1 < argc)
      level_m = parse_double(argv[++i]).value_or(0);
    else if (arg == "--size" && i + 1 < argc)
      size_px = parse_double(argv[++i]).value_or(0);
    else if (arg == "--table")
      table = true;
    else if (!arg.empty() && arg[0] != '-')
      positional.push_back(arg);
    else
      return usage();
  }
  if (positional.size() != 2 || !(level_m > 0) || !(size_px >= 100)) return usage();
  const std::string& mesh_path = positional[0];
  const std::string& svg_path = positional[1];

  try {
    ImportOptions import_options;
    const auto format = parse_mesh_format(mesh_path.substr(mesh_path.find_last_of('.') + 1));
    const auto unit = parse_length_unit(unit_name);
    if (!format || !unit) return usage();
    import_options.format = *format;
    import_options.unit = *unit;
    std::ifstream in(mesh_path, std::ios::binary);
    if (!in) throw std::runtime_error(mesh_path + ": cannot open");
    std::stringstream bytes;
    bytes << in.rdbuf();
    const ImportedMesh imported = import_mesh(bytes.str(), import_options);
    const Mesh& mesh = imported.mesh;

    SegmentationOptions seg_options;
    if (std::find(seg_options.levels_m.begin(), seg_options.levels_m.end(), level_m) ==
        seg_options.levels_m.end()) {
      seg_options.levels_m.push_back(level_m);
      std::sort(seg_options.levels_m.begin(), seg_options.levels_m.end());
    }
    const Segmentation segmentation = segment(mesh, seg_options);
    const size_t level =
        size_t(std::find(seg_options.levels_m.begin(), seg_options.levels_m.end(), level_m) -
               seg_options.levels_m.begin());
    const PlanningContext context = make_planning_context(mesh, segmentation);
    PlanOptions plan_options;
    Eigen::Vector3d lo_O = mesh.vertices.at(0), hi_O = lo_O;
    for (const Vector3d& p : mesh.vertices) lo_O = lo_O.cwiseMin(p), hi_O = hi_O.cwiseMax(p);
    // The floor drawn for --table: the footprint, grown by half its size on each side.
    std::vector<Vector3d> floor;
    if (table) {
      plan_options.scene.obstacles.push_back(
          ObstaclePlane{Vector3d(0, 0, lo_O.z()), Vector3d::UnitZ()});
      const Vector3d c = (lo_O + hi_O) / 2, half = (hi_O - lo_O).cwiseMax(0.02);
      const int corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
      for (const auto& k : corners)
        floor.push_back(Vector3d(c.x() + k[0] * half.x(), c.y() + k[1] * half.y(), lo_O.z()));
    }
    ThreadPool pool(2);
    const PlanResult result = run_in_pool(pool, [&] { return plan(context, plan_options, &pool); });
    if (result.grasps.empty())
      throw std::runtime_error("the planner found no grasp on " + mesh_path);
    const Grasp& best = result.grasps.front();

    View view = view_of_grasp(best.X_OG);
    const TriangleBvh bvh = build_triangle_bvh(mesh);

    // Gripper outlines, in O.
    std::vector<Segment3> edges;
    for (const GripperBox& box : gripper_boxes(plan_options.gripper, best.width_m))
      for (const Segment3& e : box_edges(best.X_OG * box.X_GB, box.size)) edges.push_back(e);

    // Fit everything into the picture.
    Eigen::Vector2d lo(1e30, 1e30), hi(-1e30, -1e30);
    auto grow = [&](const Vector3d& p) {
      const Eigen::Vector2d s(p.dot(view.right), -p.dot(view.up));
      lo = lo.cwiseMin(s);
      hi = hi.cwiseMax(s);
    };
    for (const Vector3d& p : mesh.vertices) grow(p);
    for (const Segment3& e : edges) grow(e.a), grow(e.b);
    for (const Vector3d& p : floor) grow(p);
    const double margin = 0.06 * size_px, caption_px = 72;
    const double extent = std::max(hi.x() - lo.x(), hi.y() - lo.y());
    view.scale = (size_px - 2 * margin) / extent;
    // At least wide enough for the caption; the drawing centred.
    const double drawing_px = view.scale * (hi.x() - lo.x());
    const double width_px = std::max(drawing_px + 2 * margin, 0.85 * size_px);
    const double height_px = view.scale * (hi.y() - lo.y()) + 2 * margin + caption_px;
    view.x0 = (width_px - drawing_px) / 2 - view.scale * lo.x();
    view.y0 = margin - view.scale * lo.y();

    // Visible triangles, far to near.
    const Vector3d light = (view.towards_camera + 0.6 * view.up - 0.5 * view.right).normalized();
    struct Painted {
      double depth;
      int32_t face;
      double shade;
    };
    std::vector<Painted> painted;
    for (int32_t f = 0; f < int32_t(mesh.faces.size()); ++f) {
      const Vector3d& a = mesh.vertices[mesh.faces[f][0]];
      const Vector3d& b = mesh.vertices[mesh.faces[f][1]];
      const Vector3d& c = mesh.vertices[mesh.faces[f][2]];
      const Vector3d n = (b - a).cross(c - a).normalized();
      if (n.dot(view.towards_camera) <= 0) continue;
      painted.push_back(
          {view.depth((a + b + c) / 3), f, 0.45 + 0.55 * std::max(0.0, n.dot(light))});
    }
    std::sort(painted.begin(), painted.end(),
              [](const Painted& x, const Painted& y) { return x.depth < y.depth; });

    std::ostringstream svg;
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
                  "viewBox=\"0 0 %.0f %.0f\">\n",
                  width_px, height_px, width_px, height_px);
    svg << buf << "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n"
        << "<g stroke-width=\"0.6\" stroke-linejoin=\"round\">\n";
    if (!floor.empty()) {
      svg << "<path d=\"M";
      for (size_t k = 0; k < floor.size(); ++k) {
        const Eigen::Vector2d s = view.screen(floor[k]);
        std::snprintf(buf, sizeof buf, "%s%.1f %.1f", k ? "L" : "", s.x(), s.y());
        svg << buf;
      }
      svg << "Z\" fill=\"#e4e4e4\" stroke=\"#c8c8c8\"/>\n";
    }
    const auto& cluster_of_face = context.cluster_of_face.at(level);
    for (const Painted& p : painted) {
      const std::string colour = hex(cluster_colour(cluster_of_face[p.face]), p.shade);
      svg << "<path d=\"M";
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector2d s = view.screen(mesh.vertices[mesh.faces[p.face][k]]);
        std::snprintf(buf, sizeof buf, "%s%.1f %.1f", k ? "L" : "", s.x(), s.y());
        svg << buf;
      }
      svg << "Z\" fill=\"" << colour << "\" stroke=\"" << colour << "\"/>\n";
    }
    svg << "</g>\n";

    // Gripper edges: judged in 1 mm pieces, drawn in runs of equal visibility (solid
    // where seen, dashed where the mesh hides them).
    std::ostringstream seen, unseen;
    for (const Segment3& e : edges) {
      const int pieces = std::max(1, int(std::ceil((e.b - e.a).norm() / 0.001)));
      auto at = [&](int i) { return Vector3d(e.a + (e.b - e.a) * (double(i) / pieces)); };
      int run_start = 0;
      bool run_hidden = hidden(bvh, (at(0) + at(1)) / 2, view.towards_camera);
      for (int i = 1; i <= pieces; ++i) {
        const bool h = i < pieces && hidden(bvh, (at(i) + at(i + 1)) / 2, view.towards_camera);
        if (i < pieces && h == run_hidden) continue;
        const Eigen::Vector2d sa = view.screen(at(run_start)), sb = view.screen(at(i));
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

    for (const PadContact& c : best.contacts) {
      if (!c.touched) continue;
      const Eigen::Vector2d s = view.screen(c.p_OC);
      const bool behind = hidden(bvh, c.p_OC + 0.001 * c.n_O, view.towards_camera);
      std::snprintf(buf, sizeof buf,
                    "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"5\" fill=\"#e0202a\" fill-opacity=\"%s\" "
                    "stroke=\"#ffffff\" "
                    "stroke-width=\"1.5\"/>\n",
                    s.x(), s.y(), behind ? "0.5" : "1");
      svg << buf;
    }

    const std::string name = mesh_path.substr(mesh_path.find_last_of('/') + 1);
    const auto& clusters = segmentation.levels[level].clusters;
    const std::string source = best.source ? std::string(to_string(best.source->type)) : "pose";
    const std::string lines[3] = {
        name + ": " + std::to_string(mesh.faces.size()) + " faces, " +
            std::to_string(clusters.size()) + " clusters at " +
            std::to_string(int(std::lround(level_m * 1000))) + " mm" +
            (table ? ", on a table" : ""),
        "best grasp: " + source + " (level " +
            (best.source ? std::to_string(best.source->level) : "-") + ")",
        [&] {
          std::snprintf(buf, sizeof buf, "stability index %.1f mm, width %.1f mm, %s + %s",
                        best.stability_index * 1000, best.width_m * 1000,
                        std::string(to_string(best.contacts[0].condition)).c_str(),
                        std::string(to_string(best.contacts[1].condition)).c_str());
          return std::string(buf);
        }()};
    for (int k = 0; k < 3; ++k) {
      std::snprintf(buf, sizeof buf,
                    "<text x=\"%.0f\" y=\"%.0f\" font-family=\"sans-serif\" font-size=\"14\" "
                    "fill=\"#202020\">",
                    margin, height_px - caption_px + 16 + 20 * k);
      svg << buf << lines[k] << "</text>\n";
    }
    svg << "</svg>\n";

    std::ofstream out(svg_path, std::ios::trunc);
    out << svg.str();
    if (!out.flush()) throw std::runtime_error(svg_path + ": cannot write");
    std::printf("%s: %zu of %zu triangles drawn, %zu clusters at %g m, best grasp index %.4f m\n",
                svg_path.c_str(), painted.size(), mesh.faces.size(), clusters.size(), level_m,
                best.stability_index);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "quadgrasp-render-svg: " << e.what() << '\n';
    return 1;
  }
}
