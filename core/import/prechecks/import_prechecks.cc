// precheck_mesh_bytes() and the STL and GLB checks: see import_prechecks.h.
#include "core/import/prechecks/import_prechecks.h"

#include <cstring>
#include <string>

#include "core/common/errors.h"
#include "core/import/prechecks/import_text.h"

namespace quadgrasp {
namespace {

using namespace import_text;

uint32_t le32(const char* p) {
  const auto* u = reinterpret_cast<const unsigned char*>(p);
  return uint32_t{u[0]} | uint32_t{u[1]} << 8 | uint32_t{u[2]} << 16 | uint32_t{u[3]} << 24;
}

// Whitespace-separated tokens over a whole text, with line numbers for messages.
class Cursor {
 public:
  explicit Cursor(std::string_view text) : s_(text) {}
  std::string_view token() {
    while (pos_ < s_.size() && is_space(s_[pos_])) line_ += s_[pos_++] == '\n';
    const size_t start = pos_;
    while (pos_ < s_.size() && !is_space(s_[pos_])) ++pos_;
    return s_.substr(start, pos_ - start);
  }
  std::string_view rest_of_line() {
    const size_t start = pos_;
    while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
    return s_.substr(start, pos_ - start);
  }
  size_t line() const { return line_; }

 private:
  std::string_view s_;
  size_t pos_ = 0;
  size_t line_ = 1;
};

bool starts_with_solid(std::string_view bytes) {
  size_t i = 0;
  while (i < bytes.size() && is_space(bytes[i])) ++i;
  return bytes.substr(i, 5) == "solid";
}

// A binary STL header may begin with "solid" too (many exporters write one); text
// does not contain NUL or bytes >= 128 in its first line.
bool looks_like_text(std::string_view bytes) {
  for (size_t i = 0; i < bytes.size() && i < 512; ++i) {
    const auto c = static_cast<unsigned char>(bytes[i]);
    if (c == 0 || c >= 128) return false;
  }
  return true;
}

void precheck_ascii_stl(std::string_view bytes, const ImportLimits& limits, AssimpNumberFix* fix) {
  refuse_nul(bytes, "ASCII STL");
  Cursor in(bytes);
  size_t facets = 0;
  const auto where = [&] { return "ASCII STL line " + std::to_string(in.line()) + ": "; };
  const auto truncated = [&] {
    malformed("ASCII STL ends in the middle of facet " + std::to_string(facets + 1) + " (line " +
              std::to_string(in.line()) + "): the file is truncated");
  };
  const auto expect = [&](std::string_view word) {
    const std::string_view t = in.token();
    if (t.empty()) truncated();
    if (t != word) malformed(where() + "expected '" + std::string(word) + "', found " + quoted(t));
  };
  for (bool first = true;; first = false) {
    const std::string_view t = in.token();
    if (t.empty() && !first) break;
    if (t != "solid") malformed(where() + "expected 'solid', found " + quoted(t));
    // assimp takes the first word as the name and refuses 1024 characters or more.
    Tokens name(in.rest_of_line());
    if (name.next().size() >= 1024) malformed(where() + "the solid's name is too long");
    for (;;) {
      const std::string_view k = in.token();
      if (k.empty())
        malformed("ASCII STL ends without 'endsolid' after " + std::to_string(facets) +
                  " facets: the file is truncated");
      if (k == "endsolid") {
        in.rest_of_line();
        break;
      }
      if (k != "facet") malformed(where() + "expected 'facet' or 'endsolid', found " + quoted(k));
      expect("normal");
      for (int a = 0; a < 3; ++a)  // normals are not used: any token will do
        if (in.token().empty()) truncated();
      expect("outer");
      expect("loop");
      for (int v = 0; v < 3; ++v) {
        expect("vertex");
        std::string_view xyz[3];
        for (std::string_view& x : xyz) {
          x = in.token();
          if (x.empty()) truncated();
          if (!parse_real(x)) malformed(where() + quoted(x) + " is not a number");
        }
        if (fix) fix->add_vertex(xyz[0], xyz[1], xyz[2]);
      }
      expect("endloop");
      expect("endfacet");
      if (++facets > limits.max_faces)
        throw InputError(InputErrorKind::too_large, "the ASCII STL has more than " +
                                                        std::to_string(limits.max_faces) +
                                                        " facets (the limit)");
    }
  }
  if (facets == 0) malformed("the ASCII STL has no facets");
}

// A compressed file or an archive sent as it is: said so, rather than "truncated" or
// "not a PLY". (A binary STL's 80-byte header may begin with anything: precheck_stl()
// asks only once the file is not a well-formed STL.)
void refuse_archive(std::string_view bytes) {
  if (bytes.starts_with("\x1f\x8b"))
    malformed(
        "the input is gzip-compressed (it starts with 1f 8b): send the mesh file "
        "uncompressed");
  if (bytes.starts_with("PK\x03\x04"))
    malformed("the input is a zip archive (it starts with PK): send the mesh file itself");
}

}  // namespace

void precheck_stl(std::string_view bytes, const ImportLimits& limits, AssimpNumberFix* fix) {
  if (bytes.size() >= 84) {
    const uint64_t n = le32(bytes.data() + 80);
    if (84 + 50 * n == bytes.size()) {
      if (n == 0) malformed("the binary STL declares no triangles");
      if (n > limits.max_faces)
        throw InputError(InputErrorKind::too_large, "the binary STL has " + std::to_string(n) +
                                                        " triangles; the limit is " +
                                                        std::to_string(limits.max_faces));
      return;
    }
  }
  if (starts_with_solid(bytes) && looks_like_text(bytes))
    return precheck_ascii_stl(bytes, limits, fix);
  refuse_archive(bytes);
  if (bytes.size() < 84)
    malformed("not an STL file: " + std::to_string(bytes.size()) +
              " bytes, neither ASCII (\"solid ...\") nor binary (84 bytes or more)");
  const uint64_t n = le32(bytes.data() + 80);
  malformed("the binary STL declares " + std::to_string(n) + " triangles, which take 84 + 50 * " +
            std::to_string(n) + " = " + std::to_string(84 + 50 * n) + " bytes, but it has " +
            std::to_string(bytes.size()) + ": it is truncated or not an STL file");
}

void precheck_glb(std::string_view bytes, const ImportLimits&) {
  if (bytes.size() < 12 || bytes.substr(0, 4) != "glTF")
    malformed(
        "not a GLB (binary glTF) file: it does not start with 'glTF' (a .gltf JSON file "
        "with separate buffers cannot be read from one request; send .glb)");
  const uint32_t version = le32(bytes.data() + 4), length = le32(bytes.data() + 8);
  if (version != 2)
    malformed("GLB version " + std::to_string(version) + " is not supported (only glTF 2.0)");
  if (length != bytes.size())
    malformed("the GLB header says " + std::to_string(length) + " bytes, but there are " +
              std::to_string(bytes.size()) + ": the file is truncated or padded");
  // Chunks: uint32 length, uint32 type, data; they must tile the rest exactly.
  size_t at = 12;
  for (int chunk = 0; at < bytes.size(); ++chunk) {
    if (bytes.size() - at < 8) malformed("the GLB ends inside a chunk header");
    const uint64_t n = le32(bytes.data() + at);
    const uint32_t type = le32(bytes.data() + at + 4);
    if (chunk == 0 && type != 0x4E4F534A)  // "JSON"
      malformed("the GLB's first chunk is not its JSON");
    if (n > bytes.size() - at - 8)
      malformed("GLB chunk " + std::to_string(chunk) + " claims " + std::to_string(n) +
                " bytes, more than the file has left");
    at += 8 + n;
  }
  if (at == 12) malformed("the GLB has no JSON chunk");
}

void precheck_mesh_bytes(std::string_view bytes, MeshFormat format, const ImportLimits& limits,
                         AssimpNumberFix* fix) {
  if (bytes.empty()) malformed("the input is empty");
  if (format != MeshFormat::stl) refuse_archive(bytes);
  switch (format) {
    case MeshFormat::stl:
      return precheck_stl(bytes, limits, fix);
    case MeshFormat::ply:
      return precheck_ply(bytes, limits, fix);
    case MeshFormat::off:
      return precheck_off(bytes, limits, fix);
    case MeshFormat::obj:
      return precheck_obj(bytes, limits, fix);
    case MeshFormat::glb:
      return precheck_glb(bytes, limits);
  }
}

}  // namespace quadgrasp
