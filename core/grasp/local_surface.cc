#include "core/grasp/local_surface.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/segmentation/face_clustering.h"

namespace quadgrasp {

RefitFrame refit_frame(const Mesh& mesh) {
  RefitFrame out;
  out.frame = normalized_frame(mesh);
  std::vector<double> edges;
  edges.reserve(mesh.faces.size());
  for (const Face& f : mesh.faces) {
    const Eigen::Vector3d &a = mesh.vertices[f[0]], &b = mesh.vertices[f[1]],
                          &c = mesh.vertices[f[2]];
    edges.push_back(std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()}));
  }
  if (!edges.empty()) {
    std::nth_element(edges.begin(), edges.begin() + edges.size() / 2, edges.end());
    out.half_face_size_m = edges[edges.size() / 2] / 2;
  }
  return out;
}

std::shared_ptr<const FaceOrder> FaceOrder::of(const TriangleBvh& bvh, size_t faces) {
  if (bvh.faces.size() != faces) return nullptr;
  auto order = std::make_shared<FaceOrder>();
  order->face_of_slot.resize(faces);
  order->slot_of_face.assign(faces, -1);
  for (size_t k = 0; k < faces; ++k) {
    const int32_t f = bvh.faces[k].face;
    if (f < 0 || size_t(f) >= faces || order->slot_of_face[f] >= 0) return nullptr;
    order->face_of_slot[k] = f;
    order->slot_of_face[f] = int32_t(k);
  }
  return order;
}

size_t FaceOrder::bytes() const {
  return sizeof(FaceOrder) + (slot_of_face.capacity() + face_of_slot.capacity()) * sizeof(int32_t);
}

FaceMoments::FaceMoments(const Mesh& mesh, const RefitFrame& refit,
                         std::shared_ptr<const FaceOrder> order)
    : mesh_(&mesh),
      refit_(refit),
      order_(order && order->face_of_slot.size() == mesh.faces.size() ? std::move(order) : nullptr),
      state_(std::make_unique<std::atomic<uint8_t>[]>((mesh.faces.size() >> kBlockBits) + 1)) {}

FaceMoments::Figures FaceMoments::figures(size_t f) const {
  const auto& corners = mesh_->faces[f];
  const Eigen::Vector3d &a = mesh_->vertices[corners[0]], &b = mesh_->vertices[corners[1]],
                        &c = mesh_->vertices[corners[2]];
  const NormalizedFrame& frame = refit_.frame;
  const Eigen::Vector3d centroid = (a + b + c) / 3, normal = (b - a).cross(c - a).normalized();
  return {triangle_moments(frame.to_normalized(a), frame.to_normalized(b), frame.to_normalized(c)),
          {centroid.x(), centroid.y(), centroid.z()},
          {normal.x(), normal.y(), normal.z()}};
}

bool FaceMoments::fill(int32_t block) const {
  uint8_t expected = kEmpty;
  if (!state_[block].compare_exchange_strong(expected, kBusy, std::memory_order_acquire))
    return expected == kReady;
  std::call_once(made_, [this] { faces_ = ScratchArray<Figures>(mesh_->faces.size()); });
  const size_t begin = size_t(block) << kBlockBits;
  const size_t end = std::min(mesh_->faces.size(), begin + (size_t(1) << kBlockBits));
  for (size_t k = begin; k < end; ++k)
    faces_[k] = figures(order_ ? size_t(order_->face_of_slot[k]) : k);
  state_[block].store(kReady, std::memory_order_release);
  return true;
}

size_t FaceMoments::kept() const {
  size_t n = 0;
  const size_t blocks = (mesh_->faces.size() >> kBlockBits) + 1;
  for (size_t b = 0; b < blocks; ++b)
    if (state_[b].load(std::memory_order_acquire) == kReady)
      n += std::min(mesh_->faces.size(), (b + 1) << kBlockBits) - (b << kBlockBits);
  return n;
}

size_t FaceMoments::bytes() const {
  // The room is made before a block turns ready (fill()), so a kept face means it is there.
  return kept() > 0 ? mesh_->faces.size() * sizeof(Figures) : 0;
}

