// Quadrics fitted to the mesh right under a pad: the `quadric` contact model's surface.
//
// A cluster's quadric is a compromise over the whole cluster: the 1 mm waist cluster
// of a PET bottle spans ±20 mm and its hyperboloid misses the waist's bottom by
// 0.5 mm, enough to turn the true two-patch contact (CC2) into one patch and cost 10 %
// of e_n. So the pad first touches the cluster's quadric, and then the target's faces
// within reach of the pad (its footprint, from 3 mm before the first touch to 3 mm past
// the closing depth) are fitted again, one quadric per target cluster, from the moments
// of each face (computed once per plan): the pad's rays are cast on those. Few faces
// (< 12) give a plane fit. Where no quadric fits the faces under a pad (a cap's rim and
// the flare below it, rms error over a tenth of the closing depth) the caller presses
// that pad on the mesh instead. Pure functions, besides what FaceMoments keeps.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "core/common/mesh.h"
#include "core/common/scratch_array.h"
#include "core/geometry/quadric_fit.h"
#include "core/geometry/quadric_moments.h"
#include "core/geometry/triangle_bvh.h"

namespace quadgrasp {

// What the refit needs of the whole mesh, computed once per mesh: the frame its moments
// are taken in and the faces' typical size. The per-face figures are not kept with the
// mesh (they would cost a cached mesh 328 B a face): FaceMoments computes them as asked.
struct RefitFrame {
  NormalizedFrame frame;
  double half_face_size_m = 0;  // half the median longest edge
};
RefitFrame refit_frame(const Mesh& mesh);

// An order of a mesh's faces: a TriangleBvh's leaf order (the order
// leaves_with_centroid_in_box() lists them in), face ↔ place, 8 B a face. of() gives
// none (null) for a BVH that does not list every one of the `faces` faces exactly once.
// Immutable: shared by the FaceMoments of one mesh (PlanningContext::face_order keeps it).
struct FaceOrder {
  std::vector<int32_t> slot_of_face, face_of_slot;
  static std::shared_ptr<const FaceOrder> of(const TriangleBvh& bvh, size_t faces);
  size_t bytes() const;
};

// What the refit needs per face: its moments in the RefitFrame, its centroid and unit
// outward (counter-clockwise) normal in O, metres. Computed when first asked for, a
// block of 32 faces at a time, and kept while the object lives: a plan asks for the
// same faces many times over (a pad's ~300 per evaluation, ~500 evaluations: ~90 % of
// the 19k-face bottle's faces, once each), and the planner keeps the object of the mesh
// planned last for its next plan (kept_face_moments()). The same bits as computing every
// face at once. Given a FaceOrder, the faces are kept in it: in a BVH's leaf order a
// block is 32 faces side by side on the surface and a pad's faces lie together in
// memory (the figures are 328 B a face: asked for by face index they are a cache miss
// each). Thread-safe: any number of threads may ask at once; a thread that finds the
// block being filled by another computes its face into `scratch` rather than wait. The
// mesh must outlive it (the frame is copied, the order shared).
class FaceMoments {
 public:
  struct Figures {
    QuadricMoments moments;
    std::array<double, 3> p_OC, n_O;  // centroid, normal
    using Vector = Eigen::Map<const Eigen::Vector3d>;
    Vector centroid() const { return Vector(p_OC.data()); }
    Vector normal() const { return Vector(n_O.data()); }
  };
  // order: of `mesh`'s faces, to keep them in; null keeps them in face order.
  FaceMoments(const Mesh& mesh, const RefitFrame& refit,
              std::shared_ptr<const FaceOrder> order = nullptr);
  FaceMoments(const FaceMoments&) = delete;
  FaceMoments& operator=(const FaceMoments&) = delete;

  // Face f's figures: the kept ones, or `scratch` holding them.
  const Figures& face(int32_t f, Figures& scratch) const { return in_slot(slot_of(f), scratch); }
  // Where face f is kept (its place in the order), and the figures kept there: a caller
  // that walks faces in the order's own sequence (a BVH's leaf order) names them by
  // place and skips the lookup (a cache miss a face).
  int32_t slot_of(int32_t f) const { return order_ ? order_->slot_of_face[f] : f; }
  // The same, for face f found at leaf position `leaf` of a BVH of this mesh: that
  // place when the order is that BVH's leaf order (the planner's), else looked up.
  int32_t slot_of(int32_t f, int32_t leaf) const {
    if (!order_) return f;
    return order_->face_of_slot[leaf] == f ? leaf : order_->slot_of_face[f];
  }
  const Figures& in_slot(int32_t slot, Figures& scratch) const {
    const int32_t block = slot >> kBlockBits;
    if (state_[block].load(std::memory_order_acquire) == kReady || fill(block)) return faces_[slot];
    return scratch = figures(size_t(order_ ? order_->face_of_slot[slot] : slot));
  }
  const RefitFrame& refit() const { return refit_; }
  // How many faces are kept (for tests and benchmarks).
  size_t kept() const;
  // The bytes of its room for every face: 0 until a face is asked for (the order is
  // its owner's).
  size_t bytes() const;

 private:
  static constexpr uint8_t kEmpty = 0, kBusy = 1, kReady = 2;
  static constexpr int kBlockBits = 5;
  Figures figures(size_t f) const;
  // Computes the block's faces and returns true, or false when another thread has it.
  bool fill(int32_t block) const;

  const Mesh* mesh_;
  RefitFrame refit_;
  std::shared_ptr<const FaceOrder> order_;         // the faces' places in faces_; null: face order
  std::unique_ptr<std::atomic<uint8_t>[]> state_;  // per block: kEmpty, kBusy, kReady
  // Room for every face, made when the first block is filled (a plan whose contacts all
  // come from the evaluation cache asks for none: ~0.1 ms of mapping saved), written
  // only where asked, a block before its state turns kReady. On huge pages: a page fault
  // costs ~9 µs on this VM, and a plan would take 1,500 of 4 KiB for the 19k-face bottle
  // (the server maps every array of its own).
  mutable std::once_flag made_;
  mutable ScratchArray<Figures> faces_;
};

// The faces whose centroid lies in the axis-aligned box [lo, hi] (O, metres), by their
// leaf positions k (bvh.faces[k].face is the face), ascending; the box is grown by
// 1e-9 m, so every face whose exact centroid (FaceMoments::centroids) is inside is among
// them, for the caller's exact test.
void leaves_with_centroid_in_box(const TriangleBvh& bvh, const Eigen::Vector3d& lo,
                                 const Eigen::Vector3d& hi, std::vector<int32_t>& out);

// Taubin fit of the faces (a plane fit for fewer than 12), in O, signed so that f > 0
// outside (the faces' counter-clockwise normals), and its rms error. nullopt for no face.
// The faces by their places in `moments` (FaceMoments::slot_of()).
struct LocalFit {
  QuadricCoefficients f_O;
  double rms_error_m = 0;
};
std::optional<LocalFit> fit_faces(const FaceMoments& moments, const std::vector<int32_t>& slots);

}  // namespace quadgrasp
