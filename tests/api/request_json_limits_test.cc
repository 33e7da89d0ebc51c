// The API's defences for untrusted JSON: parse_request_json (depth, value count, packed
// mesh arrays, non-finite numbers), strict base64, and the request validation.
#include <gtest/gtest.h>

#include "api/base64.h"
#include "api/json_limits.h"
#include "api/mesh_request.h"
#include "api/service_request.h"
#include "core/common/errors.h"

namespace quadgrasp::api {
namespace {

std::string json_error_of(const std::string& text, const JsonLimits& limits = {}) {
  try {
    parse_request_json(text, limits);
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), InputErrorKind::invalid_argument);
    return e.what();
  }
  return "";
}

TEST(RequestJson, ParsesOrdinaryJsonAsNlohmannDoes) {
  const std::string text =
      R"({"a": [1, 2.5, "x", true, null, {"b": {}}], "c": -3, "d": 18446744073709551615})";
  EXPECT_EQ(parse_request_json(text), Json::parse(text));
}

TEST(RequestJson, RefusesDeepNestingBeforeBuildingIt) {
  EXPECT_NE(json_error_of(std::string(1'000'000, '[')).find("nested deeper than 32"),
            std::string::npos);
  EXPECT_EQ(json_error_of(std::string(32, '[') + std::string(32, ']')), "");
  EXPECT_NE(json_error_of(std::string(33, '[') + std::string(33, ']')).find("nested deeper"),
            std::string::npos);
}

TEST(RequestJson, RefusesTooManyValues) {
  JsonLimits limits;
  limits.max_values = 10;
  EXPECT_NE(json_error_of("[1,2,3,4,5,6,7,8,9,10,11]", limits).find("more than 10 values"),
            std::string::npos);
  EXPECT_EQ(json_error_of("[1,2,3,4,5,6,7,8,9]", limits), "");
}

TEST(RequestJson, RefusesNonFiniteNumbersAndNamesWhere) {
  // nlohmann refuses overflowing literals itself; the builder would catch any that got by.
  EXPECT_NE(
      json_error_of(R"({"gripper": {"friction": 1e999}})").find("number overflow parsing '1e999'"),
      std::string::npos);
  EXPECT_NE(json_error_of(R"({"levels": [0.001, -1e400]})").find("number overflow"),
            std::string::npos);
  EXPECT_NE(json_error_of(R"({"x": NaN})").find("not valid JSON"), std::string::npos);
  EXPECT_NE(json_error_of(R"({"x": Infinity})").find("not valid JSON"), std::string::npos);
  EXPECT_NE(json_error_of(R"({"x": 1,})").find("line 1, column"), std::string::npos);
}

