// precheck_off(): see import_prechecks.h.
//
// Mirrors how assimp 5.2's OFF loader reads: the header's counts are tokens (comment
// lines skipped), then one vertex per line and one face per line, where a "line" is a
// run of characters up to the next run of '\r' / '\n' / '\f'. It trusts the header's
// counts for its allocations (the 309-byte OutOfMemory.off asks for 21 GB), clamps
// out-of-range indices to the last vertex, silently skips faces of 0 or more than 9
// corners, and copies lines into a 4096-byte buffer: each of those is refused here.
#include <string>

#include "core/common/errors.h"
#include "core/import/prechecks/import_prechecks.h"
#include "core/import/prechecks/import_text.h"

namespace quadgrasp {
namespace {

using namespace import_text;

constexpr size_t kMaxLine = 4000;  // assimp's line buffer is 4096

bool is_line_end(char c) {
  return c == '\r' || c == '\n' || c == '\f';
}

class OffReader {
 public:
  explicit OffReader(std::string_view s) : s_(s) {}

  // Header tokens: blank space, line ends and whole '#' lines are skipped between them.
  std::string_view token() {
    skip_separators();
    const size_t start = pos_;
    while (pos_ < s_.size() && !is_space(s_[pos_])) ++pos_;
    return s_.substr(start, pos_ - start);
  }
  // What the loader's last NextToken() does before the first vertex line.
  void skip_separators() {
    for (;;) {
      while (pos_ < s_.size() && is_space(s_[pos_])) line_ += s_[pos_++] == '\n';
      if (pos_ >= s_.size() || s_[pos_] != '#') return;
      while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
    }
  }
  // A body line; false at the end.
  bool line(std::string_view& out) {
    if (pos_ >= s_.size()) return false;
    const size_t start = pos_;
    while (pos_ < s_.size() && !is_line_end(s_[pos_])) ++pos_;
    out = s_.substr(start, pos_ - start);
    line_number_ = line_;
    while (pos_ < s_.size() && is_line_end(s_[pos_])) line_ += s_[pos_++] == '\n';
    if (out.size() > kMaxLine)
      malformed("OFF line " + std::to_string(line_number_) + " is longer than " +
                std::to_string(kMaxLine) + " characters");
    return true;
  }
  size_t line_number() const { return line_number_; }
  size_t remaining() const { return s_.size() - pos_; }

