// The canonical mesh in an answer (api/mesh_geometry_json.h, issue 13): decoded back, the
// positions are the vertices to float32 rounding about the box centre (also 1 km from the
// frame's origin), the triangles exactly the faces; and "include" is read from a JSON
// body and a query string, every wrong name refused with the known ones.
#include "api/mesh_geometry_json.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "api/base64.h"
#include "api/service_request.h"
#include "core/common/errors.h"
#include "core/shapes/mesh_generators.h"
#include "tests/support/base64_words.h"

namespace quadgrasp::api {
namespace {

float as_float(uint32_t w) {
  float f;
  std::memcpy(&f, &w, 4);
  return f;
}

void expect_decodes_to(const Mesh& mesh) {
  const Json j = mesh_geometry_json(mesh);
  EXPECT_EQ(j["encoding"], "base64-le");
  ASSERT_EQ(j["vertex_count"], mesh.vertices.size());
  ASSERT_EQ(j["triangle_count"], mesh.faces.size());
  Eigen::Vector3d lo = mesh.vertices[0], hi = lo;
  for (const auto& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const Eigen::Vector3d origin(j["origin"][0], j["origin"][1], j["origin"][2]);
  EXPECT_LT((origin - (lo + hi) / 2).norm(), 1e-12 * (1 + origin.norm()));
  // Valid base64 of exactly 12 bytes a vertex and a triangle (no partial word).
  const auto position_bytes = decode_base64(j["positions"].get<std::string>()),
             triangle_bytes = decode_base64(j["triangles"].get<std::string>());
  ASSERT_TRUE(position_bytes && triangle_bytes);
  EXPECT_EQ(position_bytes->size(), 12 * mesh.vertices.size());
  EXPECT_EQ(triangle_bytes->size(), 12 * mesh.faces.size());
  const std::vector<uint32_t> p = testing::base64_words(j["positions"]),
                              t = testing::base64_words(j["triangles"]);
  ASSERT_EQ(p.size(), 3 * mesh.vertices.size());
  ASSERT_EQ(t.size(), 3 * mesh.faces.size());
  const double size = (hi - lo).norm();
  double worst = 0;
  for (size_t k = 0; k < mesh.vertices.size(); ++k)
    for (int i = 0; i < 3; ++i)
      worst = std::max(worst, std::abs(origin[i] + as_float(p[3 * k + i]) - mesh.vertices[k][i]));
  EXPECT_LT(worst, 1e-7 * size);  // float32 about the centre: ~6e-8 of the object's size
  for (size_t f = 0; f < mesh.faces.size(); ++f)
    for (int i = 0; i < 3; ++i) ASSERT_EQ(t[3 * f + i], uint32_t(mesh.faces[f][i])) << f;
}

TEST(MeshGeometryJson, DecodesToTheMeshAtTheOriginAndOneKilometreAway) {
  Mesh sphere = make_sphere(0.04);
  expect_decodes_to(sphere);
  for (auto& v : sphere.vertices) v += Eigen::Vector3d(1000, -250, 3);
  expect_decodes_to(sphere);
  expect_decodes_to(make_box({0.05, 0.06, 0.1}));  // 12 triangles
}

TEST(MeshGeometryJson, AnEmptyMeshIsEmptyArrays) {
  const Json j = mesh_geometry_json(Mesh{});
  EXPECT_EQ(j["positions"], "");
  EXPECT_EQ(j["triangles"], "");
  EXPECT_EQ(j["vertex_count"], 0);
}

std::string segment_error(const Json& body) {
  try {
    parse_segment_request(body);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(MeshGeometryJson, IncludeIsReadFromJsonAndQueryAndWrongNamesAreRefused) {
  const std::string id(64, 'a');
  EXPECT_FALSE(parse_segment_request({{"mesh_id", id}}).geometry);
  EXPECT_FALSE(parse_segment_request({{"mesh_id", id}, {"include", Json::array()}}).geometry);
  EXPECT_TRUE(
      parse_segment_request({{"mesh_id", id}, {"include", {"geometry", "geometry"}}}).geometry);
  EXPECT_NE(
      segment_error({{"mesh_id", id}, {"include", "geometry"}}).find("include: must be an array"),
      std::string::npos);
  EXPECT_NE(segment_error({{"mesh_id", id}, {"include", {"geometry", "pressure"}}})
                .find("include[1]: must be one of geometry"),
            std::string::npos);
  EXPECT_NE(segment_error({{"mesh_id", id}, {"include", {1}}}).find("include[0]"),
            std::string::npos);
  EXPECT_TRUE(segment_request_from_query("b", MeshFormat::stl, {{"include", "geometry"}}).geometry);
  EXPECT_FALSE(segment_request_from_query("b", MeshFormat::stl, {}).geometry);
  for (const char* bad : {"", "geometry,", "Geometry", "geometry,faces"})
    EXPECT_THROW(segment_request_from_query("b", MeshFormat::stl, {{"include", bad}}), InputError)
        << "'" << bad << "'";
}

}  // namespace
}  // namespace quadgrasp::api
