// quadgrasp-render-svg MESH OUT.svg [--unit U] [--level METRES] [--size PIXELS] [--table]
//
// A picture of what quadgrasp does, made by its own code: the mesh segmented (core
// segment(), coloured by cluster id at one level, 1 mm by default), the best grasp of
// plan() with its two finger boxes and palm drawn as outlines, and the pads' contact
// points. With --table the object stands on a table (a plane obstacle through its
// lowest point, normal +z), drawn as a grey floor, so that grasps from below are
// rejected as they would be in a real scene. Three steps: the arguments, the scene
// (clients/render_scene.h: import -> segment -> plan), the picture
// (clients/svg_picture.h: view, painting, caption).
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "clients/render_scene.h"
#include "clients/svg_picture.h"
#include "core/common/parse_number.h"

namespace {

using namespace quadgrasp;

struct RenderArgs {
  std::string mesh_path, svg_path;
  ImportOptions import;
  double level_m = 0.001, size_px = 640;
  bool table = false;
};

// Empty on a malformed command line (usage() then says why).
std::optional<RenderArgs> parse_args(int argc, char** argv) {
  RenderArgs args;
  std::vector<std::string> positional;
  std::string unit_name = "m";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--unit" && i + 1 < argc)
      unit_name = argv[++i];
    else if (arg == "--level" && i + 1 < argc)
      args.level_m = parse_double(argv[++i]).value_or(0);
    else if (arg == "--size" && i + 1 < argc)
      args.size_px = parse_double(argv[++i]).value_or(0);
    else if (arg == "--table")
      args.table = true;
    else if (!arg.empty() && arg[0] != '-')
      positional.push_back(arg);
    else
      return std::nullopt;
  }
  if (positional.size() != 2 || !(args.level_m > 0) || !(args.size_px >= 100)) return std::nullopt;
  args.mesh_path = positional[0];
  args.svg_path = positional[1];
  const auto format =
      parse_mesh_format(args.mesh_path.substr(args.mesh_path.find_last_of('.') + 1));
  const auto unit = parse_length_unit(unit_name);
  if (!format || !unit) return std::nullopt;
  args.import.format = *format;
  args.import.unit = *unit;
  return args;
}

int usage() {
  std::cerr << "usage: quadgrasp-render-svg MESH OUT.svg [--unit m|cm|mm|in] [--level METRES] "
               "[--size PIXELS] "
               "[--table]\n";
  return 2;
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::trunc);
  out << text;
  if (!out.flush()) throw std::runtime_error(path + ": cannot write");
}

}  // namespace

int main(int argc, char** argv) {
  const std::optional<RenderArgs> args = parse_args(argc, argv);
  if (!args) return usage();
  try {
    const render::RenderScene scene =
        render::plan_render_scene(args->mesh_path, args->import, args->level_m, args->table);
    const std::string title = args->mesh_path.substr(args->mesh_path.find_last_of('/') + 1);
    const render::SvgPicture picture =
        render::draw_svg(scene, args->size_px, title, args->level_m, args->table);
    write_file(args->svg_path, picture.svg);
    std::printf("%s: %zu of %zu triangles drawn, %zu clusters at %g m, best grasp index %.4f m\n",
                args->svg_path.c_str(), picture.triangles_drawn, scene.mesh.faces.size(),
                scene.segmentation.levels[scene.level].clusters.size(), args->level_m,
                scene.best.stability_index);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "quadgrasp-render-svg: " << e.what() << '\n';
    return 1;
  }
}