 private:
  std::string_view s_;
  size_t pos_ = 0;
  size_t line_ = 1;
  size_t line_number_ = 0;
};

uint64_t count_token(std::string_view t, const char* what) {
  const auto n = parse_integer(t);
  if (!n || *n < 0)
    malformed(std::string("the OFF header's ") + what + " count " + quoted(t) +
              " is not a non-negative integer");
  return static_cast<uint64_t>(*n);
}

// The header's counts: [ST][C][N][4][n]OFF, or no keyword at all (the counts come
// first), then [dimension] vertices faces edges.
struct OffHeader {
  uint64_t vertices = 0, faces = 0;
  uint64_t dimensions = 3;
  bool homogeneous = false;
  uint64_t numbers() const { return dimensions + (homogeneous ? 1 : 0); }  // per vertex line
};
OffHeader read_off_header(OffReader& in) {
  OffHeader h;
  std::string_view first = in.token();
  std::string_view key = first;
  bool has_dimension = false;
  if (key.substr(0, 2) == "ST") key.remove_prefix(2);
  if (key.substr(0, 1) == "C") key.remove_prefix(1);
  if (key.substr(0, 1) == "N") key.remove_prefix(1);
  if (key.substr(0, 1) == "4") key.remove_prefix(1), h.homogeneous = true;
  if (key.substr(0, 1) == "n") key.remove_prefix(1), has_dimension = true;
  std::string_view count0;
  if (key == "OFF") {
    count0 = in.token();
  } else if (parse_integer(first)) {
    count0 = first;
    h.homogeneous = has_dimension = false;
  } else {
    malformed("not an OFF file: it starts with " + quoted(first) + ", not 'OFF'");
  }
  if (has_dimension) {
    h.dimensions = count_token(count0, "dimension");
    count0 = in.token();
    if (h.dimensions < 1 || h.dimensions > 3)
      malformed("OFF vertices of " + std::to_string(h.dimensions) +
                " dimensions are not supported");
  }
  h.vertices = count_token(count0, "vertex");
  h.faces = count_token(in.token(), "face");
  count_token(in.token(), "edge");
  in.skip_separators();
  if (h.vertices == 0) malformed("the OFF declares no vertices");
  if (h.faces == 0) malformed("the OFF declares no faces");
  return h;
}

// Against the bytes first ("0 0 0\n" is the shortest vertex line, "1 0\n" the shortest
// face line): a count the file cannot hold is a broken file, not a big one. Then the
// limits.
void check_off_counts(const OffHeader& h, size_t remaining_bytes, const ImportLimits& limits) {
  const uint64_t nv = h.vertices, nf = h.faces;
  const uint64_t need = add_sat(mul_sat(nv, 2 * h.numbers()), mul_sat(nf, 4));
  if (need > remaining_bytes)
    malformed("the OFF header declares " + std::to_string(nv) + " vertices and " +
              std::to_string(nf) + " faces, which need at least " + std::to_string(need) +
              " bytes, but only " + std::to_string(remaining_bytes) +
              " follow: the header is wrong or the file is truncated");
  if (nv > limits.max_vertices)
    throw InputError(InputErrorKind::too_large, "the OFF has " + std::to_string(nv) +
                                                    " vertices; the limit is " +
                                                    std::to_string(limits.max_vertices));
  if (nf > limits.max_faces)
    throw InputError(InputErrorKind::too_large, "the OFF has " + std::to_string(nf) +
                                                    " faces; the limit is " +
                                                    std::to_string(limits.max_faces));
}

std::string off_line(const OffReader& in) {
  return "OFF line " + std::to_string(in.line_number()) + ": ";
}

// Every vertex line holds its numbers; the 3-D ones go to *fix (if given).
void check_off_vertices(OffReader& in, const OffHeader& h, AssimpNumberFix* fix) {
  const uint64_t numbers = h.numbers();
  std::string_view line;
  for (uint64_t v = 0; v < h.vertices; ++v) {
    if (!in.line(line))
      malformed("the OFF declares " + std::to_string(h.vertices) + " vertices but ends after " +
                std::to_string(v) + ": the file is truncated");
    Tokens t(line);
    const std::string_view first_token = t.next();
    if (!first_token.empty() && first_token[0] == '#')
      malformed(off_line(in) +
                "a comment between the vertices (the OFF reader would take it for one)");
    std::string_view xyz[4];
    for (uint64_t k = 0; k < numbers; ++k) {
      const std::string_view x = xyz[k] = k == 0 ? first_token : t.next();
      if (x.empty())
        malformed(off_line(in) + "vertex " + std::to_string(v) + " has fewer than " +
                  std::to_string(numbers) + " coordinates");
      if (!parse_real(x)) malformed(off_line(in) + quoted(x) + " is not a number");
    }
    // assimp divides homogeneous coordinates and pads lower dimensions: nothing to fix.
    if (fix && numbers == 3 && h.dimensions == 3) fix->add_vertex(xyz[0], xyz[1], xyz[2]);
  }
}

// Every face line holds 1 to 9 indices in range; returns the triangles they make.
uint64_t check_off_faces(OffReader& in, const OffHeader& h) {
  const uint64_t nv = h.vertices;
  std::string_view line;
  uint64_t triangles = 0;
  for (uint64_t f = 0; f < h.faces; ++f) {
    if (!in.line(line))
      malformed("the OFF declares " + std::to_string(h.faces) + " faces but ends after " +
                std::to_string(f) + ": the file is truncated");
    Tokens t(line);
    const std::string_view kt = t.next();
    const auto k = parse_integer(kt);
    if (!k) malformed(off_line(in) + "expected a face's corner count, found " + quoted(kt));
    if (*k < 1 || *k > 9)
      malformed(off_line(in) + "a face of " + std::to_string(*k) +
                " corners (the OFF reader takes 1 to 9)");
    for (int64_t c = 0; c < *k; ++c) {
      const std::string_view it = t.next();
      const auto i = parse_integer(it);
      if (!i)
        malformed(off_line(in) + "face " + std::to_string(f) + " has fewer than " +
                  std::to_string(*k) + " integer vertex indices");
      if (*i < 0 || static_cast<uint64_t>(*i) >= nv)
        malformed(off_line(in) + "vertex index " + std::to_string(*i) + " is out of range (" +
                  std::to_string(nv) + " vertices)");
    }
    if (*k >= 3) triangles += static_cast<uint64_t>(*k - 2);
  }
  return triangles;
}

}  // namespace

void precheck_off(std::string_view bytes, const ImportLimits& limits, AssimpNumberFix* fix) {
  refuse_nul(bytes, "OFF");
  OffReader in(bytes);
  const OffHeader header = read_off_header(in);
  check_off_counts(header, in.remaining(), limits);
  check_off_vertices(in, header, fix);
  const uint64_t triangles = check_off_faces(in, header);
  if (triangles == 0) malformed("the OFF's faces hold no triangle (only points and lines)");
  if (triangles > limits.max_faces)
    throw InputError(InputErrorKind::too_large,
                     "the OFF's faces make " + std::to_string(triangles) +
                         " triangles; the limit is " + std::to_string(limits.max_faces));
}

}  // namespace quadgrasp