void leaves_with_centroid_in_box(const TriangleBvh& bvh, const Eigen::Vector3d& lo,
                                 const Eigen::Vector3d& hi, std::vector<int32_t>& out) {
  if (bvh.nodes.empty()) return;
  // Far above the rounding of a centroid at any coordinate a mesh in metres has.
  constexpr double kMargin = 1e-9;
  const Eigen::Vector3d lo_m = lo.array() - kMargin, hi_m = hi.array() + kMargin;
  // A leaf whose box lies in [lo, hi] has every centroid within the margin of it, as
  // computed below (its rounding, a few ulps of the coordinates, is under the margin
  // where they are under 1e6 m): its faces go in untested, the same list.
  constexpr double kExact = 1e6;
  const bool exact = (lo.array().abs() < kExact).all() && (hi.array().abs() < kExact).all();
  // The same for an inner node: its subtree's faces are side by side in leaf order
  // (TriangleBvh::faces_under()).
  const auto leaf = [&](int32_t first, int32_t count) {
    for (int32_t k = first; k < first + count; ++k) {
      const TriangleBvh::Triangle t = bvh.triangle(k);
      const Eigen::Vector3d c = t.v0 + (t.e1 + t.e2) / 3;
      if ((c.array() >= lo_m.array()).all() && (c.array() <= hi_m.array()).all()) out.push_back(k);
    }
  };
  // Depth first: a node's children go on the stack last first; a child inside the box
  // as count −1 − its own count (its faces taken whole).
  struct Item {
    int32_t ref, count;
  };
  Item stack[TriangleBvh::kWalkStack];
  int top = 0;
  stack[top++] = {0, 0};
  while (top > 0) {
    const Item item = stack[--top];
    if (item.count > 0) {
      leaf(item.ref, item.count);
      continue;
    }
    if (item.count < 0) {
      const auto [first, end] = bvh.faces_under(item.ref, -1 - item.count);
      for (int32_t k = first; k < end; ++k) out.push_back(k);
      continue;
    }
    const TriangleBvh::Node& n = bvh.nodes[item.ref];
    for (int k = 3; k >= 0; --k) {
      if (n.count[k] < 0 || !n.meets(k, lo_m, hi_m)) continue;
      const bool inside = exact && n.lo[0][k] >= lo[0] && n.lo[1][k] >= lo[1] &&
                          n.lo[2][k] >= lo[2] && n.hi[0][k] <= hi[0] && n.hi[1][k] <= hi[1] &&
                          n.hi[2][k] <= hi[2];
      stack[top++] = {n.ref[k], inside ? -1 - n.count[k] : n.count[k]};
    }
  }
}

std::optional<LocalFit> fit_faces(const FaceMoments& moments, const std::vector<int32_t>& slots) {
  if (slots.empty()) return std::nullopt;
  QuadricMoments m;
  FaceMoments::Figures scratch;
  for (int32_t slot : slots) m += moments.in_slot(slot, scratch).moments;
  // A flat patch must be a plane: Taubin's answer for it is the squared plane, which
  // never changes sign and so is never entered. Same rule as the segmentation's.
  const PlaneFit plane = fit_plane(m);
  QuadricCoefficients f_N;
  const QuadricFit quadric = slots.size() < 12 ? QuadricFit{} : fit_quadric(m);
  const NormalizedFrame& frame = moments.refit().frame;
  const double scale_sq = frame.scale * frame.scale;
  double mean_sq;
  if (slots.size() < 12 ||
      plane.mean_sq_distance <= std::max(4 * quadric.mean_sq_distance, 1e-12 / scale_sq)) {
    f_N.setZero();
    f_N.segment<3>(6) = plane.R_NF.col(2);
    f_N[9] = -plane.R_NF.col(2).dot(plane.centroid);
    mean_sq = plane.mean_sq_distance;
  } else {
    f_N = quadric.coefficients;
    mean_sq = quadric.mean_sq_distance;
  }
  QuadricCoefficients f_O = to_object_frame(f_N, frame);
  // The sign from a sample of the faces: the fit's gradient against their normals.
  double agreement = 0;
  const size_t stride = std::max<size_t>(1, slots.size() / 16);
  for (size_t k = 0; k < slots.size(); k += stride) {
    const FaceMoments::Figures& face = moments.in_slot(slots[k], scratch);
    agreement += gradient(f_O, face.centroid()).normalized().dot(face.normal());
  }
  if (agreement < 0) f_O = -f_O;
  return LocalFit{f_O, std::sqrt(mean_sq) * frame.scale};
}

}  // namespace quadgrasp
