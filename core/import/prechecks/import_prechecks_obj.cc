// precheck_obj(): see import_prechecks.h.
//
// assimp 5.2 reads a truncated OBJ as a smaller mesh without a word, and garbage as
// an empty scene. Every geometry line is checked here; a file cut inside a number is
// still indistinguishable from a shorter valid file, but a cut anywhere else leaves a
// line that is not well formed.
#include <string>

#include "core/common/errors.h"
#include "core/import/prechecks/import_prechecks.h"
#include "core/import/prechecks/import_text.h"

namespace quadgrasp {
namespace {

using namespace import_text;

enum Kind { kPosition, kTexture, kNormal };

// The highest positive index seen of each kind, and where, to check once all the
// vertices are counted (assimp resolves positive indices at the end of the file).
struct Highest {
  int64_t index = 0;
  size_t line = 0;
};

class ObjChecker {
 public:
  ObjChecker(const ImportLimits& limits, AssimpNumberFix* fix) : limits_(limits), fix_(fix) {}

  void line(std::string_view text, size_t number) {
    line_ = number;
    if (text.back() == '\\')
      malformed(where() + "line continuations ('\\' at the end) are not supported");
    Tokens t(text);
    const std::string_view key = t.next();
    if (key == "v") {
      Tokens xyz = t;
      // x y z, x y z r g b, or x y z w with w = 1 (assimp divides by w, and x / 1 is
      // x); another w leaves no float a binary format would store, so it is left alone.
      const int n = numbers(t, 3, 7, "a vertex");
      if (fix_ && n >= 3 && n <= 6) {
        const std::string_view x = xyz.next(), y = xyz.next(), z = xyz.next();
        const std::string_view w = n == 4 ? xyz.next() : std::string_view{};
        if (n % 3 == 0 || parse_real(w) == 1.0) fix_->add_vertex(x, y, z);
      }
      ++count_[kPosition];
    } else if (key == "vt") {
      numbers(t, 1, 3, "a texture coordinate");
      ++count_[kTexture];
    } else if (key == "vn") {
      numbers(t, 3, 3, "a normal");
      ++count_[kNormal];
    } else if (key == "f" || key == "l" || key == "p") {
      const int64_t corners = references(t);
      if (key == "f" && corners >= 3) triangles_ += static_cast<uint64_t>(corners - 2);
      last_incomplete_face_ = key == "f" && corners < 3;
    } else {
      last_incomplete_face_ = false;  // o, g, s, usemtl, mtllib, comments: not geometry
    }
  }

  void finish() {
    if (last_incomplete_face_)
      malformed("the last line (" + std::to_string(line_) +
                ") is a face with fewer than three corners: the file is truncated");
    static const char* kNames[3] = {"vertices", "texture coordinates", "normals"};
    for (int k = 0; k < 3; ++k)
      if (highest_[k].index > count_[k])
        malformed("OBJ line " + std::to_string(highest_[k].line) + ": index " +
                  std::to_string(highest_[k].index) + " is out of range (the file has " +
                  std::to_string(count_[k]) + " " + kNames[k] + ")");
    if (triangles_ == 0) malformed("the OBJ has no faces ('f' lines with three or more corners)");
    if (static_cast<uint64_t>(count_[kPosition]) > limits_.max_vertices)
      throw InputError(InputErrorKind::too_large,
                       "the OBJ has " + std::to_string(count_[kPosition]) +
                           " vertices; the limit is " + std::to_string(limits_.max_vertices));
    if (triangles_ > limits_.max_faces)
      throw InputError(InputErrorKind::too_large,
                       "the OBJ's faces make " + std::to_string(triangles_) +
                           " triangles; the limit is " + std::to_string(limits_.max_faces));
  }

 private:
  std::string where() const { return "OBJ line " + std::to_string(line_) + ": "; }

  int numbers(Tokens& t, int min, int max, const char* what) {
    int n = 0;
    for (std::string_view x = t.next(); !x.empty(); x = t.next(), ++n)
      if (!parse_real(x)) malformed(where() + quoted(x) + " is not a number");
    if (n < min || n > max)
      malformed(where() + what + " with " + std::to_string(n) + " numbers: the line is " +
                (n < min ? "incomplete (a truncated file?)" : "malformed"));
    return n;
  }

  // v, v/vt, v//vn or v/vt/vn, the same form for every corner of a line.
  int64_t references(Tokens& t) {
    int64_t corners = 0;
    int first_form = -1;
    for (std::string_view r = t.next(); !r.empty(); r = t.next(), ++corners) {
      if (r.back() == '/') malformed(where() + "a corner ends in '/': the line is incomplete");
      int form = 0;
      for (int k = 0; k < 3 && !r.empty(); ++k) {
        const size_t slash = r.find('/');
        const std::string_view part = r.substr(0, slash);
        r.remove_prefix(slash == std::string_view::npos ? r.size() : slash + 1);
        if (part.empty()) {
          if (k != kTexture) malformed(where() + "a corner without a vertex index");
          continue;
        }
        form |= 1 << k;
        index(part, static_cast<Kind>(k));
        if (slash == std::string_view::npos) break;
      }
      if (!r.empty()) malformed(where() + "a corner with more than three indices");
      if (first_form < 0) first_form = form;
      if (form != first_form)
        malformed(where() + "corners mix forms (v, v/vt, v//vn, v/vt/vn): a truncated line?");
    }
    if (corners == 0) malformed(where() + "a face, line or point without any index");
    return corners;
  }

  void index(std::string_view token, Kind kind) {
    const auto i = parse_integer(token);
    if (!i) malformed(where() + quoted(token) + " is not an index");
    if (*i == 0) malformed(where() + "index 0 (OBJ counts from 1)");
    if (*i < 0) {  // relative to what is defined so far
      if (-*i > count_[kind])
        malformed(where() + "relative index " + std::to_string(*i) + " reaches before the first " +
                  (kind == kPosition  ? "vertex"
                   : kind == kTexture ? "texture coordinate"
                                      : "normal"));
    } else if (*i > highest_[kind].index) {
      highest_[kind] = {*i, line_};
    }
  }

  const ImportLimits& limits_;
  AssimpNumberFix* fix_;
  size_t line_ = 0;
  int64_t count_[3] = {0, 0, 0};
  Highest highest_[3];
  uint64_t triangles_ = 0;
  bool last_incomplete_face_ = false;
};

}  // namespace

void precheck_obj(std::string_view bytes, const ImportLimits& limits, AssimpNumberFix* fix) {
  refuse_nul(bytes, "OBJ");
  ObjChecker check(limits, fix);
  Lines lines(bytes);
  std::string_view line;
  while (lines.next(line))
    if (!is_blank_line(line)) check.line(line, lines.number());
  check.finish();
}

}  // namespace quadgrasp
