// The fitter of the object's FCL tree (collision_filter.cc): FCL's own OBB fit
// (detail::BVFitter<OBB>: the axes are the eigenvectors of the covariance of the
// triangles' corners, largest eigenvalue first; the box is the corners' extent along
// them, FCL's getExtentAndCenter()) with Eigen's closed-form 3×3 solver
// (SelfAdjointEigenSolver::computeDirect, in double) in place of FCL's eigen_old(), a
// Jacobi sweep that took 40 % of building the planning structures. The axes decide only
// how well the tree culls: every box holds its triangles whatever its axes, and the
// triangles decide whether the mesh is met. obb_fitter_test pins both: the boxes hold
// their triangles, and the trees answer the same collisions as FCL's own.
#pragma once

#include <fcl/geometry/bvh/BVH_model.h>

#include <Eigen/Eigenvalues>

namespace quadgrasp {

template <class S>
class ObbFitter final : public fcl::detail::BVFitterBase<fcl::OBB<S>> {
 public:
  void set(fcl::Vector3<S>* vertices, fcl::Triangle* triangles, fcl::BVHModelType) override {
    vertices_ = vertices, previous_ = nullptr, triangles_ = triangles;
  }
  void set(fcl::Vector3<S>* vertices, fcl::Vector3<S>* previous, fcl::Triangle* triangles,
           fcl::BVHModelType) override {
    vertices_ = vertices, previous_ = previous, triangles_ = triangles;
  }
  fcl::OBB<S> fit(unsigned int* indices, int n) override {
    fcl::OBB<S> bv;
    if (!(n == 1 && !previous_ && leaf_axes(triangles_[indices[0]], bv.axis)))
      covariance_axes(indices, n, bv.axis);
    fcl::getExtentAndCenter(vertices_, previous_, triangles_, indices, n, bv.axis, bv.To,
                            bv.extent);
    return bv;
  }
  void clear() override { vertices_ = previous_ = nullptr, triangles_ = nullptr; }

 private:
  // The covariance's eigenvectors, largest eigenvalue first (FCL's axes).
  void covariance_axes(unsigned int* indices, int n, fcl::Matrix3<S>& axis) const {
    fcl::Matrix3<S> covariance;
    fcl::getCovariance(vertices_, previous_, triangles_, indices, n, covariance);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen;
    eigen.computeDirect(covariance.template cast<double>());  // ascending eigenvalues
    axis.col(0) = eigen.eigenvectors().col(2).template cast<S>();
    axis.col(1) = eigen.eigenvectors().col(1).template cast<S>();
    axis.col(2) = axis.col(0).cross(axis.col(1));
  }
  // One triangle's own frame: its longest edge, the in-plane normal to it, its normal.
  bool leaf_axes(const fcl::Triangle& t, fcl::Matrix3<S>& axis) const {
    const Eigen::Vector3d a = vertices_[t[0]].template cast<double>();
    const Eigen::Vector3d b = vertices_[t[1]].template cast<double>();
    const Eigen::Vector3d c = vertices_[t[2]].template cast<double>();
    Eigen::Vector3d edge = b - a;
    if ((c - b).squaredNorm() > edge.squaredNorm()) edge = c - b;
    if ((a - c).squaredNorm() > edge.squaredNorm()) edge = a - c;
    // The normal's rounding (double, from float corners) tilts it off the edge by about
    // 1e-16 |edge|² / |normal|: a triangle more than 1e-6 of its longest edge high has
    // axes orthonormal far below float's resolution; a sliver or a point keeps the
    // covariance's axes.
    const Eigen::Vector3d normal = (b - a).cross(c - a);
    if (!(normal.norm() > 1e-6 * edge.squaredNorm())) return false;
    axis.col(0) = edge.normalized().template cast<S>();
    axis.col(2) = normal.normalized().template cast<S>();
    axis.col(1) = axis.col(2).cross(axis.col(0));
    return true;
  }

  fcl::Vector3<S>* vertices_ = nullptr;
  fcl::Vector3<S>* previous_ = nullptr;
  fcl::Triangle* triangles_ = nullptr;
};

}  // namespace quadgrasp
