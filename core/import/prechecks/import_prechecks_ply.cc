// precheck_ply(): see import_prechecks.h.
//
// A truncated ASCII PLY makes assimp 5.2 abort() and a truncated binary one hands
// out-of-range indices to post-processing, which segfaults (DESIGN §1.1); both are
// caught here by walking the body against the header.
#include <bit>
#include <cstring>
#include <string>
#include <vector>

#include "core/common/errors.h"
#include "core/import/prechecks/import_prechecks.h"
#include "core/import/prechecks/import_text.h"

namespace quadgrasp {
namespace {

using namespace import_text;

enum class Encoding { ascii, little_endian, big_endian };

// char uchar short ushort int uint float double, with their sized aliases.
struct ScalarType {
  int bytes = 0;  // 0: not a type
  bool is_signed = false;
  bool is_float = false;
};

ScalarType scalar_type(std::string_view name) {
  if (name == "char" || name == "int8") return {1, true, false};
  if (name == "uchar" || name == "uint8") return {1, false, false};
  if (name == "short" || name == "int16") return {2, true, false};
  if (name == "ushort" || name == "uint16") return {2, false, false};
  if (name == "int" || name == "int32") return {4, true, false};
  if (name == "uint" || name == "uint32") return {4, false, false};
  if (name == "float" || name == "float32") return {4, true, true};
  if (name == "double" || name == "float64") return {8, true, true};
  return {};
}

struct Property {
  std::string_view name;
  ScalarType type;        // of the value, or of a list's items
  ScalarType count_type;  // lists only (bytes == 0: a scalar)
  bool is_list() const { return count_type.bytes != 0; }
};

struct Element {
  std::string_view name;
  uint64_t count = 0;
  std::vector<Property> properties;
  int index_list = -1;  // the face's vertex_indices / vertex_index list, if any
  size_t header_line = 0;
};

struct Header {
  Encoding encoding = Encoding::ascii;
  std::vector<Element> elements;
  size_t body_offset = 0;
  size_t lines = 0;  // header lines, for body line numbers
};

Header parse_header(std::string_view bytes) {
  Header h;
  Lines lines(bytes);
  std::string_view line;
  if (!lines.next(line) || line != "ply") malformed("not a PLY file: it does not start with 'ply'");
  bool have_format = false;
  // A line other than a comment, format, element or property (obj_info, Blender 2.4x's
  // banner "Created by Blender3D 247 ...") is skipped, as assimp skips it; but within an
  // element assimp ends the element's properties there and drops any that follow, so a
  // property after one would be read otherwise than checked here: it is refused.
  size_t ended_at = 0;  // the line that ended the current element's properties, or 0
  for (;;) {
    if (!lines.next(line)) malformed("the PLY header has no end_header line");
    const std::string where = "PLY header line " + std::to_string(lines.number()) + ": ";
    Tokens t(line);
    const std::string_view key = t.next();
    if (key == "end_header") break;
    if (key.empty() || key == "comment") continue;
    if (key == "format") {
      const std::string_view enc = t.next(), version = t.next();
      if (enc == "ascii")
        h.encoding = Encoding::ascii;
      else if (enc == "binary_little_endian")
        h.encoding = Encoding::little_endian;
      else if (enc == "binary_big_endian")
        h.encoding = Encoding::big_endian;
      else
        malformed(where + "unknown format " + quoted(enc));
      if (version != "1.0") malformed(where + "unknown PLY version " + quoted(version));
      have_format = true;
    } else if (key == "element") {
      Element e;
      e.name = t.next();
      const std::string_view count = t.next();
      const auto n = parse_integer(count);
      if (e.name.empty() || !n || *n < 0)
        malformed(where + "an element needs a name and a count, found " + quoted(count));
      e.count = static_cast<uint64_t>(*n);
      e.header_line = lines.number();
      h.elements.push_back(e);
      ended_at = 0;
    } else if (key == "property") {
      if (h.elements.empty()) malformed(where + "a property before any element");
      if (ended_at)
        malformed(where + "a property after line " + std::to_string(ended_at) +
                  ", which ends the element's properties for the importer");
      Property p;
      std::string_view type = t.next();
      if (type == "list") {
        p.count_type = scalar_type(t.next());
        if (!p.count_type.bytes || p.count_type.is_float)
          malformed(where + "a list needs an integer count type");
        type = t.next();
      }
      p.type = scalar_type(type);
      p.name = t.next();
      if (!p.type.bytes || p.name.empty())
        malformed(where + "unknown property type " + quoted(type));
      Element& e = h.elements.back();
      if (p.is_list() && (p.name == "vertex_indices" || p.name == "vertex_index")) {
        if (p.type.is_float) malformed(where + "vertex indices must be integers");
        e.index_list = static_cast<int>(e.properties.size());
      }
      e.properties.push_back(p);
    } else if (!h.elements.empty() && !ended_at) {
      ended_at = lines.number();
    }
  }
  if (!have_format) malformed("the PLY header has no format line");
  h.body_offset = bytes.size() - lines.rest().size();
  h.lines = lines.number();
  return h;
}

// The fewest body bytes an element's instances can take: binary, the fixed sizes (a
// face's index list at least its count and three indices); ASCII, two characters
// ("0 ") per value.
uint64_t minimum_bytes(const Element& e, Encoding encoding) {
  uint64_t per = 0;
  for (size_t i = 0; i < e.properties.size(); ++i) {
    const Property& p = e.properties[i];
    const uint64_t min_items = static_cast<int>(i) == e.index_list ? 3 : 0;
    if (encoding == Encoding::ascii)
      per += 2 * (p.is_list() ? 1 + min_items : 1);
    else
      per += p.is_list() ? p.count_type.bytes + min_items * p.type.bytes : p.type.bytes;
  }
  return mul_sat(e.count, per);
}

int64_t read_binary(const unsigned char* p, ScalarType t, Encoding encoding) {
  uint64_t u = 0;
  for (int b = 0; b < t.bytes; ++b) {
    const int shift = encoding == Encoding::little_endian ? 8 * b : 8 * (t.bytes - 1 - b);
    u |= uint64_t{p[b]} << shift;
  }
  if (t.is_signed && t.bytes < 8 && (u >> (8 * t.bytes - 1)))  // sign-extend
    u |= ~uint64_t{0} << (8 * t.bytes);
  return static_cast<int64_t>(u);
}

// Where a body value is, for a message built only when there is one to give.
struct Where {
  std::string_view element;
  uint64_t instance = 0;
  size_t line = 0;  // ASCII only
  std::string str() const {
    return line ? "PLY line " + std::to_string(line) + ": "
                : "PLY " + std::string(element) + " " + std::to_string(instance) + ": ";
  }
};

class FaceTally {
 public:
  FaceTally(uint64_t vertices, const ImportLimits& limits) : vertices_(vertices), limits_(limits) {}
  void corners(int64_t k, const Where& where) {
    if (k < 1 || k > 1024)
      malformed(where.str() + "a face with " + std::to_string(k) +
                " corners (1 to 1024 supported)");
    if (k >= 3) triangles_ += static_cast<uint64_t>(k - 2);
    if (triangles_ > limits_.max_faces)
      throw InputError(InputErrorKind::too_large, "the PLY's faces make more than " +
                                                      std::to_string(limits_.max_faces) +
                                                      " triangles (the limit)");
  }
  void index(int64_t i, const Where& where) {
    if (i < 0 || static_cast<uint64_t>(i) >= vertices_)
      malformed(where.str() + "vertex index " + std::to_string(i) + " is out of range (" +
                std::to_string(vertices_) + " vertices)");
  }
  uint64_t triangles() const { return triangles_; }

