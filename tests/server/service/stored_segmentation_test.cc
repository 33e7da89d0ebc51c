// server/service/stored_segmentation.h: a segmentation comes back bit for bit, and a
// value that is damaged, for another mesh or levels, or malformed for the mesh is refused.
#include "server/service/stored_segmentation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>

#include "core/common/sha256.h"
#include "core/import/mesh_canonical.h"
#include "core/shapes/mesh_generators.h"

namespace quadgrasp::server {
namespace {

struct Segmented {
  ImportedMesh mesh;
  std::vector<double> levels;
  std::string key;
  Segmentation segmentation;
};

Segmented segmented_bottle() {
  const Mesh bottle = make_pet_bottle();
  Segmented s{canonical_mesh(bottle.vertices, bottle.faces, LengthUnit::m, {}), {}, {}, {}};
  SegmentationOptions options;
  s.levels = options.levels_m;
  s.key = "levels-under-test";
  s.segmentation = segment(s.mesh.mesh, options);
  return s;
}

const Segmented& bottle() {
  static const Segmented s = segmented_bottle();
  return s;
}

bool same_bits(const double* a, const double* b, size_t n) {
  return std::memcmp(a, b, n * sizeof(double)) == 0;  // NaN radii compare too
}

TEST(StoredSegmentation, ComesBackBitForBit) {
  const Segmented& b = bottle();
  const std::string value = encode_stored_segmentation(b.segmentation, b.mesh, b.key);
  std::string why;
  const auto back = decode_stored_segmentation(value, b.mesh, b.key, b.levels, &why);
  ASSERT_TRUE(back) << why;
  EXPECT_EQ(back->merges, b.segmentation.merges);
  EXPECT_EQ(back->fits, b.segmentation.fits);
  ASSERT_EQ(back->levels.size(), b.segmentation.levels.size());
  for (size_t l = 0; l < b.levels.size(); ++l) {
    const SegmentationLevel &x = back->levels[l], &y = b.segmentation.levels[l];
    EXPECT_EQ(x.max_error_m, y.max_error_m);
    ASSERT_EQ(x.clusters.size(), y.clusters.size());
    for (size_t i = 0; i < x.clusters.size(); ++i) {
      const Cluster &c = x.clusters[i], &d = y.clusters[i];
      EXPECT_EQ(c.id, d.id);
      EXPECT_EQ(c.form.type, d.form.type);
      EXPECT_TRUE(same_bits(c.form.center.data(), d.form.center.data(), 3));
      EXPECT_TRUE(same_bits(c.form.R_CO.data(), d.form.R_CO.data(), 9));
      EXPECT_TRUE(same_bits(c.form.q.data(), d.form.q.data(), 3));
      EXPECT_TRUE(same_bits(c.form.radii.data(), d.form.radii.data(), 3));
      EXPECT_TRUE(same_bits(c.form.extent_min.data(), d.form.extent_min.data(), 3));
      EXPECT_TRUE(same_bits(c.form.extent_max.data(), d.form.extent_max.data(), 3));
      EXPECT_TRUE(same_bits(c.coefficients.data(), d.coefficients.data(), 10));
      EXPECT_EQ(c.rms_error_m, d.rms_error_m);
      EXPECT_EQ(c.area_m2, d.area_m2);
      EXPECT_EQ(c.faces, d.faces);
      EXPECT_EQ(c.vertices, d.vertices);
    }
    ASSERT_EQ(x.boundaries.size(), y.boundaries.size());
    for (size_t i = 0; i < x.boundaries.size(); ++i) {
      EXPECT_EQ(x.boundaries[i].a, y.boundaries[i].a);
      EXPECT_EQ(x.boundaries[i].b, y.boundaries[i].b);
      EXPECT_EQ(x.boundaries[i].vertices, y.boundaries[i].vertices);
    }
  }
  // Much smaller than the mesh's own planning structures (~0.9 KB a face).
  EXPECT_LT(double(value.size()) / double(b.mesh.mesh.faces.size()), 40.0);
}

TEST(StoredSegmentation, RefusesDamage) {
  const Segmented& b = bottle();
  const std::string value = encode_stored_segmentation(b.segmentation, b.mesh, b.key);
  std::string why;
  for (size_t n : {size_t{0}, size_t{10}, value.size() / 2, value.size() - 1})
    EXPECT_FALSE(decode_stored_segmentation(value.substr(0, n), b.mesh, b.key, b.levels, &why));
  for (size_t i = 0; i < value.size(); i += 997) {
    std::string bad = value;
    bad[i] = char(bad[i] ^ 0x01);
    EXPECT_FALSE(decode_stored_segmentation(bad, b.mesh, b.key, b.levels, &why)) << i;
  }
}

TEST(StoredSegmentation, RefusesAnotherMeshOrOtherLevels) {
  const Segmented& b = bottle();
  const std::string value = encode_stored_segmentation(b.segmentation, b.mesh, b.key);
  std::string why;
  EXPECT_FALSE(decode_stored_segmentation(value, b.mesh, "other-levels", b.levels, &why));
  EXPECT_EQ(why, "at other levels");
  ImportedMesh other = b.mesh;
  other.info.mesh_id[0] = other.info.mesh_id[0] == 'a' ? 'b' : 'a';
  EXPECT_FALSE(decode_stored_segmentation(value, other, b.key, b.levels, &why));
  EXPECT_EQ(why, "of another mesh");
  std::vector<double> fewer(b.levels.begin(), b.levels.end() - 1);
  EXPECT_FALSE(decode_stored_segmentation(value, b.mesh, b.key, fewer, &why));
}

// Well-formed bytes with a valid digest but a body that does not fit the mesh: what a
// writer with another segmenter, or a bug, would leave. The digest is recomputed after
// the change, so only the structural checks stand between it and a plan.
std::string with_digest(std::string body) {
  const Sha256::Digest d = sha256(body);
  body.append(reinterpret_cast<const char*>(d.data()), d.size());
  return body;
}

TEST(StoredSegmentation, RefusesAWellSealedValueThatDoesNotFitTheMesh) {
  const Segmented& b = bottle();
  Segmentation s = b.segmentation;
  std::string why;
  auto refused = [&](const Segmentation& bad) {
    std::string value = encode_stored_segmentation(bad, b.mesh, b.key);
    value = with_digest(value.substr(0, value.size() - 32));
    return !decode_stored_segmentation(value, b.mesh, b.key, b.levels, &why);
  };
  ASSERT_FALSE(refused(s)) << why;
  Segmentation twice = s;  // a face in two clusters (kept sorted in both)
  auto& second = twice.levels[0].clusters.at(1).faces;
  const int32_t shared = twice.levels[0].clusters[0].faces.front();
  second.insert(std::lower_bound(second.begin(), second.end(), shared), shared);
  EXPECT_TRUE(refused(twice));
  EXPECT_EQ(why, "a face in two clusters");
  Segmentation missing = s;  // a face in no cluster
  missing.levels[0].clusters[0].faces.pop_back();
  EXPECT_TRUE(refused(missing));
  EXPECT_EQ(why, "a face in no cluster");
  Segmentation beyond = s;  // a vertex index past the mesh
  beyond.levels[1].clusters[0].vertices.back() = int32_t(b.mesh.mesh.vertices.size());
  EXPECT_TRUE(refused(beyond));
  Segmentation nan = s;  // a coefficient that is not a number
  nan.levels[2].clusters[0].coefficients[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(refused(nan));
  Segmentation dangling = s;  // a boundary with a cluster that does not exist
  if (!dangling.levels[0].boundaries.empty()) {
    dangling.levels[0].boundaries.back().b = int32_t(dangling.levels[0].clusters.size());
    EXPECT_TRUE(refused(dangling));
  }
}

}  // namespace
}  // namespace quadgrasp::server
