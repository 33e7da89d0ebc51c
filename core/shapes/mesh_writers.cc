// The to_* writers of mesh_generators.h.
//
// Every format carries the same float32 coordinates: text formats print the float
// value with %.9g, which reads back to exactly that float, so one mesh written as STL,
// OBJ, PLY or OFF imports to the same welded geometry (and the same mesh id).
#include <bit>
#include <cinttypes>
#include <cstdio>
#include <string_view>

#include "core/shapes/mesh_generators.h"

namespace quadgrasp {
namespace {

class Writer {
 public:
  explicit Writer(double units_per_metre) : scale_(units_per_metre) {}

  void text(std::string_view s) { out_.append(s); }
  // %.9g: nine significant digits round-trip any float32.
  void number(float x) {
    char buf[32];
    const int n = std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(x));
    out_.append(buf, static_cast<size_t>(n));
  }
  void integer(long long i) { out_.append(std::to_string(i)); }
  void point(const Eigen::Vector3f& p) {
    for (int a = 0; a < 3; ++a) {
      if (a) text(" ");
      number(p[a]);
    }
  }
  // Little-endian whatever the host, as binary STL and binary_little_endian PLY say.
  void u8(uint8_t x) { out_.push_back(static_cast<char>(x)); }
  void u16(uint16_t x) {
    for (int b = 0; b < 2; ++b) out_.push_back(static_cast<char>((x >> (8 * b)) & 0xff));
  }
  void u32(uint32_t x) {
    for (int b = 0; b < 4; ++b) out_.push_back(static_cast<char>((x >> (8 * b)) & 0xff));
  }
  void f32(float x) { u32(std::bit_cast<uint32_t>(x)); }
  void f32(const Eigen::Vector3f& p) {
    for (int a = 0; a < 3; ++a) f32(p[a]);
  }

  Eigen::Vector3f scaled(const Eigen::Vector3d& p_m) const { return (p_m * scale_).cast<float>(); }
  std::string take() { return std::move(out_); }

 private:
  double scale_;
  std::string out_;
};

// Unit normal of the face from the float64 vertices (zero for a degenerate face).
Eigen::Vector3f face_normal(const Mesh& mesh, const Face& f) {
  const Eigen::Vector3d& a = mesh.vertices[f[0]];
  const Eigen::Vector3d n = (mesh.vertices[f[1]] - a).cross(mesh.vertices[f[2]] - a);
  const double length = n.norm();
  if (!(length > 0)) return Eigen::Vector3f::Zero();
  return (n / length).cast<float>();
}

}  // namespace

std::string to_binary_stl(const Mesh& mesh, double units_per_metre) {
  Writer w(units_per_metre);
  // The header must not begin with "solid": readers take that for ASCII STL.
  std::string header = "quadgrasp binary STL";
  header.resize(80, ' ');
  w.text(header);
  w.u32(static_cast<uint32_t>(mesh.faces.size()));
  for (const Face& f : mesh.faces) {
    w.f32(face_normal(mesh, f));
    for (int32_t v : f) w.f32(w.scaled(mesh.vertices[v]));
    w.u16(0);  // attribute byte count
  }
  return w.take();
}

std::string to_ascii_stl(const Mesh& mesh, double units_per_metre) {
  Writer w(units_per_metre);
  w.text("solid quadgrasp\n");
  for (const Face& f : mesh.faces) {
    w.text("facet normal ");
    w.point(face_normal(mesh, f));
    w.text("\n  outer loop\n");
    for (int32_t v : f) {
      w.text("    vertex ");
      w.point(w.scaled(mesh.vertices[v]));
      w.text("\n");
    }
    w.text("  endloop\nendfacet\n");
  }
  w.text("endsolid quadgrasp\n");
  return w.take();
}

std::string to_obj(const Mesh& mesh, double units_per_metre) {
  Writer w(units_per_metre);
  w.text("# quadgrasp\n");
  for (const Eigen::Vector3d& p : mesh.vertices) {
    w.text("v ");
    w.point(w.scaled(p));
    w.text("\n");
  }
  for (const Face& f : mesh.faces) {
    w.text("f");
    for (int32_t v : f) {
      w.text(" ");
      w.integer(v + 1);  // OBJ indices are 1-based
    }
    w.text("\n");
  }
  return w.take();
}

namespace {
std::string ply_header(const Mesh& mesh, std::string_view format) {
  return "ply\nformat " + std::string(format) + " 1.0\ncomment quadgrasp\nelement vertex " +
         std::to_string(mesh.vertices.size()) +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
         std::to_string(mesh.faces.size()) +
         "\nproperty list uchar int vertex_indices\nend_header\n";
}
// ASCII PLY and OFF share their body: "x y z" lines, then "3 i j k" lines (0-based).
void text_vertices_and_faces(Writer& w, const Mesh& mesh) {
  for (const Eigen::Vector3d& p : mesh.vertices) {
    w.point(w.scaled(p));
    w.text("\n");
  }
  for (const Face& f : mesh.faces) {
    w.text("3");
    for (int32_t v : f) {
      w.text(" ");
      w.integer(v);
    }
    w.text("\n");
  }
}

}  // namespace

std::string to_ascii_ply(const Mesh& mesh, double units_per_metre) {
  Writer w(units_per_metre);
  w.text(ply_header(mesh, "ascii"));
  text_vertices_and_faces(w, mesh);
  return w.take();
}

std::string to_binary_ply(const Mesh& mesh, double units_per_metre) {
  Writer w(units_per_metre);
  w.text(ply_header(mesh, "binary_little_endian"));
  for (const Eigen::Vector3d& p : mesh.vertices) w.f32(w.scaled(p));
  for (const Face& f : mesh.faces) {
    w.u8(3);
    for (int32_t v : f) w.u32(static_cast<uint32_t>(v));
  }
  return w.take();
}

std::string to_off(const Mesh& mesh, double units_per_metre) {
  Writer w(units_per_metre);
  w.text("OFF\n" + std::to_string(mesh.vertices.size()) + " " + std::to_string(mesh.faces.size()) +
         " 0\n");
  text_vertices_and_faces(w, mesh);
  return w.take();
}

}  // namespace quadgrasp