 private:
  uint64_t vertices_;
  const ImportLimits& limits_;
  uint64_t triangles_ = 0;
};

// Walks one instance of `e` from p; false if the body ends inside it.
bool walk_binary_instance(const unsigned char*& p, const unsigned char* end, const Element& e,
                          Encoding encoding, FaceTally& faces, const Where& where) {
  for (size_t k = 0; k < e.properties.size(); ++k) {
    const Property& prop = e.properties[k];
    if (!prop.is_list()) {
      if (end - p < prop.type.bytes) return false;
      p += prop.type.bytes;
      continue;
    }
    if (end - p < prop.count_type.bytes) return false;
    const int64_t n = read_binary(p, prop.count_type, encoding);
    p += prop.count_type.bytes;
    if (n < 0) malformed(where.str() + "a list of negative length");
    if (static_cast<uint64_t>(end - p) / prop.type.bytes < static_cast<uint64_t>(n)) return false;
    if (static_cast<int>(k) == e.index_list) {
      faces.corners(n, where);
      for (int64_t j = 0; j < n; ++j)
        faces.index(read_binary(p + j * prop.type.bytes, prop.type, encoding), where);
    }
    p += n * prop.type.bytes;
  }
  return true;
}

void walk_binary(std::string_view body, const Header& h, FaceTally& faces) {
  const auto* p = reinterpret_cast<const unsigned char*>(body.data());
  const auto* end = p + body.size();
  for (const Element& e : h.elements)
    for (uint64_t i = 0; i < e.count; ++i) {
      if (!walk_binary_instance(p, end, e, h.encoding, faces, Where{e.name, i}))
        malformed("the binary PLY ends inside " + std::string(e.name) + " " + std::to_string(i) +
                  " of " + std::to_string(e.count) + ": the file is truncated");
    }
}

// `xyz`: the vertex element's x, y and z property indices, whose numbers go to *fix.
void walk_ascii(std::string_view body, const Header& h, FaceTally& faces, const Element* vertex,
                const int xyz[3], AssimpNumberFix* fix) {
  Lines lines(body, h.lines + 1);
  for (const Element& e : h.elements) {
    const bool record = fix && &e == vertex;
    for (uint64_t i = 0; i < e.count; ++i) {
      std::string_view line;
      do {
        if (!lines.next(line))
          malformed("the ASCII PLY ends after " + std::to_string(i) + " of " +
                    std::to_string(e.count) + " " + std::string(e.name) +
                    " lines: the file is truncated");
      } while (is_blank_line(line));
      const Where at{e.name, i, lines.number()};
      Tokens t(line);
      // The next value, checked against its type.
      const auto value = [&](ScalarType type) {
        const std::string_view v = t.next();
        if (v.empty())
          malformed(at.str() + "fewer values than the header declares for " + std::string(e.name));
        if (type.is_float ? !parse_real(v).has_value() : !parse_integer(v).has_value())
          malformed(at.str() + quoted(v) + " is not " +
                    (type.is_float ? "a number" : "an integer"));
        return v;
      };
      std::string_view coordinates[3];
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const Property& prop = e.properties[k];
        if (!prop.is_list()) {
          const std::string_view v = value(prop.type);
          if (record)
            for (int a = 0; a < 3; ++a)
              if (xyz[a] == static_cast<int>(k)) coordinates[a] = v;
          continue;
        }
        const int64_t n = *parse_integer(value(prop.count_type));
        if (n < 0) malformed(at.str() + "a list of negative length");
        if (static_cast<int>(k) == e.index_list) faces.corners(n, at);
        for (int64_t j = 0; j < n; ++j) {
          const std::string_view index = value(prop.type);
          if (static_cast<int>(k) == e.index_list) faces.index(*parse_integer(index), at);
        }
      }
      if (!t.at_end())
        malformed(at.str() + "more values than the header declares for " + std::string(e.name));
      if (record)
        fix->add_vertex(coordinates[0], coordinates[1], coordinates[2],
                        e.properties[xyz[0]].type.bytes == 8);
    }
  }
}

}  // namespace

