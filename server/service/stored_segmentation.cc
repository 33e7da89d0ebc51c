#include "server/service/stored_segmentation.h"

#include <algorithm>
#include <cmath>

#include "core/common/sha256.h"
#include "server/service/binary_form.h"

namespace quadgrasp::server {
namespace {

using binary::put;
using binary::put_array;
using binary::Reader;

constexpr std::string_view kSegmentationMagic = "QGSEG01\n";
constexpr size_t kSegmentationDigestBytes = 32;

template <class M>
void put_numbers(std::string& out, const M& m) {  // any Eigen array, column-major
  for (Eigen::Index i = 0; i < m.size(); ++i) put(out, double(m.data()[i]));
}

template <class M>
bool get_numbers(Reader& in, M& m, bool finite = true) {
  for (Eigen::Index i = 0; i < m.size(); ++i)
    if (!in.get(m.data()[i]) || (finite && !std::isfinite(m.data()[i]))) return false;
  return true;
}

bool get_finite_number(Reader& in, double& v) {
  return in.get(v) && std::isfinite(v);
}

void put_short_string(std::string& out, std::string_view s) {
  put(out, uint16_t(s.size()));
  out.append(s);
}

bool get_short_string(Reader& in, std::string_view& s) {
  uint16_t n = 0;
  return in.get(n) && in.get(s, n);
}

// Strictly increasing, each in [0, n).
bool sorted_indices_below(const std::vector<int32_t>& v, size_t n) {
  for (size_t i = 0; i < v.size(); ++i)
    if (v[i] < 0 || size_t(v[i]) >= n || (i > 0 && v[i] <= v[i - 1])) return false;
  return true;
}

struct SegmentationRefusal {
  const char* why;
};

void require(bool ok, const char* why) {
  if (!ok) throw SegmentationRefusal{why};
}

Cluster read_cluster(Reader& in, size_t index, const Mesh& mesh) {
  Cluster c;
  uint8_t type = 0;
  require(in.get(c.id) && c.id == int32_t(index), "a cluster out of order");
  require(in.get(type) && type <= uint8_t(QuadricType::other), "an unknown quadric type");
  c.form.type = QuadricType(type);
  require(get_numbers(in, c.form.center) && get_numbers(in, c.form.R_CO) &&
              get_numbers(in, c.form.q) && get_numbers(in, c.form.radii, false) &&
              get_numbers(in, c.form.extent_min) && get_numbers(in, c.form.extent_max) &&
              get_numbers(in, c.coefficients) && get_finite_number(in, c.rms_error_m) &&
              get_finite_number(in, c.area_m2),
          "a cluster's numbers cut short or not finite");
  require(in.get_array(c.faces, mesh.faces.size()) && !c.faces.empty() &&
              sorted_indices_below(c.faces, mesh.faces.size()),
          "a cluster's faces out of range or order");
  require(in.get_array(c.vertices, mesh.vertices.size()) &&
              sorted_indices_below(c.vertices, mesh.vertices.size()),
          "a cluster's vertices out of range or order");
  return c;
}

SegmentationLevel read_level(Reader& in, double max_error_m, const Mesh& mesh) {
  SegmentationLevel level;
  uint64_t clusters = 0, boundaries = 0;
  require(in.get(level.max_error_m) && level.max_error_m == max_error_m, "another level");
  require(in.get(clusters) && clusters >= 1 && clusters <= mesh.faces.size(),
          "a cluster count out of range");
  std::vector<char> covered(mesh.faces.size(), 0);
  for (size_t i = 0; i < clusters; ++i) {
    level.clusters.push_back(read_cluster(in, i, mesh));
    for (int32_t f : level.clusters.back().faces) {
      require(!covered[size_t(f)], "a face in two clusters");
      covered[size_t(f)] = 1;
    }
  }
  require(std::all_of(covered.begin(), covered.end(), [](char c) { return c; }),
          "a face in no cluster");
  require(in.get(boundaries) && boundaries <= mesh.faces.size() * 3, "too many boundaries");
  for (size_t i = 0; i < boundaries; ++i) {
    ClusterBoundary b;
    require(in.get(b.a) && in.get(b.b) && b.a >= 0 && b.a < b.b && uint64_t(b.b) < clusters,
            "a boundary between clusters that do not exist");
    require(i == 0 || std::pair(level.boundaries.back().a, level.boundaries.back().b) <
                          std::pair(b.a, b.b),
            "boundaries out of order");
    require(in.get_array(b.vertices, mesh.vertices.size()) &&
                sorted_indices_below(b.vertices, mesh.vertices.size()),
            "a boundary's vertices out of range or order");
    level.boundaries.push_back(std::move(b));
  }
  return level;
}

}  // namespace

std::string encode_stored_segmentation(const Segmentation& s, const ImportedMesh& m,
                                       const std::string& levels_key) {
  std::string out(kSegmentationMagic);
  put_short_string(out, m.info.mesh_id);
  put_short_string(out, levels_key);
  put(out, uint64_t(m.mesh.faces.size()));
  put(out, uint64_t(m.mesh.vertices.size()));
  put(out, uint64_t(s.merges));
  put(out, uint64_t(s.fits));
  put(out, uint64_t(s.levels.size()));
  for (const SegmentationLevel& level : s.levels) {
    put(out, level.max_error_m);
    put(out, uint64_t(level.clusters.size()));
    for (const Cluster& c : level.clusters) {
      put(out, c.id);
      put(out, uint8_t(c.form.type));
      put_numbers(out, c.form.center);
      put_numbers(out, c.form.R_CO);
      put_numbers(out, c.form.q);
      put_numbers(out, c.form.radii);
      put_numbers(out, c.form.extent_min);
      put_numbers(out, c.form.extent_max);
      put_numbers(out, c.coefficients);
      put(out, c.rms_error_m);
      put(out, c.area_m2);
      put_array(out, c.faces);
      put_array(out, c.vertices);
    }
    put(out, uint64_t(level.boundaries.size()));
    for (const ClusterBoundary& b : level.boundaries) {
      put(out, b.a);
      put(out, b.b);
      put_array(out, b.vertices);
    }
  }
  const Sha256::Digest digest = sha256(out);
  out.append(reinterpret_cast<const char*>(digest.data()), digest.size());
  return out;
}

std::optional<Segmentation> decode_stored_segmentation(std::string_view value,
                                                       const ImportedMesh& m,
                                                       const std::string& levels_key,
                                                       const std::vector<double>& levels,
                                                       std::string* why) {
  try {
    require(value.size() > kSegmentationMagic.size() + kSegmentationDigestBytes, "too short");
    const std::string_view body = value.substr(0, value.size() - kSegmentationDigestBytes);
    const Sha256::Digest digest = sha256(body);
    require(std::equal(digest.begin(), digest.end(),
                       reinterpret_cast<const unsigned char*>(body.data() + body.size())),
            "fails its digest");
    Reader in(body);
    std::string_view magic, id, key;
    require(in.get(magic, kSegmentationMagic.size()) && magic == kSegmentationMagic,
            "not a stored segmentation of this version");
    require(get_short_string(in, id) && id == m.info.mesh_id, "of another mesh");
    require(get_short_string(in, key) && key == levels_key, "at other levels");
    uint64_t faces = 0, vertices = 0, merges = 0, fits = 0, n_levels = 0;
    require(in.get(faces) && in.get(vertices) && faces == m.mesh.faces.size() &&
                vertices == m.mesh.vertices.size(),
            "of a mesh of another size");
    require(in.get(merges) && in.get(fits) && in.get(n_levels) && n_levels == levels.size(),
            "another number of levels");
    Segmentation s;
    s.merges = merges;
    s.fits = fits;
    for (double level : levels) s.levels.push_back(read_level(in, level, m.mesh));
    require(in.ok() && in.rest().empty(), "bytes after its end");
    return s;
  } catch (const SegmentationRefusal& r) {
    if (why) *why = r.why;
    return std::nullopt;
  }
}

}  // namespace quadgrasp::server
