// Tiny meshes and their files in every format the importer reads, written by the tests
// themselves so the importer's tests depend on nothing else of quadgrasp.
//
// Coordinates are float32 (what STL holds and what assimp parses text into); text
// formats print them with %.9g, which reads back to the same float, so every format of
// one TinyMesh imports to the same welded geometry.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

namespace quadgrasp::testing {

struct TinyMesh {
  std::vector<std::array<float, 3>> vertices;
  std::vector<std::array<int, 3>> faces;  // counter-clockwise seen from outside
};

// An axis-aligned box, 8 vertices and 12 faces; not centred, not dyadic sizes.
inline TinyMesh tiny_box() {
  const float x0 = -0.01f, x1 = 0.05f, y0 = 0.02f, y1 = 0.06f, z0 = 0.003f, z1 = 0.103f;
  TinyMesh m;
  m.vertices = {{x0, y0, z0}, {x1, y0, z0}, {x1, y1, z0}, {x0, y1, z0},
                {x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}};
  m.faces = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
             {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  return m;
}

// A closed UV sphere: 2 poles + (rings - 1) * segments vertices, 2 * segments * (rings - 1)
// faces.
inline TinyMesh tiny_sphere(int rings, int segments, float radius = 0.04f) {
  TinyMesh m;
  m.vertices.push_back({0, 0, -radius});
  for (int r = 1; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double theta = std::numbers::pi * r / rings - std::numbers::pi / 2,
                   phi = 2 * std::numbers::pi * s / segments;
      m.vertices.push_back({static_cast<float>(radius * std::cos(theta) * std::cos(phi)),
                            static_cast<float>(radius * std::cos(theta) * std::sin(phi)),
                            static_cast<float>(radius * std::sin(theta))});
    }
  m.vertices.push_back({0, 0, radius});
  const auto at = [&](int r, int s) { return 1 + (r - 1) * segments + (s % segments); };
  const int top = static_cast<int>(m.vertices.size()) - 1;
  for (int s = 0; s < segments; ++s) m.faces.push_back({0, at(1, s + 1), at(1, s)});
  for (int r = 1; r < rings - 1; ++r)
    for (int s = 0; s < segments; ++s) {
      m.faces.push_back({at(r, s), at(r, s + 1), at(r + 1, s + 1)});
      m.faces.push_back({at(r, s), at(r + 1, s + 1), at(r + 1, s)});
    }
  for (int s = 0; s < segments; ++s)
    m.faces.push_back({at(rings - 1, s), at(rings - 1, s + 1), top});
  return m;
}

namespace detail {
inline std::string num(float x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(x));
  return buf;
}
inline void put_u32(std::string& out, uint32_t x) {
  for (int b = 0; b < 4; ++b) out.push_back(static_cast<char>(x >> (8 * b)));
}
inline void put_f32(std::string& out, float x) {
  uint32_t u;
  std::memcpy(&u, &x, 4);
  put_u32(out, u);
}
inline std::string point(const std::array<float, 3>& p) {
  return num(p[0]) + " " + num(p[1]) + " " + num(p[2]);
}
}  // namespace detail

inline std::string binary_stl(const TinyMesh& m) {
  std::string out(80, ' ');
  out.replace(0, 12, "solid binary");  // as many exporters do: not ASCII for all that
  detail::put_u32(out, static_cast<uint32_t>(m.faces.size()));
  for (const auto& f : m.faces) {
    for (int k = 0; k < 3; ++k) detail::put_f32(out, 0.0f);  // normal: unused
    for (int c : f)
      for (int k = 0; k < 3; ++k) detail::put_f32(out, m.vertices[c][k]);
    out += std::string(2, '\0');
  }
  return out;
}

inline std::string ascii_stl(const TinyMesh& m) {
  std::string out = "solid tiny\n";
  for (const auto& f : m.faces) {
    out += "  facet normal 0 0 0\n    outer loop\n";
    for (int c : f) out += "      vertex " + detail::point(m.vertices[c]) + "\n";
    out += "    endloop\n  endfacet\n";
  }
  return out + "endsolid tiny\n";
}

inline std::string obj(const TinyMesh& m, const std::string& preamble = "") {
  std::string out = preamble;
  for (const auto& v : m.vertices) out += "v " + detail::point(v) + "\n";
  for (const auto& f : m.faces)
    out += "f " + std::to_string(f[0] + 1) + " " + std::to_string(f[1] + 1) + " " +
           std::to_string(f[2] + 1) + "\n";
  return out;
}

inline std::string ply_header(const TinyMesh& m, const char* format) {
  return std::string("ply\nformat ") + format + " 1.0\ncomment tiny\nelement vertex " +
         std::to_string(m.vertices.size()) +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
         std::to_string(m.faces.size()) + "\nproperty list uchar int vertex_indices\nend_header\n";
}

inline std::string ascii_ply(const TinyMesh& m) {
  std::string out = ply_header(m, "ascii");
  for (const auto& v : m.vertices) out += detail::point(v) + "\n";
  for (const auto& f : m.faces)
    out += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) +
           "\n";
  return out;
}

