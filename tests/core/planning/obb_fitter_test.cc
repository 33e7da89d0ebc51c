// The object tree's fitter (obb_fitter.h) against what it replaces: every box holds the
// triangles below it, and the tree answers the same collisions as one FCL fits itself.
#include "core/planning/obb_fitter.h"

#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "core/shapes/mesh_generators.h"

namespace quadgrasp {
namespace {

using Tree = fcl::BVHModel<fcl::OBBf>;

Eigen::AlignedBox3f bounds(const Mesh& mesh) {
  Eigen::AlignedBox3f box;
  for (const Eigen::Vector3d& v : mesh.vertices) box.extend(v.cast<float>());
  return box;
}

std::shared_ptr<Tree> tree(const Mesh& mesh, bool ours) {
  auto model = std::make_shared<Tree>();
  if (ours) model->bv_fitter = std::make_shared<ObbFitter<float>>();
  std::vector<fcl::Vector3f> vertices;
  for (const Eigen::Vector3d& v : mesh.vertices) vertices.push_back(v.cast<float>());
  std::vector<fcl::Triangle> triangles;
  for (const Face& f : mesh.faces) triangles.emplace_back(f[0], f[1], f[2]);
  model->beginModel(int(triangles.size()), int(vertices.size()));
  model->addSubModel(vertices, triangles);
  model->endModel();
  return model;
}

// The triangles below node `id`; checks that its box holds their corners.
std::vector<int> check_node(const Tree& t, int id, float tolerance, int& failures) {
  const fcl::BVNode<fcl::OBBf>& node = t.getBV(id);
  std::vector<int> below;
  if (node.isLeaf()) {
    below.push_back(node.primitiveId());
  } else {
    below = check_node(t, node.leftChild(), tolerance, failures);
    const std::vector<int> right = check_node(t, node.rightChild(), tolerance, failures);
    below.insert(below.end(), right.begin(), right.end());
  }
  const fcl::OBBf& box = node.bv;
  if (!(box.axis.transpose() * box.axis).isIdentity(1e-5f)) ++failures;
  for (int face : below)
    for (int k = 0; k < 3; ++k) {
      const fcl::Vector3f local =
          box.axis.transpose() * (t.vertices[t.tri_indices[face][k]] - box.To);
      if ((local.cwiseAbs() - box.extent).maxCoeff() > tolerance) ++failures;
    }
  return below;
}

std::vector<std::pair<std::string, Mesh>> meshes() {
  auto all = example_meshes();
  all.emplace_back("box of 12 triangles", make_box({0.1, 0.05, 0.02}));
  // Flat and degenerate: a square of two triangles, a triangle with two corners in one
  // place, a sliver 0.1 µm high on a 10 cm base, and a long thin rod.
  Mesh flat;
  flat.vertices = {{0, 0, 0},       {0.1, 0, 0},     {0.1, 0.1, 0},     {0, 0.1, 0},
                   {0.05, 0.05, 0}, {0, 0.02, 0.01}, {0.1, 0.03, 0.02}, {0.05, 0.025, 0.0150001}};
  flat.faces = {{0, 1, 2}, {0, 2, 3}, {0, 4, 4}, {5, 6, 7}};
  all.emplace_back("flat", flat);
  all.emplace_back("rod", make_cylinder(0.002, 0.3));
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(3, -2, 1);
  all.emplace_back("bottle 3 m out", transformed(make_pet_bottle(), far));
  return all;
}

TEST(ObbFitter, EveryBoxHoldsTheTrianglesBelowIt) {
  for (const auto& [name, mesh] : meshes()) {
    const auto t = tree(mesh, true);
    ASSERT_EQ(t->getNumBVs(), 2 * int(mesh.faces.size()) - 1) << name;
    // Float rounding: a few units in the last place of the farthest corner.
    const Eigen::AlignedBox3f around = bounds(mesh);
    const float reach = around.min().cwiseAbs().cwiseMax(around.max().cwiseAbs()).norm();
    int failures = 0;
    const std::vector<int> all = check_node(*t, 0, 1e-6f * reach, failures);
    EXPECT_EQ(all.size(), mesh.faces.size()) << name;
    EXPECT_EQ(failures, 0) << name;
  }
}

// Random boxes around each mesh, from slivers to larger than it, in any orientation:
// the two trees must say the same, and both answers must occur often.
TEST(ObbFitter, TheTreeAnswersTheCollisionsOfFclsOwn) {
  std::mt19937 random(7);
  std::uniform_real_distribution<float> unit(-1, 1), positive(0.001f, 1);
  for (const auto& [name, mesh] : meshes()) {
    const auto ours = tree(mesh, true), fcls = tree(mesh, false);
    const Eigen::AlignedBox3f around = bounds(mesh);
    const fcl::Vector3f mid = around.center(), half = around.diagonal() / 2;
    const float size = around.diagonal().norm();
    int hits = 0, misses = 0;
    for (int trial = 0; trial < 2000; ++trial) {
      const fcl::Vector3f edges(size * positive(random) * positive(random),
                                size * positive(random) * positive(random),
                                size * positive(random) * positive(random));
      const auto box = std::make_shared<fcl::Boxf>(edges);
      fcl::Transform3f X = fcl::Transform3f::Identity();
      X.linear() = Eigen::Quaternionf(unit(random), unit(random), unit(random), unit(random))
                       .normalized()
                       .toRotationMatrix();
      X.translation() =
          mid + 1.3f * half.cwiseProduct(fcl::Vector3f(unit(random), unit(random), unit(random)));
      bool answer[2];
      for (int k = 0; k < 2; ++k) {
        fcl::CollisionRequestf request;
        fcl::CollisionResultf result;
        fcl::collide(k ? fcls.get() : ours.get(), fcl::Transform3f::Identity(), box.get(), X,
                     request, result);
        answer[k] = result.isCollision();
      }
      EXPECT_EQ(answer[0], answer[1]) << name << ", trial " << trial;
      ++(answer[0] ? hits : misses);
    }
    EXPECT_GT(hits, 100) << name;
    EXPECT_GT(misses, 100) << name;
  }
}

}  // namespace
}  // namespace quadgrasp
