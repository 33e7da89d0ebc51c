// The C++ client (clients/cpp/quadgrasp_client.h) against a real `quadgrasp serve` on a
// loopback port: every upload form, by id, score, GET / DELETE, and errors that carry
// the problem+json. The curl and Python clients: tests/clients_test.sh.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "clients/cpp/quadgrasp_client.h"
#include "core/import/mesh_import.h"
#include "core/shapes/mesh_generators.h"
#include "tests/support/server_process.h"

namespace quadgrasp {
namespace {

using client::Json;
using client::MeshArrays;
using client::MeshFile;
using client::MeshId;

// A small hourglass (waist r 20 mm at z = 0), as the shipped example.
const Mesh& hourglass() {
  static const Mesh mesh = make_hourglass(0.02, 0.03, 0.05, 0.5);
  return mesh;
}
MeshFile hourglass_stl() {
  return {to_binary_stl(hourglass()), "stl"};
}

client::Client client_of(const testing::ServerProcess& server, const std::string& key = "") {
  client::ClientConfig config;
  config.url = "http://127.0.0.1:" + std::to_string(server.port());
  config.api_key = key;
  return client::Client(config);
}

// The error a call throws; fails the test if it throws none.
template <class F>
client::Error error_of(F&& call) {
  try {
    call();
  } catch (const client::Error& e) {
    return e;
  }
  ADD_FAILURE() << "no client::Error thrown";
  return client::Error(-1, "", "", "", nullptr);
}

TEST(CppClient, RawStlBase64AndArraysGiveOneMeshIdServedFromTheCache) {
  testing::ServerProcess server;
  auto c = client_of(server);
  const Json raw = c.segment(hourglass_stl());
  ASSERT_EQ(raw["mesh_id"].get<std::string>().size(), 64u);
  EXPECT_FALSE(raw["cached"].get<bool>());
  EXPECT_EQ(raw["levels"].size(), 4u);

  client::SegmentOptions as_json;
  as_json.upload = client::Upload::json;
  const Json b64 = c.segment(hourglass_stl(), as_json);
  EXPECT_EQ(b64["mesh_id"], raw["mesh_id"]);
  EXPECT_TRUE(b64["cached"].get<bool>());

  // The STL's float32 vertices, welded, as arrays: the same geometry, the same id.
  ImportOptions import;
  const ImportedMesh welded = import_mesh(hourglass_stl().bytes, import);
  MeshArrays arrays;
  for (const auto& v : welded.mesh.vertices) arrays.vertices.push_back({v.x(), v.y(), v.z()});
  for (const auto& f : welded.mesh.faces) arrays.faces.push_back({f[0], f[1], f[2]});
  const Json from_arrays = c.plan(arrays, {});
  EXPECT_EQ(from_arrays["mesh_id"], raw["mesh_id"]);
  EXPECT_TRUE(from_arrays["cached"].get<bool>());
}

TEST(CppClient, QueryOptionsReachTheServerOnARawUpload) {
  testing::ServerProcess server;
  auto c = client_of(server);
  client::SegmentOptions options;
  options.levels = {0.004, 0.001};
  options.unit = "mm";
  // The hourglass written in millimetres, sent as PLY (application/octet-stream +
  // ?format=ply): same mesh once scaled.
  const Json answer = c.segment(MeshFile{to_binary_ply(hourglass(), 1000), "ply"}, options);
  ASSERT_EQ(answer["levels"].size(), 2u);
  EXPECT_DOUBLE_EQ(answer["levels"][0]["max_error"].get<double>(), 0.001);
  EXPECT_DOUBLE_EQ(answer["levels"][1]["max_error"].get<double>(), 0.004);
  EXPECT_EQ(answer["mesh"]["unit"], "mm");
  EXPECT_NEAR(answer["mesh"]["bbox_max"][2].get<double>(), 0.05, 1e-6);  // metres
}

TEST(CppClient, PlanFindsTheWaistThenPlansByIdWithAnotherGripper) {
  testing::ServerProcess server;
  auto c = client_of(server);
  client::PlanOptions options;
  options.max_grasps = 3;
  options.contact_model = "quadric";
  const Json plan = c.plan(hourglass_stl(), options);
  ASSERT_FALSE(plan["grasps"].empty());
  const Json& best = plan["grasps"][0];
  EXPECT_EQ(best["source"]["type"], "one_sheet_hyperboloid");
  EXPECT_NEAR(best["pose"]["position"][2].get<double>(), 0.0, 0.002);  // the waist, z = 0
  EXPECT_LE(plan["grasps"].size(), 3u);

  client::PlanOptions narrow;
  narrow.gripper = {{"pad_width", 0.016}};
  narrow.max_grasps = 1;
  const Json again = c.plan(MeshId{plan["mesh_id"]}, narrow);
  EXPECT_TRUE(again["cached"].get<bool>());
  EXPECT_DOUBLE_EQ(again["gripper"]["pad_width"].get<double>(), 0.016);
  EXPECT_EQ(again["grasps"].size(), 1u);

  // Scoring the planned pose reproduces its index (same pose, same contact model).
  const Json scored = c.score(MeshId{plan["mesh_id"]}, best);
  EXPECT_TRUE(scored["rejected"].is_null());
  EXPECT_NEAR(scored["grasp"]["stability_index"].get<double>(),
              best["stability_index"].get<double>(), 1e-3 * best["stability_index"].get<double>());
}

// issue 11's fields: support and rank_by fit a raw upload's query; an object, gravity,
// a tolerance (or null: off) and min_separation go as JSON; the answer echoes them.
TEST(CppClient, ObjectSupportAndRankingReachTheServer) {
  testing::ServerProcess server;
  auto c = client_of(server);
  client::PlanOptions raw;
  raw.support = "lowest";
  raw.rank_by = "epsilon";
  raw.max_grasps = 2;
  const Json a = c.plan(hourglass_stl(), raw);
  EXPECT_EQ(a["rank_by"], "epsilon");
  EXPECT_EQ(a["support"]["normal"], Json::array({0.0, 0.0, 1.0}));
  EXPECT_FALSE(a.contains("object"));

  client::PlanOptions full;
  full.object = {{"density", 1000}};
  full.gravity = std::array<double, 3>{0, 0, -9.8};
  full.pose_tolerance = Json(nullptr);
  full.min_separation = {{"position", 0.01}};
  full.gripper = {{"max_grip_force", 25}};
  full.max_grasps = 2;
  const Json b = c.plan(hourglass_stl(), full);
  EXPECT_EQ(b["object"]["mass_from"], "density");
  EXPECT_EQ(b["gravity"], Json::array({0.0, 0.0, -9.8}));
  EXPECT_TRUE(b["pose_tolerance"].is_null());
  EXPECT_EQ(b["min_separation"]["position"], 0.01);
  EXPECT_EQ(b["gripper"]["max_grip_force"], 25.0);

  client::ScoreOptions score;
  score.object = {{"mass", 0.2}};
  score.support = "lowest";
  const Json s = c.score(MeshId{b["mesh_id"].get<std::string>()}, b["grasps"][0], score);
  EXPECT_EQ(s["object"]["mass"], 0.2);
  EXPECT_TRUE(s.contains("support"));

  client::PlanOptions bad;
  bad.rank_by = "required_grip_force";  // without an object
  const client::Error e = error_of([&] { c.plan(hourglass_stl(), bad); });
  EXPECT_EQ(e.status(), 400);
  EXPECT_NE(e.detail().find("rank_by: required_grip_force needs an object"), std::string::npos)
      << e.detail();
}

TEST(CppClient, DeletedMeshIsNotFoundWithAProblemThatSaysSendTheMesh) {
  testing::ServerProcess server;
  auto c = client_of(server);
  const std::string id = c.segment(hourglass_stl())["mesh_id"];
  EXPECT_TRUE(c.get_mesh(id).is_object());
  c.delete_mesh(id);
  const client::Error e = error_of([&] { c.get_mesh(id); });
  EXPECT_EQ(e.status(), 404);
  EXPECT_TRUE(e.client_error());
  EXPECT_FALSE(e.request_id().empty());
  EXPECT_EQ(e.problem()["status"], 404);
  EXPECT_TRUE(e.problem()["type"].is_string());
  const client::Error plan = error_of([&] { c.plan(MeshId{id}); });
  EXPECT_EQ(plan.status(), 404);
  EXPECT_NE(plan.detail().find("send"), std::string::npos) << plan.detail();
}

TEST(CppClient, BadMeshAndBadArgumentsAreClientErrors) {
  testing::ServerProcess server;
  auto c = client_of(server);
  const client::Error bad_mesh = error_of([&] {
    c.plan(MeshFile{"these bytes are not a mesh", "stl"});
  });
  EXPECT_EQ(bad_mesh.status(), 422);
  EXPECT_EQ(bad_mesh.title(), bad_mesh.problem()["title"]);
  client::PlanOptions too_many;
  too_many.max_grasps = 100000;
  const client::Error bad_option = error_of([&] { c.plan(hourglass_stl(), too_many); });
  EXPECT_EQ(bad_option.status(), 400);
  EXPECT_NE(bad_option.detail().find("max_grasps"), std::string::npos) << bad_option.detail();
  // Caught before any request: a mesh id the server could never have made.
  EXPECT_THROW(c.get_mesh("not-an-id"), std::invalid_argument);
}

TEST(CppClient, ApiKeyIsSentAndAWrongOneRefused) {
  const std::filesystem::path key_file =
      std::filesystem::temp_directory_path() / ("quadgrasp_key_" + std::to_string(::getpid()));
  std::ofstream(key_file) << "s3cret-key\n";
  testing::ServerProcess server({"--api-key-file", key_file.string()});
  auto good = client_of(server, "s3cret-key");
  EXPECT_TRUE(good.version().contains("version"));
  auto wrong = client_of(server, "guess");
  EXPECT_EQ(error_of([&] { wrong.version(); }).status(), 401);
  EXPECT_EQ(wrong.health()["status"], "ok");  // health checks need no key
  std::filesystem::remove(key_file);
}

TEST(CppClient, UnreachableServerThrowsStatusZero) {
  client::ClientConfig config;
  config.url = "http://127.0.0.1:9";  // discard: nothing listens
  config.timeout = std::chrono::milliseconds(2000);
  client::Client c(config);
  const client::Error e = error_of([&] { c.health(); });
  EXPECT_EQ(e.status(), 0);
  EXPECT_FALSE(e.client_error());
}

}  // namespace
}  // namespace quadgrasp