TEST(RequestJson, PacksMeshArraysAndChecksTheirRows) {
  const Json j = parse_request_json(
      R"({"mesh": {"vertices": [[0, 0, 0], [1.5, 0, 0], [0, 1, -2]], "faces": [[0, 1, 2]]}})");
  const auto vertices = packed_vertices(j["mesh"]["vertices"]);
  ASSERT_TRUE(vertices);
  ASSERT_EQ(vertices->size(), 3u);
  EXPECT_EQ((*vertices)[1].x(), 1.5);
  EXPECT_EQ((*vertices)[2].z(), -2);
  const auto faces = packed_faces(j["mesh"]["faces"]);
  ASSERT_TRUE(faces);
  EXPECT_EQ((*faces)[0], (Face{0, 1, 2}));
  const auto payload = parse_mesh_json(j["mesh"], "mesh");
  EXPECT_EQ(std::get<MeshArrays>(payload).vertices.size(), 3u);

  EXPECT_NE(json_error_of(R"({"mesh": {"vertices": [[0, 0]]}})")
                .find("mesh.vertices[0]: must have 3 entries"),
            std::string::npos);
  EXPECT_NE(json_error_of(R"({"mesh": {"vertices": [[0, 0, 0, 0]]}})")
                .find("mesh.vertices[0]: must have 3 entries"),
            std::string::npos);
  EXPECT_NE(json_error_of(R"({"mesh": {"vertices": [[0, "1", 0]]}})")
                .find("mesh.vertices[0][1]: must be a number"),
            std::string::npos);
  EXPECT_NE(json_error_of(R"({"mesh": {"vertices": [0, 0, 0]}})")
                .find("mesh.vertices[0]: must be an array of 3"),
            std::string::npos);
  EXPECT_NE(json_error_of(R"({"mesh": {"faces": [[0, 1, -1]]}})")
                .find("mesh.faces[0][2]: vertex index out of range"),
            std::string::npos);
  EXPECT_NE(
      json_error_of(R"({"mesh": {"faces": [[0, 1, 2], [0, 1.5, 2]]}})").find("mesh.faces[1][1]"),
      std::string::npos);
  EXPECT_NE(json_error_of(R"({"obstacles": [{"mesh": {"faces": [[0, 1, 2], [[0]]]}}]})")
                .find("obstacles[0].mesh.faces[1]"),
            std::string::npos);
  // Packed arrays do not count against max_values: a 100k-vertex mesh is fine.
  std::string big = R"({"mesh": {"vertices": [)";
  for (int i = 0; i < 100'000; ++i) big += (i ? "," : "") + std::string("[1,2,3]");
  big += R"(], "faces": [[0,1,2]]}})";
  EXPECT_EQ(packed_vertices(parse_request_json(big)["mesh"]["vertices"])->size(), 100'000u);
}

TEST(Base64, DecodesWhatItEncodesAndNothingLoose) {
  for (const std::string& bytes : std::vector<std::string>{"", "f", "fo", "foo", "foob", "fooba",
                                                           "foobar", std::string("\0\xff\x10", 3)})
    EXPECT_EQ(decode_base64(encode_base64(bytes)), bytes);
  EXPECT_EQ(encode_base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(encode_base64("fo"), "Zm8=");
  Base64Error e;
  EXPECT_FALSE(decode_base64("Zm8", &e));  // unpadded
  EXPECT_NE(e.reason.find("multiple of 4"), std::string::npos);
  EXPECT_FALSE(decode_base64("Zm9v\nYmFy", &e));
  EXPECT_EQ(e.offset, 4u);
  EXPECT_NE(e.reason.find("whitespace"), std::string::npos);
  EXPECT_FALSE(decode_base64("Zm-v", &e));
  EXPECT_NE(e.reason.find("URL-safe"), std::string::npos);
  EXPECT_FALSE(decode_base64("Zm9=Zm9v", &e));  // padding inside
  EXPECT_FALSE(decode_base64("Zm9v=", &e));
  EXPECT_FALSE(decode_base64("Zm9=", &e));  // "fo" is "Zm8="
  EXPECT_FALSE(decode_base64("Zm-=", &e));
  EXPECT_FALSE(decode_base64("Zh==", &e));  // non-zero pad bits: "Zg==" is the encoding of "f"
  EXPECT_NE(e.reason.find("non-zero bits"), std::string::npos);
  EXPECT_EQ(decode_base64("Zg=="), "f");
}

TEST(ServiceRequest, ValidatesEveryFieldAndRefusesUnknownOnes) {
  const std::string id(64, 'a');
  auto plan_error = [&](const Json& body) {
    try {
      parse_plan_request(body);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const auto r = parse_plan_request({{"mesh_id", id},
                                     {"levels", {0.004, 0.001, 0.004}},
                                     {"max_grasps", 3},
                                     {"contact_model", "mesh"}});
  EXPECT_EQ(r.levels, (std::vector<double>{0.001, 0.004}));
  EXPECT_EQ(r.max_grasps, 3u);
  EXPECT_EQ(r.contact_model, ContactModelKind::mesh);
  EXPECT_EQ(levels_key(r.levels), "0.001,0.0040000000000000001");
  EXPECT_FALSE(r.allow_non_force_closure);
  EXPECT_TRUE(parse_plan_request({{"mesh_id", id}, {"allow_non_force_closure", true}})
                  .allow_non_force_closure);
  EXPECT_NE(plan_error({{"mesh_id", id}, {"allow_non_force_closure", "yes"}})
                .find("allow_non_force_closure"),
            std::string::npos);
  EXPECT_NE(plan_error({{"mesh_id", id}, {"max_grasps", 1001}}).find("max_grasps"),
            std::string::npos);
  EXPECT_NE(plan_error({{"mesh_id", id}, {"max_grasps", 2.5}}).find("max_grasps"),
            std::string::npos);
  EXPECT_NE(plan_error({{"mesh_id", id}, {"contact_model", "exact"}}).find("contact_model"),
            std::string::npos);
  EXPECT_NE(plan_error({{"mesh_id", id}, {"unit", "mm"}}).find("unit"), std::string::npos);
  EXPECT_NE(plan_error({{"mesh_id", "ABC"}}).find("mesh_id"), std::string::npos);
  EXPECT_NE(
      plan_error({{"mesh_id", id}, {"mesh", {{"format", "stl"}, {"data", ""}}}}).find("not both"),
      std::string::npos);
  EXPECT_NE(
      plan_error({{"mesh_id", id}, {"gripper", {{"closing_dept", 0.001}}}}).find("closing_dept"),
      std::string::npos);
  EXPECT_NE(plan_error({{"mesh_id", id}, {"levels", Json::array()}}).find("levels"),
            std::string::npos);
  EXPECT_NE(plan_error({{"mesh", {{"format", "stl"}, {"data", "QQ=="}, {"unit", "mm"}}}})
                .find("mesh.unit: unknown"),
            std::string::npos);
  const auto raw = plan_request_from_query(
      "bytes", MeshFormat::stl, {{"unit", "mm"}, {"max_grasps", "4"}, {"levels", "0.002"}});
  EXPECT_EQ(raw.mesh.unit, LengthUnit::mm);
  EXPECT_EQ(raw.max_grasps, 4u);
  EXPECT_FALSE(raw.allow_non_force_closure);
  EXPECT_TRUE(plan_request_from_query("b", MeshFormat::stl, {{"allow_non_force_closure", "true"}})
                  .allow_non_force_closure);
  EXPECT_THROW(
      plan_request_from_query("b", MeshFormat::stl, {{"allow_non_force_closure", "maybe"}}),
      InputError);
  EXPECT_THROW(plan_request_from_query("b", MeshFormat::stl, {{"max_grasps", "4x"}}), InputError);
  EXPECT_THROW(plan_request_from_query("b", MeshFormat::stl, {{"unit", "mm"}, {"unit", "m"}}),
               InputError);
  EXPECT_THROW(plan_request_from_query("b", std::nullopt, {}), InputError);
  EXPECT_THROW(segment_request_from_query("b", MeshFormat::stl, {{"face_ids", "yes"}}), InputError);
}

}  // namespace
}  // namespace quadgrasp::api