inline std::string binary_ply(const TinyMesh& m) {
  std::string out = ply_header(m, "binary_little_endian");
  for (const auto& v : m.vertices)
    for (float x : v) detail::put_f32(out, x);
  for (const auto& f : m.faces) {
    out.push_back(3);
    for (int c : f) detail::put_u32(out, static_cast<uint32_t>(c));
  }
  return out;
}

inline std::string off(const TinyMesh& m) {
  std::string out = "OFF\n# tiny\n" + std::to_string(m.vertices.size()) + " " +
                    std::to_string(m.faces.size()) + " 0\n";
  for (const auto& v : m.vertices) out += detail::point(v) + "\n";
  for (const auto& f : m.faces)
    out += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) +
           "\n";
  return out;
}

// A GLB with one node placing the mesh; `matrix` is the node's column-major 4x4 (as
// glTF stores it), empty for none. `buffer_uri` makes the buffer external (the BIN
// chunk is then left out), to test that the importer reads no other file.
inline std::string glb(const TinyMesh& m, const std::vector<double>& matrix = {},
                       const std::string& buffer_uri = "") {
  std::string bin;
  float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
  for (const auto& v : m.vertices)
    for (int k = 0; k < 3; ++k) {
      detail::put_f32(bin, v[k]);
      lo[k] = std::fmin(lo[k], v[k]);
      hi[k] = std::fmax(hi[k], v[k]);
    }
  const size_t positions = bin.size();
  for (const auto& f : m.faces)
    for (int c : f) detail::put_u32(bin, static_cast<uint32_t>(c));
  std::string node = "{\"mesh\":0";
  if (!matrix.empty()) {
    node += ",\"matrix\":[";
    for (size_t i = 0; i < matrix.size(); ++i) {
      char buf[40];
      std::snprintf(buf, sizeof buf, "%s%.17g", i ? "," : "", matrix[i]);
      node += buf;
    }
    node += "]";
  }
  node += "}";
  const auto vec = [](const float* v) {
    return "[" + detail::num(v[0]) + "," + detail::num(v[1]) + "," + detail::num(v[2]) + "]";
  };
  std::string json =
      "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0]}],"
      "\"nodes\":[" +
      node +
      "],"
      "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"indices\":1,"
      "\"mode\":4}]}],"
      "\"buffers\":[{\"byteLength\":" +
      std::to_string(bin.size()) + (buffer_uri.empty() ? "" : ",\"uri\":\"" + buffer_uri + "\"") +
      "}],"
      "\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":" +
      std::to_string(positions) +
      ",\"target\":34962},{\"buffer\":0,\"byteOffset\":" + std::to_string(positions) +
      ",\"byteLength\":" + std::to_string(bin.size() - positions) +
      ",\"target\":34963}],"
      "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":" +
      std::to_string(m.vertices.size()) + ",\"type\":\"VEC3\",\"min\":" + vec(lo) +
      ",\"max\":" + vec(hi) +
      "},{\"bufferView\":1,\"componentType\":5125,\"count\":" + std::to_string(3 * m.faces.size()) +
      ",\"type\":\"SCALAR\"}]}";
  while (json.size() % 4) json += ' ';
  while (bin.size() % 4) bin += '\0';
  std::string out = "glTF";
  const bool embed = buffer_uri.empty();
  detail::put_u32(out, 2);
  detail::put_u32(out, static_cast<uint32_t>(12 + 8 + json.size() + (embed ? 8 + bin.size() : 0)));
  detail::put_u32(out, static_cast<uint32_t>(json.size()));
  detail::put_u32(out, 0x4E4F534A);  // JSON
  out += json;
  if (embed) {
    detail::put_u32(out, static_cast<uint32_t>(bin.size()));
    detail::put_u32(out, 0x004E4942);  // BIN
    out += bin;
  }
  return out;
}

}  // namespace quadgrasp::testing