void precheck_ply(std::string_view bytes, const ImportLimits& limits, AssimpNumberFix* fix) {
  const Header h = parse_header(bytes);
  if (h.encoding == Encoding::ascii) refuse_nul(bytes, "ASCII PLY");
  const Element* vertex = nullptr;
  const Element* face = nullptr;
  for (const Element& e : h.elements) {
    if (e.name == "vertex") vertex = &e;
    if ((e.name == "face" || e.name == "tristrips") && e.index_list >= 0) face = &e;
  }
  static constexpr std::string_view kAxes[3] = {"x", "y", "z"};
  int xyz[3] = {-1, -1, -1};
  if (vertex)
    for (size_t k = 0; k < vertex->properties.size(); ++k)
      for (int a = 0; a < 3; ++a)
        if (!vertex->properties[k].is_list() && vertex->properties[k].name == kAxes[a])
          xyz[a] = static_cast<int>(k);
  if (!vertex || xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0)
    malformed("the PLY has no vertex element with x, y and z");
  if (!face || face->count == 0)
    malformed("the PLY has no faces (a point cloud is not a surface mesh)");
  if (face->name == "tristrips")
    malformed("PLY triangle strips (tristrips) are not supported; write faces");

  for (const Element& e : h.elements)
    if (e.count > 0 && e.properties.empty())  // would take no bytes, however many
      malformed("PLY header line " + std::to_string(e.header_line) + ": element " + quoted(e.name) +
                " has no properties");

  // Declared counts against what the bytes can hold, before the limits: a 400-byte file
  // claiming a billion faces is malformed, not large.
  const std::string_view body = bytes.substr(h.body_offset);
  uint64_t need = 0;
  for (const Element& e : h.elements) need = add_sat(need, minimum_bytes(e, h.encoding));
  if (need > body.size())
    malformed("the PLY header declares " + std::to_string(vertex->count) + " vertices and " +
              std::to_string(face->count) + " faces, which need at least " + std::to_string(need) +
              " bytes, but only " + std::to_string(body.size()) +
              " follow the header: the header is wrong or the file is truncated");
  if (vertex->count > limits.max_vertices)
    throw InputError(InputErrorKind::too_large, "the PLY has " + std::to_string(vertex->count) +
                                                    " vertices; the limit is " +
                                                    std::to_string(limits.max_vertices));
  if (face->count > limits.max_faces)
    throw InputError(InputErrorKind::too_large, "the PLY has " + std::to_string(face->count) +
                                                    " faces; the limit is " +
                                                    std::to_string(limits.max_faces));

  FaceTally faces(vertex->count, limits);
  if (h.encoding == Encoding::ascii)
    walk_ascii(body, h, faces, vertex, xyz, fix);
  else
    walk_binary(body, h, faces);
  if (faces.triangles() == 0) malformed("the PLY's faces hold no triangle");
}

}  // namespace quadgrasp
