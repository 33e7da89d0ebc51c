// canonical_mesh() and mesh_hash(): see mesh_canonical.h.
//
// Cost: O(n) to validate and weld (an open-addressing table of int32 slots, not a
// node-based map: a 2M-face STL is 6M corners), O(u log u) to sort the u welded
// vertices and O(f log f) to sort the faces. Extra memory: 4 bytes per input vertex
// plus about 60 per distinct one (measured: a 2M-face STL soup, 6M corners, 1M
// distinct, takes ~1.5 s on this machine's shared cores).
#include "core/import/mesh_canonical.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "core/common/errors.h"
#include "core/common/sha256.h"

namespace quadgrasp {
namespace {

// A face is "zero area to round-off" when |e1 x e2| <= kDegenerateSine |e1| |e2|.
// Computing e1, e2 and their cross product in double has a forward error of about
// 7 eps |e1| |e2| (each subtraction is correctly rounded, so the edges carry a relative
// error of eps/2), so an exactly collinear face computes to at most that; 64 eps leaves
// room and still keeps every real sliver (a 1e-6 rad needle is 1e8 times above it).
constexpr double kDegenerateSine = 64 * std::numeric_limits<double>::epsilon();

// -0.0 and +0.0 are the same position: weld them and hash them the same.
inline double positive_zero(double x) {
  return x == 0.0 ? 0.0 : x;
}

uint64_t mix64(uint64_t x) {  // splitmix64 finaliser
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

uint64_t position_hash(const Eigen::Vector3d& p) {
  uint64_t h = mix64(std::bit_cast<uint64_t>(p.x()));
  h = mix64(h ^ std::bit_cast<uint64_t>(p.y()));
  return mix64(h ^ std::bit_cast<uint64_t>(p.z()));
}

bool lexicographic_less(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  if (a.x() != b.x()) return a.x() < b.x();
  if (a.y() != b.y()) return a.y() < b.y();
  return a.z() < b.z();
}

// Welds positions by exact value. Ids are dense, in order of first appearance. The
// table starts small and doubles at half load: an STL soup has about six corners per
// distinct position, so sizing for every corner would waste memory and cache.
class PositionWelder {
 public:
  explicit PositionWelder(size_t max_positions) {
    positions_.reserve(max_positions);  // virtual until used
    rehash(64);
  }
  int32_t id(const Eigen::Vector3d& p) {
    for (size_t i = position_hash(p) & mask_;; i = (i + 1) & mask_) {
      const int32_t s = slots_[i];
      if (s < 0) {
        const auto id = static_cast<int32_t>(positions_.size());
        positions_.push_back(p);
        slots_[i] = id;
        if (2 * positions_.size() > slots_.size()) rehash(2 * slots_.size());
        return id;
      }
      if (positions_[s] == p) return s;
    }
  }
  std::vector<Eigen::Vector3d>& positions() { return positions_; }

 private:
  void rehash(size_t capacity) {
    slots_.assign(capacity, -1);
    mask_ = capacity - 1;
    for (size_t id = 0; id < positions_.size(); ++id) {
      size_t i = position_hash(positions_[id]) & mask_;
      while (slots_[i] >= 0) i = (i + 1) & mask_;
      slots_[i] = static_cast<int32_t>(id);
    }
  }
  std::vector<int32_t> slots_;
  size_t mask_ = 0;
  std::vector<Eigen::Vector3d> positions_;
};

bool zero_area_seen_from(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                         const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  return e1.cross(e2).norm() <= kDegenerateSine * e1.norm() * e2.norm();
}

// Zero area to round-off from every corner. One corner's test alone depends on which
// corner it is: a needle (two long sides, one tiny) seen from its sharp tip has a sine
// far below the threshold, seen from either end of its tiny side a sine near 1, and its
// area is known to the computation's accuracy there. Asking every corner makes the
// answer independent of the order the file lists the corners in, so that the canonical
// form of a canonical mesh is itself (tests/fuzz/canonical_mesh_fuzz.cc found a needle
// kept on the first pass and dropped on the second; tests/fuzz/regressions). The other
// corners are asked only when the first one says zero.
bool zero_area(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return zero_area_seen_from(a, b, c) && zero_area_seen_from(b, c, a) &&
         zero_area_seen_from(c, a, b);
}

// Little-endian bytes of the canonical form, fed to SHA-256 (which buffers them).
class Sha256LittleEndian {
 public:
  void u64(uint64_t x) { bytes(x, 8); }
  void u32(uint32_t x) { bytes(x, 4); }
  void f64(double x) { u64(std::bit_cast<uint64_t>(x)); }
  std::string hex() { return sha_.hex(); }

 private:
  void bytes(uint64_t x, int n) {
    unsigned char b[8];
    for (int i = 0; i < n; ++i) b[i] = static_cast<unsigned char>(x >> (8 * i));
    sha_.update(b, size_t(n));
  }
  Sha256 sha_;
};

// The faces across each face's edges, for the orientation walk below.
struct ManifoldAdjacency {
  static constexpr int32_t kNone = -1;
  // Per half-edge slot 3 * face + corner (the edge from corner to corner + 1): the face
  // across a manifold edge, kNone on a border or non-manifold edge.
  std::vector<int32_t> across;
  std::vector<char> open;  // per face: it has a border or non-manifold edge
};

// Half-edges bucketed by their smaller vertex (a counting sort: the indices are dense),
// each bucket sorted by the larger one; a bucket holds ~6 entries. An edge of exactly
// two faces joins them; any other marks its faces open.
ManifoldAdjacency manifold_adjacency(const std::vector<Face>& faces, size_t n_vertices) {
  const size_t n = faces.size();
  std::vector<uint32_t> start(n_vertices + 1, 0);
  for (const Face& f : faces)
    for (int k = 0; k < 3; ++k) ++start[std::min(f[k], f[(k + 1) % 3]) + 1];
  for (size_t v = 0; v < n_vertices; ++v) start[v + 1] += start[v];
  struct HalfEdge {
    int32_t other;  // the larger vertex
    uint32_t slot;  // 3 * face + corner; the edge runs from corner to corner + 1
    bool operator<(const HalfEdge& h) const {
      return other != h.other ? other < h.other : slot < h.slot;
    }
  };
  std::vector<HalfEdge> half(3 * n);
  {
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (size_t f = 0; f < n; ++f)
      for (int k = 0; k < 3; ++k) {
        const int32_t v = faces[f][k], w = faces[f][(k + 1) % 3];
        half[fill[std::min(v, w)]++] = {std::max(v, w), static_cast<uint32_t>(3 * f + k)};
      }
  }
  ManifoldAdjacency adjacency{std::vector<int32_t>(3 * n, ManifoldAdjacency::kNone),
                              std::vector<char>(n, 0)};
  for (size_t v = 0; v < n_vertices; ++v) {
    const auto first = half.begin() + start[v], last = half.begin() + start[v + 1];
    std::sort(first, last);
    for (auto i = first; i != last;) {
      auto j = i + 1;
      while (j != last && j->other == i->other) ++j;
      if (j - i == 2) {
        adjacency.across[i->slot] = static_cast<int32_t>((i + 1)->slot / 3);
        adjacency.across[(i + 1)->slot] = static_cast<int32_t>(i->slot / 3);
      } else {
        for (auto k = i; k != j; ++k) adjacency.open[k->slot / 3] = 1;
      }
      i = j;
    }
  }
  return adjacency;
}

// Whether face f runs the edge a -> b; a shared edge (a, b) run a -> b in one face
// agrees with its neighbour when the neighbour runs it b -> a.
bool runs(const Face& f, int32_t a, int32_t b) {
  for (int k = 0; k < 3; ++k)
    if (f[k] == a && f[(k + 1) % 3] == b) return true;
  return false;
}

double twice_area(const Face& f, const std::vector<Eigen::Vector3d>& vertices) {
  const Eigen::Vector3d& a = vertices[f[0]];
  return (vertices[f[1]] - a).cross(vertices[f[2]] - a).norm();
}

// The component of `seed` (not yet seen), walked breadth-first over manifold edges into
// `component`: each face is marked seen and given the flip that makes it agree with the
// seed. Returns whether the component can have an inside: closed (no open face) and
// orientable (no contradiction found).
bool wind_like_seed(size_t seed, const std::vector<Face>& faces, const ManifoldAdjacency& adjacency,
                    std::vector<int32_t>& component, std::vector<char>& seen,
                    std::vector<char>& flip) {
  component.clear();
  component.push_back(static_cast<int32_t>(seed));
  seen[seed] = 1;
  bool closed = true, orientable = true;
  for (size_t head = 0; head < component.size(); ++head) {
    const int32_t f = component[head];
    closed = closed && !adjacency.open[f];
    for (int k = 0; k < 3; ++k) {
      const int32_t g = adjacency.across[3 * size_t(f) + k];
      if (g == ManifoldAdjacency::kNone) continue;
      const int32_t a = faces[f][k], b = faces[f][(k + 1) % 3];
      // With f as it will be (flipped or not), g must run a -> b reversed.
      const char g_flip = flip[f] ^ static_cast<char>(runs(faces[g], a, b));
      if (!seen[g]) {
        seen[g] = 1;
        flip[g] = g_flip;
        component.push_back(g);
      } else if (flip[g] != g_flip) {
        orientable = false;  // a Moebius strip, or a Klein bottle's triangulation
      }
    }
  }
  return closed && orientable;
}

// Six times the signed volume of a consistently wound closed component (its flips
// applied), about its smallest vertex (translation-free for a closed surface, less
// cancellation far from 0, and the same point whatever order the faces come in); and
// the scale of its round-off, the sum of |a| |b| |c| over the terms a . (b x c): each
// term is computed to a few eps of that, however much it cancels inside (the sum of the
// terms' own magnitudes is no bound: a sliver far from the reference point has a small
// determinant made of huge products). Measured against that scale, a volume's sign is
// the same whatever the order of the faces and their corners
// (tests/fuzz/canonical_mesh_fuzz.cc found a flat tetrahedron 1e31 m long turned one
// way on the first pass and back on the second; tests/fuzz/regressions).
struct SignedVolume6 {
  double volume6 = 0, magnitude6 = 0;
};
SignedVolume6 signed_volume6(const std::vector<int32_t>& component, const std::vector<Face>& faces,
                             const std::vector<Eigen::Vector3d>& vertices,
                             const std::vector<char>& flip) {
  int32_t smallest = faces[component.front()][0];
  for (int32_t f : component)
    for (int32_t v : faces[f]) smallest = std::min(smallest, v);
  const Eigen::Vector3d& r = vertices[smallest];
  SignedVolume6 out;
  for (int32_t f : component) {
    const Eigen::Vector3d a = vertices[faces[f][0]] - r, b = vertices[faces[f][1]] - r,
                          c = vertices[faces[f][2]] - r;
    const double det = a.dot(b.cross(c));
    out.volume6 += flip[f] ? -det : det;
    out.magnitude6 += a.norm() * b.norm() * c.norm();
  }
  return out;
}

// Turns every closed component outward; returns how many faces it reversed.
//
// Components are the faces joined by manifold edges (edges of exactly two faces). A
// breadth-first walk over them makes each component's winding consistent with its
// first face: a neighbour that runs a shared edge the same way as its face disagrees,
// and is flipped. A component is closed when each of its edges has exactly two faces;
// a closed component whose walk found no contradiction (it is orientable) is then
// turned as a whole so its signed volume is positive. The other components (open,
// non-manifold, non-orientable, or closed with no volume) have no inside of their own
// and keep their faces' winding as it came, each face as it is; only when the closed
// components had to be turned for most of their area (the file was written inside out)
// are they all reversed with them, so that a mesh and its reversed copy still come out
// the same. The result depends on the faces and positions only, not on their order, so
// it can come before the canonical sort.
//
// Cost: linear (half-edges bucketed by vertex, then a walk): measured on a 100k-face
// bottle, 6-7 ms of CPU here (the rest of the canonical form: 18-23 ms).
size_t orient_faces_outward(std::vector<Face>& faces,
                            const std::vector<Eigen::Vector3d>& vertices) {
  const size_t n = faces.size();
  const ManifoldAdjacency adjacency = manifold_adjacency(faces, vertices.size());
  std::vector<char> flip(n, 0), seen(n, 0);
  std::vector<int32_t> component, loose;    // loose: faces of components without an inside
  double turned_area2 = 0, kept_area2 = 0;  // of the closed components' faces
  const auto keep_as_loose = [&] {
    for (int32_t f : component) flip[f] = 0;
    loose.insert(loose.end(), component.begin(), component.end());
  };
  for (size_t seed = 0; seed < n; ++seed) {
    if (seen[seed]) continue;
    if (!wind_like_seed(seed, faces, adjacency, component, seen, flip)) {
      keep_as_loose();
      continue;
    }
    const SignedVolume6 v = signed_volume6(component, faces, vertices, flip);
    // A closed surface of no volume (a sheet welded to its own back) has no outside.
    if (std::abs(v.volume6) <= 1e-9 * v.magnitude6) {
      keep_as_loose();
      continue;
    }
    for (int32_t f : component) {
      if (v.volume6 < 0) flip[f] ^= 1;
      (flip[f] ? turned_area2 : kept_area2) += twice_area(faces[f], vertices);
    }
  }
  if (turned_area2 > kept_area2)
    for (int32_t f : loose) flip[f] = 1;
  size_t reversed = 0;
  for (size_t f = 0; f < n; ++f)
    if (flip[f]) {
      std::swap(faces[f][1], faces[f][2]);
      ++reversed;
    }
  return reversed;
}

}  // namespace

std::string mesh_hash(const Mesh& mesh) {
  Sha256LittleEndian sha;
  sha.u64(mesh.vertices.size());
  sha.u64(mesh.faces.size());
  for (const Eigen::Vector3d& p : mesh.vertices) {
    sha.f64(p.x());
    sha.f64(p.y());
    sha.f64(p.z());
  }
  for (const Face& f : mesh.faces)
    for (int32_t i : f) sha.u32(static_cast<uint32_t>(i));
  return sha.hex();
}

namespace {

// The steps of canonical_mesh(), in the order it takes them.

// Sizes first: no face at all, or more faces or input vertices than can be held.
void check_counts(const std::vector<Face>& faces, size_t n_vertices, const ImportLimits& limits) {
  if (faces.empty()) throw InputError(InputErrorKind::malformed, "the mesh has no faces");
  if (faces.size() > limits.max_faces)
    throw InputError(InputErrorKind::too_large, "the mesh has " + std::to_string(faces.size()) +
                                                    " faces; the limit is " +
                                                    std::to_string(limits.max_faces));
  if (n_vertices > size_t{std::numeric_limits<int32_t>::max()})
    throw InputError(InputErrorKind::too_large,
                     "the mesh has " + std::to_string(n_vertices) + " vertices");
}

// Every index, before any position is touched, so a bad index is reported as such and
// not as whatever lies behind it.
void check_indices(const std::vector<Face>& faces, size_t n_vertices) {
  for (size_t f = 0; f < faces.size(); ++f)
    for (int32_t i : faces[f]) {
      if (i < 0)
        throw InputError(InputErrorKind::malformed, "face " + std::to_string(f) +
                                                        " has a negative vertex index (" +
                                                        std::to_string(i) + ")");
      if (static_cast<size_t>(i) >= n_vertices)
        throw InputError(InputErrorKind::malformed,
                         "face " + std::to_string(f) + " refers to vertex " + std::to_string(i) +
                             ", but there are only " + std::to_string(n_vertices) + " vertices");
    }
}

struct WeldedVertices {
  std::vector<Eigen::Vector3d> positions;  // distinct, in metres, in order of first use
  std::vector<int32_t> of_input;           // per input vertex: its position, -1 if unused
};

// Welds the vertices that faces use, scaled to metres. Unused ones are dropped, but a
// non-finite coordinate anywhere means the input is broken, so those are checked too.
WeldedVertices weld_used_vertices(const std::vector<Eigen::Vector3d>& vertices_in_unit,
                                  const std::vector<Face>& faces, double metres_per_unit) {
  const size_t n_in = vertices_in_unit.size();
  const auto to_metres = [metres_per_unit](const Eigen::Vector3d& p) {
    return Eigen::Vector3d(positive_zero(p.x() * metres_per_unit),
                           positive_zero(p.y() * metres_per_unit),
                           positive_zero(p.z() * metres_per_unit));
  };
  const auto refuse_non_finite = [&](size_t v) {
    const Eigen::Vector3d& p = vertices_in_unit[v];
    char values[96];
    std::snprintf(values, sizeof values, "(%.9g, %.9g, %.9g)", p.x(), p.y(), p.z());
    throw InputError(InputErrorKind::malformed,
                     "vertex " + std::to_string(v) + " has a non-finite coordinate " + values);
  };
  PositionWelder welder(std::min(n_in, 3 * faces.size()));
  std::vector<int32_t> welded(n_in, -1);
  for (const Face& f : faces)
    for (int32_t i : f)
      if (welded[i] < 0) {
        const Eigen::Vector3d p = to_metres(vertices_in_unit[i]);
        if (!p.allFinite()) refuse_non_finite(i);
        welded[i] = welder.id(p);
      }
  for (size_t v = 0; v < n_in; ++v)
    if (welded[v] < 0 && !to_metres(vertices_in_unit[v]).allFinite()) refuse_non_finite(v);
  return {std::move(welder.positions()), std::move(welded)};
}

// The welded positions in lexicographic order: order[r] is the position of rank r,
// rank[p] the rank of position p.
struct PositionOrder {
  std::vector<int32_t> order, rank;
};
PositionOrder sort_positions(const std::vector<Eigen::Vector3d>& positions) {
  PositionOrder out;
  out.order.resize(positions.size());
  std::iota(out.order.begin(), out.order.end(), 0);
  std::sort(out.order.begin(), out.order.end(),
            [&](int32_t a, int32_t b) { return lexicographic_less(positions[a], positions[b]); });
  out.rank.resize(positions.size());
  for (size_t r = 0; r < out.order.size(); ++r) out.rank[out.order[r]] = static_cast<int32_t>(r);
  return out;
}

// The faces on ranks, each rotated to start at its smallest index (a rotation keeps
// the orientation); those with a repeated corner or zero area dropped and counted in
// *dropped. Throws when none is left.
std::vector<Face> drop_degenerate_faces(const std::vector<Face>& faces,
                                        const WeldedVertices& welded, const PositionOrder& sorted,
                                        size_t* dropped) {
  const std::vector<int32_t>& rank = sorted.rank;
  const std::vector<int32_t>& order = sorted.order;
  const std::vector<Eigen::Vector3d>& unique = welded.positions;
  std::vector<Face> kept;
  kept.reserve(faces.size());
  for (const Face& f : faces) {
    Face g{rank[welded.of_input[f[0]]], rank[welded.of_input[f[1]]], rank[welded.of_input[f[2]]]};
    if (g[0] == g[1] || g[1] == g[2] || g[0] == g[2] ||
        zero_area(unique[order[g[0]]], unique[order[g[1]]], unique[order[g[2]]])) {
      ++*dropped;
      continue;
    }
    const int first = (g[1] < g[0] && g[1] < g[2]) ? 1 : (g[2] < g[0] && g[2] < g[1]) ? 2 : 0;
    std::rotate(g.begin(), g.begin() + first, g.end());
    kept.push_back(g);
  }
  if (kept.empty())
    throw InputError(InputErrorKind::malformed,
                     "no face left: all " + std::to_string(faces.size()) +
                         " faces are degenerate (repeated corners or zero area)");
  return kept;
}

// Faces on the same three corners (each starts at its smallest index, as
// drop_degenerate_faces() leaves them). A face written twice the same way round is
// kept once: the copy only doubles its area and makes its edges non-manifold. Faces
// there both ways round are a double-sided surface (an exporter's "double-sided"
// option writes every face twice, once each way) when they are at least half the
// mesh: one of each pair is kept, (a, b, c) with b < c, for orient_faces_outward() to
// turn; fewer are left as they are (two solids that share a face). The kept faces keep
// their order; *dropped counts the others.
std::vector<Face> drop_repeated_faces(std::vector<Face> faces, size_t* dropped) {
  struct Key {
    std::array<int32_t, 3> corners;  // a, then the other two ascending
    bool reversed;                   // wound (a, c, b), c > b
    size_t face;
  };
  std::vector<Key> order(faces.size());
  for (size_t i = 0; i < faces.size(); ++i) {
    const Face& f = faces[i];
    order[i] = {{f[0], std::min(f[1], f[2]), std::max(f[1], f[2])}, f[1] > f[2], i};
  }
  std::sort(order.begin(), order.end(), [](const Key& x, const Key& y) {
    return std::tie(x.corners, x.reversed) < std::tie(y.corners, y.reversed);
  });
  std::vector<char> drop(faces.size(), 0);
  std::vector<size_t> twins;  // of each corner set there both ways, its reversed face
  size_t kept = faces.size();
  for (size_t g = 0; g < order.size();) {
    size_t end = g + 1;
    while (end < order.size() && order[end].corners == order[g].corners) ++end;
    // order[g, end): one corner set, the faces wound (a, b, c) with b < c first.
    for (size_t k = g + 1; k < end; ++k)
      if (order[k].reversed == order[k - 1].reversed) drop[order[k].face] = 1, --kept;
    if (order[end - 1].reversed && !order[g].reversed)
      twins.push_back(std::find_if(order.begin() + g, order.begin() + end, [](const Key& k) {
                        return k.reversed;
                      })->face);
    g = end;
  }
  if (4 * twins.size() >= kept)  // 2 · twins faces of the kept ones have a twin: at least half
    for (size_t i : twins) drop[i] = 1, --kept;
  *dropped = faces.size() - kept;
  size_t next = 0;
  for (size_t i = 0; i < faces.size(); ++i)
    if (!drop[i]) faces[next++] = faces[i];
  faces.resize(next);
  return faces;
}

// The vertices the kept faces use, in sorted order, and the faces renumbered onto them
// (vertices only degenerate faces used go; compaction keeps the sorted order). Throws
// when more distinct vertices remain than the limit allows.
std::vector<Eigen::Vector3d> compact_vertices(std::vector<Face>& kept,
                                              const std::vector<Eigen::Vector3d>& unique,
                                              const PositionOrder& sorted,
                                              const ImportLimits& limits) {
  std::vector<int32_t> new_index(unique.size(), -1);
  for (const Face& f : kept)
    for (int32_t i : f) new_index[i] = 0;
  int32_t next = 0;
  for (int32_t& i : new_index)
    if (i == 0) i = next++;
  if (static_cast<size_t>(next) > limits.max_vertices)
    throw InputError(InputErrorKind::too_large, "the mesh has " + std::to_string(next) +
                                                    " distinct vertices; the limit is " +
                                                    std::to_string(limits.max_vertices));
  std::vector<Eigen::Vector3d> vertices;
  vertices.reserve(next);
  for (size_t r = 0; r < sorted.order.size(); ++r)
    if (new_index[r] >= 0) vertices.push_back(unique[sorted.order[r]]);
  for (Face& f : kept)
    for (int32_t& i : f) i = new_index[i];
  return vertices;
}

void set_bounding_box(MeshInfo& info, const std::vector<Eigen::Vector3d>& vertices) {
  info.bbox_min = info.bbox_max = vertices.front();
  for (const Eigen::Vector3d& p : vertices) {
    info.bbox_min = info.bbox_min.cwiseMin(p);
    info.bbox_max = info.bbox_max.cwiseMax(p);
  }
}

}  // namespace

ImportedMesh canonical_mesh(const std::vector<Eigen::Vector3d>& vertices_in_unit,
                            const std::vector<Face>& faces, LengthUnit unit,
                            const ImportLimits& limits) {
  check_counts(faces, vertices_in_unit.size(), limits);
  check_indices(faces, vertices_in_unit.size());
  ImportedMesh out;
  out.info.unit = std::string(to_string(unit));
  {
    const WeldedVertices welded =
        weld_used_vertices(vertices_in_unit, faces, metres_per_unit(unit));
    const PositionOrder sorted = sort_positions(welded.positions);
    out.mesh.faces = drop_repeated_faces(
        drop_degenerate_faces(faces, welded, sorted, &out.info.degenerate_faces_dropped),
        &out.info.duplicate_faces_dropped);
    out.mesh.vertices = compact_vertices(out.mesh.faces, welded.positions, sorted, limits);
  }
  // Before the sort and the hash: a mesh and its mirror-wound copy are one geometry.
  // Swapping the last two corners keeps the smallest index first.
  out.info.faces_reoriented = orient_faces_outward(out.mesh.faces, out.mesh.vertices);
  std::sort(out.mesh.faces.begin(), out.mesh.faces.end());
  set_bounding_box(out.info, out.mesh.vertices);
  out.info.mesh_id = mesh_hash(out.mesh);
  return out;
}

}  // namespace quadgrasp
