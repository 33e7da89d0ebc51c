// quadgrasp-make-examples DIR: writes the example meshes the project ships
// (clients/meshes/*.stl) as binary STL in metres, z up.
//
// They are the shapes of example_meshes() (core/mesh_generators.h) at a lower
// resolution than its analytic suite, so that each file stays well under 600 KB. The
// sizes are example_meshes()'s: each mesh made here is checked against the one of the
// same name there (same bounding box within 0.5 mm), so the two cannot drift apart.
// The output is deterministic: running it again gives the same bytes.
#include <Eigen/Core>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "core/shapes/mesh_generators.h"

namespace {

using quadgrasp::Mesh;

struct Example {
  const char* name;
  double resolution;  // of the generator; 1 = the analytic suite's face counts
  std::function<Mesh(double resolution)> make;
};

void bbox(const Mesh& mesh, Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  lo = hi = mesh.vertices.at(0);
  for (const Eigen::Vector3d& p : mesh.vertices) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace quadgrasp;
  if (argc != 2) {
    std::cerr << "usage: quadgrasp-make-examples DIR   (writes pet_bottle.stl, tokkuri.stl, ... "
                 "into DIR)\n";
    return 2;
  }
  const std::string dir = argv[1];
  const std::vector<Example> examples = {
      // 0.55, not 0.5: at 0.5 the faceted cap of the bottle fits an ellipsoid whose grasp
      // from above outscores the waist (0.0099 vs 0.0091 m); at 0.55 and above the waist
      // wins (0.0101 m), as on the analytic suite's bottle.
      {"pet_bottle", 0.55, [](double r) { return make_pet_bottle(r); }},
      {"tokkuri", 0.55, [](double r) { return make_tokkuri(r); }},
      {"hourglass", 0.5, [](double r) { return make_hourglass(0.02, 0.03, 0.05, r); }},
      {"box", 1.0,
       [](double r) {
         return make_box({0.06, 0.04, 0.10}, r);
       }},
      {"snowman", 0.5, [](double r) { return make_snowman(0.035, 0.026, 0.05, r); }},
  };
  const auto reference = example_meshes();
  for (const Example& e : examples) {
    const Mesh mesh = e.make(e.resolution);
    const Mesh* ref = nullptr;
    for (const auto& [name, m] : reference)
      if (name == e.name) ref = &m;
    if (ref == nullptr) {
      std::cerr << "quadgrasp-make-examples: example_meshes() has no " << e.name << '\n';
      return 1;
    }
    Eigen::Vector3d lo, hi, ref_lo, ref_hi;
    bbox(mesh, lo, hi);
    bbox(*ref, ref_lo, ref_hi);
    if ((lo - ref_lo).cwiseAbs().maxCoeff() > 5e-4 || (hi - ref_hi).cwiseAbs().maxCoeff() > 5e-4) {
      std::cerr << "quadgrasp-make-examples: " << e.name
                << " differs in size from example_meshes()'s\n";
      return 1;
    }
    const std::string path = dir + "/" + e.name + ".stl";
    const std::string bytes = to_binary_stl(mesh);
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    if (!out.flush()) {
      std::cerr << "quadgrasp-make-examples: cannot write " << path << '\n';
      return 1;
    }
    std::printf("%-32s %6zu faces %8zu bytes  (resolution %.2g)\n", path.c_str(), mesh.faces.size(),
                bytes.size(), e.resolution);
  }
  return 0;
}
