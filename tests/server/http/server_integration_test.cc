// `quadgrasp serve` end to end: the real binary on a loopback port, spoken to over HTTP
// with httplib's client. Every route, the cache (ids, hits, timings, single flight),
// answers identical to the command line's, and the OpenAPI document against real
// answers. Limits and hostile input: server_limits_test.cc; queueing and SIGTERM:
// server_lifecycle_test.cc.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <future>
#include <set>
#include <thread>

#include <gtest/gtest.h>

#include "api/base64.h"
#include "core/import/mesh_import.h"
#include "core/shapes/mesh_generators.h"
#include "tests/support/base64_words.h"
#include "tests/support/server_process.h"
#include "tests/support/test_meshes.h"
#include "tests/support/tiny_mesh_files.h"

namespace quadgrasp {
namespace {

using api::Json;
using testing::json_of;
using testing::seconds_since;
using testing::ServerProcess;
using Clock = std::chrono::steady_clock;

httplib::Result post_json(httplib::Client& c, const std::string& path, const Json& body) {
  return c.Post(path.c_str(), body.dump(), "application/json");
}

Json mesh_file(const std::string& format, const std::string& bytes) {
  return {{"format", format}, {"data", api::encode_base64(bytes)}};
}

const std::string& bottle_stl() {
  static const std::string stl = to_binary_stl(make_pet_bottle());
  return stl;
}

TEST(ServerRoutes, HealthReadinessMetricsVersionAndOpenApiAnswer) {
  ServerProcess server;
  auto c = server.client();
  auto health = c->Get("/healthz");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
  EXPECT_EQ(json_of(health)["status"], "ok");
  EXPECT_FALSE(health->get_header_value("X-Request-Id").empty());
  auto ready = c->Get("/readyz");
  ASSERT_TRUE(ready);
  EXPECT_EQ(ready->status, 200);
  EXPECT_EQ(json_of(ready)["status"], "ready");
  auto version = c->Get("/v1/version");
  ASSERT_TRUE(version);
  EXPECT_EQ(version->status, 200);
  EXPECT_EQ(json_of(version)["name"], "quadgrasp");
  auto openapi = c->Get("/openapi.json");
  ASSERT_TRUE(openapi);
  EXPECT_EQ(openapi->status, 200);
  EXPECT_EQ(json_of(openapi)["openapi"], "3.0.3");
  // No object of the document names a key twice (a parser keeps one of the two values:
  // which one is up to it).
  std::vector<std::set<std::string>> open_objects;
  std::vector<std::string> repeated;
  Json::parse(openapi->body, [&](int, Json::parse_event_t event, Json& parsed) {
    if (event == Json::parse_event_t::object_start) open_objects.emplace_back();
    if (event == Json::parse_event_t::object_end) open_objects.pop_back();
    if (event == Json::parse_event_t::key &&
        !open_objects.back().insert(parsed.get<std::string>()).second)
      repeated.push_back(parsed.get<std::string>());
    return true;
  });
  EXPECT_TRUE(repeated.empty()) << "repeated keys, the first: " << repeated.front();
  auto metrics = c->Get("/metrics");
  ASSERT_TRUE(metrics);
  EXPECT_EQ(metrics->status, 200);
  EXPECT_NE(metrics->get_header_value("Content-Type").find("text/plain"), std::string::npos);
  for (const char* name :
       {"quadgrasp_requests_total", "quadgrasp_request_duration_seconds_bucket",
        "quadgrasp_cache_hits_total", "quadgrasp_cache_misses_total", "quadgrasp_cache_bytes",
        "quadgrasp_segmentations_total", "quadgrasp_queue_depth", "quadgrasp_workers"})
    EXPECT_NE(metrics->body.find(std::string("\n") + name), std::string::npos) << name;
  EXPECT_EQ(testing::metric(metrics->body, "quadgrasp_workers"), 2);
  EXPECT_GE(testing::metric(metrics->body, "quadgrasp_requests_total",
                            "route=\"/healthz\",status=\"200\""),
            1);
  // One JSON log line per request, with its id, route and status.
  bool logged = false;
  for (const auto& line : server.log())
    logged |= line.value("event", "") == "request" && line.value("route", "") == "/healthz" &&
              line.value("status", 0) == 200 &&
              line.value("request_id", "") == health->get_header_value("X-Request-Id");
  EXPECT_TRUE(logged);
}

// issue 13: the viewer's files from the binary, with nothing from elsewhere allowed; an
// unknown file is a 404 problem. With a key, the viewer is behind it like /v1: from the
// Authorization header, or the cookie its key page sets (percent-encoded, as the page's
// encodeURIComponent writes it); a browser without it is sent to the key page.
TEST(ServerRoutes, TheViewerIsServedFromTheBinaryBehindTheKey) {
  ServerProcess server;
  auto c = server.client();
  const auto page = c->Get("/viewer");
  ASSERT_TRUE(page);
  ASSERT_EQ(page->status, 200) << page->body;
  EXPECT_EQ(page->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_NE(page->body.find("id=\"app\""), std::string::npos);
  EXPECT_NE(page->body.find("data-status=\"loading\""), std::string::npos);
  const std::string policy = page->get_header_value("Content-Security-Policy");
  EXPECT_NE(policy.find("default-src 'self'"), std::string::npos) << policy;
  for (const char* file : {"viewer.js", "three.min.js", "OrbitControls.js", "login.js"}) {
    const auto r = c->Get((std::string("/viewer/") + file).c_str());
    ASSERT_TRUE(r) << file;
    EXPECT_EQ(r->status, 200) << file;
    EXPECT_EQ(r->get_header_value("Content-Type"), "text/javascript; charset=utf-8") << file;
    EXPECT_GT(r->body.size(), 300u) << file;
  }
  EXPECT_NE(c->Get("/viewer/three.min.js")->body.find("REVISION=\"111\""), std::string::npos);
  const auto missing = c->Get("/viewer/secrets.txt");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
  EXPECT_NE(missing->body.find("no viewer file 'secrets.txt'"), std::string::npos);
  EXPECT_EQ(c->Get("/viewer/..%2Fopenapi.json")->status, 404);

  const std::string key = "s3cret/viewer=key";
  ServerProcess keyed({"--api-key-file", testing::write_temp_file("viewer_key.txt", key + "\n")});
  auto k = keyed.client();
  const std::string id(64, 'a');
  const auto sent_away = k->Get(("/viewer?mesh_id=" + id).c_str());
  ASSERT_TRUE(sent_away);
  EXPECT_EQ(sent_away->status, 303);
  EXPECT_EQ(sent_away->get_header_value("Location"), "/viewer/login?mesh_id=" + id);
  EXPECT_EQ(k->Get("/viewer?mesh_id=x%0d%0aSet-Cookie:%20a=b")->get_header_value("Location"),
            "/viewer/login");
  EXPECT_EQ(k->Get("/viewer/viewer.js")->status, 401);
  const auto login = k->Get("/viewer/login");
  ASSERT_TRUE(login);
  EXPECT_EQ(login->status, 200);
  EXPECT_NE(login->body.find("type=\"password\""), std::string::npos);
  EXPECT_EQ(k->Get("/viewer/login.js")->status, 200);
  auto with = [&](const char* path, const httplib::Headers& headers) {
    const auto r = k->Get(path, headers);
    return r ? r->status : -1;
  };
  EXPECT_EQ(with("/viewer", {{"Cookie", "quadgrasp_api_key=wrong"}}), 303);
  EXPECT_EQ(with("/viewer", {{"Cookie", "other=1; quadgrasp_api_key=s3cret%2Fviewer%3Dkey"}}), 200);
  EXPECT_EQ(with("/viewer/three.min.js", {{"Cookie", "quadgrasp_api_key=s3cret%2Fviewer%3Dkey"}}),
            200);
  EXPECT_EQ(with("/viewer", {{"Authorization", "Bearer " + key}}), 200);
  // The cookie opens the viewer only: /v1 wants the header, as before.
  EXPECT_EQ(post_json(*k, "/v1/segment", {{"mesh_id", id}})->status, 401);
  const auto v1 = k->Post("/v1/segment", httplib::Headers{{"Cookie", "quadgrasp_api_key=" + key}},
                          Json{{"mesh_id", id}}.dump(), "application/json");
  ASSERT_TRUE(v1);
  EXPECT_EQ(v1->status, 401);
}

TEST(ServerRoutes, RequestIdIsEchoedOrMade) {
  ServerProcess server;
  auto c = server.client();
  auto echoed = c->Get("/healthz", {{"X-Request-Id", "robot-7.pick-0042"}});
  ASSERT_TRUE(echoed);
  EXPECT_EQ(echoed->get_header_value("X-Request-Id"), "robot-7.pick-0042");
  auto problem = c->Get("/nowhere", {{"X-Request-Id", "robot-7.pick-0043"}});
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->status, 404);
  EXPECT_EQ(problem->get_header_value("Content-Type"), "application/problem+json");
  EXPECT_EQ(json_of(problem)["request_id"], "robot-7.pick-0043");
  // Not sane (spaces, too long): a fresh one instead.
  auto replaced = c->Get("/healthz", {{"X-Request-Id", "a b"}});
  ASSERT_TRUE(replaced);
  EXPECT_NE(replaced->get_header_value("X-Request-Id"), "a b");
  EXPECT_EQ(replaced->get_header_value("X-Request-Id").size(), 32u);
}

// The acceptance's first item: raw STL and base64 JSON of the same file, one mesh id,
// the second from the cache (no import, no segmentation: its timings are 0; how much
// faster it is, tests/bench measures); plan by id; GET, DELETE, 404.
TEST(ServerCache, RawStlAndBase64JsonShareAMeshIdAndTheSecondIsCached) {
  ServerProcess server;
  auto c = server.client();
  auto t0 = Clock::now();
  auto raw = c->Post("/v1/segment", bottle_stl(), "model/stl");
  const double first_s = seconds_since(t0);
  ASSERT_TRUE(raw);
  ASSERT_EQ(raw->status, 200) << raw->body;
  const Json a = json_of(raw);
  EXPECT_FALSE(a["cached"].get<bool>());
  EXPECT_EQ(a["mesh"]["faces"], make_pet_bottle().faces.size());

  const std::string body = Json({{"mesh", mesh_file("stl", bottle_stl())}}).dump();
  t0 = Clock::now();
  auto as_json = c->Post("/v1/segment", body, "application/json");
  const double second_s = seconds_since(t0);
  ASSERT_TRUE(as_json);
  ASSERT_EQ(as_json->status, 200) << as_json->body;
  const Json b = json_of(as_json);
  EXPECT_EQ(b["mesh_id"], a["mesh_id"]);
  EXPECT_TRUE(b["cached"].get<bool>());
  EXPECT_EQ(b["timing_ms"]["import"], 0.0);
  EXPECT_EQ(b["timing_ms"]["segment"], 0.0);
  EXPECT_EQ(b["levels"], a["levels"]);
  std::printf("segment pet_bottle (%zu faces): first %.1f ms, cached %.1f ms\n",
              make_pet_bottle().faces.size(), 1e3 * first_s, 1e3 * second_s);

  const std::string id = a["mesh_id"];
  auto planned = post_json(*c, "/v1/plan", {{"mesh_id", id}, {"max_grasps", 5}});
  ASSERT_TRUE(planned);
  ASSERT_EQ(planned->status, 200) << planned->body;
  const Json p = json_of(planned);
  EXPECT_EQ(p["mesh_id"], id);
  EXPECT_TRUE(p["cached"].get<bool>());
  EXPECT_GE(p["grasps"].size(), 1u);
  EXPECT_LE(p["grasps"].size(), 5u);

  auto status = c->Get(("/v1/meshes/" + id).c_str());
  ASSERT_TRUE(status);
  ASSERT_EQ(status->status, 200);
  const Json s = json_of(status);
  EXPECT_EQ(s["mesh_id"], id);
  ASSERT_EQ(s["segmentations"].size(), 1u);
  EXPECT_EQ(s["segmentations"][0]["levels"], Json::array({0.001, 0.002, 0.004, 0.008}));
  EXPECT_GT(s["bytes"].get<size_t>(), 1'000'000u);  // ~1.2 KB a face
  // The plan's face moments kept for the next one: 328 B a face of that mesh, no more.
  const double moments = testing::metric(c->Get("/metrics")->body, "quadgrasp_face_moments_bytes");
  EXPECT_GT(moments, 0);
  EXPECT_LE(moments, 328.0 * double(a["mesh"]["faces"].get<size_t>()));

  auto deleted = c->Delete(("/v1/meshes/" + id).c_str());
  ASSERT_TRUE(deleted);
  EXPECT_EQ(deleted->status, 204);
  auto gone = c->Get(("/v1/meshes/" + id).c_str());
  ASSERT_TRUE(gone);
  EXPECT_EQ(gone->status, 404);
  auto plan_gone = post_json(*c, "/v1/plan", {{"mesh_id", id}});
  ASSERT_TRUE(plan_gone);
  EXPECT_EQ(plan_gone->status, 404);
  EXPECT_EQ(plan_gone->get_header_value("Content-Type"), "application/problem+json");
  EXPECT_NE(json_of(plan_gone)["detail"].get<std::string>().find("send the mesh"),
            std::string::npos);
  auto delete_again = c->Delete(("/v1/meshes/" + id).c_str());
  ASSERT_TRUE(delete_again);
  EXPECT_EQ(delete_again->status, 404);
  auto not_an_id = c->Get("/v1/meshes/xyz");
  ASSERT_TRUE(not_an_id);
  EXPECT_EQ(not_an_id->status, 400);

  const std::string metrics = c->Get("/metrics")->body;
  EXPECT_EQ(testing::metric(metrics, "quadgrasp_segmentations_total"), 1);
  EXPECT_EQ(testing::metric(metrics, "quadgrasp_imports_total"), 1);
  EXPECT_GE(testing::metric(metrics, "quadgrasp_cache_hits_total"), 2);
  EXPECT_EQ(testing::metric(metrics, "quadgrasp_cache_bytes"), 0);         // deleted
  EXPECT_EQ(testing::metric(metrics, "quadgrasp_face_moments_bytes"), 0);  // and its moments
}

// "The answers are the command line's answers": the same JSON but for timings and
// `cached`.
TEST(ServerAnswers, SegmentPlanAndScoreAreTheCommandLinesAnswers) {
  const std::string path = testing::write_temp_file("bottle_for_cli.stl", bottle_stl());
  auto cli = [&](const std::string& args) {
    const std::string command = testing::bin_dir() + "/quadgrasp " + args + " 2>&1";
    FILE* pipe = ::popen(command.c_str(), "r");
    std::string out;
    char buf[65536];
    for (size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) out.append(buf, n);
    EXPECT_EQ(::pclose(pipe), 0) << out;
    return Json::parse(out);
  };
  auto comparable = [](Json j) {
    j.erase("timing_ms");
    j.erase("cached");
    return j;
  };
  ServerProcess server;
  auto c = server.client();
  const Json segment = json_of(c->Post("/v1/segment", bottle_stl(), "model/stl"));
  EXPECT_EQ(comparable(segment), comparable(cli("segment " + path)));

  const Json gripper = {{"pad_width", 0.02}, {"friction", 0.6}, {"max_grip_force", 40}};
  const Json plan = json_of(post_json(
      *c, "/v1/plan", {{"mesh_id", segment["mesh_id"]}, {"gripper", gripper}, {"max_grasps", 4}}));
  ASSERT_GE(plan["grasps"].size(), 1u) << plan.dump();
  const std::string gripper_path = testing::write_temp_file("gripper.json", gripper.dump());
  EXPECT_EQ(comparable(plan),
            comparable(cli("plan " + path + " --gripper " + gripper_path + " --max-grasps 4")));

  const Json grasp = plan["grasps"][0];
  const Json score = json_of(post_json(
      *c, "/v1/score", {{"mesh_id", segment["mesh_id"]}, {"gripper", gripper}, {"grasp", grasp}}));
  const std::string grasp_path = testing::write_temp_file("grasp.json", grasp.dump());
  EXPECT_EQ(comparable(score), comparable(cli("score " + path + " --gripper " + gripper_path +
                                              " --grasp " + grasp_path)));
  EXPECT_TRUE(score["rejected"].is_null()) << score.dump();
  EXPECT_NEAR(score["grasp"]["stability_index"].get<double>(),
              grasp["stability_index"].get<double>(),
              1e-9 + 1e-6 * grasp["stability_index"].get<double>());
}

TEST(ServerAnswers, MeshesAsArraysObjOffAndObstacles) {
  ServerProcess server;
  auto c = server.client();
  // {vertices, faces} in millimetres.
  const Mesh box = make_box({0.06, 0.04, 0.1});
  Json vertices = Json::array(), faces = Json::array();
  for (const auto& v : box.vertices) vertices.push_back({1000 * v.x(), 1000 * v.y(), 1000 * v.z()});
  for (const auto& f : box.faces) faces.push_back({f[0], f[1], f[2]});
  auto arrays = post_json(*c, "/v1/plan",
                          {{"mesh", {{"vertices", vertices}, {"faces", faces}}}, {"unit", "mm"}});
  ASSERT_TRUE(arrays);
  ASSERT_EQ(arrays->status, 200) << arrays->body;
  const Json a = json_of(arrays);
  EXPECT_GE(a["grasps"].size(), 1u);
  EXPECT_EQ(a["stats"]["rejected"]["obstacle"], 0);

  // A table under the box and the box's own mesh beside it, by id: obstacles count.
  const Json table = {{"type", "plane"}, {"point", {0, 0, -0.05}}, {"normal", {0, 0, 1}}};
  const Json beside = {
      {"type", "box"}, {"pose", {{"position", {0.07, 0, 0}}}}, {"size", {0.05, 0.3, 0.3}}};
  const Json by_id = {{"type", "mesh"}, {"mesh_id", a["mesh_id"]}};
  auto crowded =
      post_json(*c, "/v1/plan",
                {{"mesh_id", a["mesh_id"]},
                 {"obstacles", {table, beside, by_id}},
                 {"object_pose", {{"position", {0, 0, 0}}, {"orientation", {0, 0, 0, 1}}}}});
  ASSERT_TRUE(crowded);
  ASSERT_EQ(crowded->status, 200) << crowded->body;
  const Json b = json_of(crowded);
  EXPECT_GT(b["stats"]["rejected"]["obstacle"].get<int>(), 0) << b["stats"].dump();
  if (!b["grasps"].empty()) {
    EXPECT_TRUE(b["grasps"][0].contains("pose_world"));
  }
  auto unknown_obstacle =
      post_json(*c, "/v1/plan",
                {{"mesh_id", a["mesh_id"]},
                 {"obstacles", {{{"type", "mesh"}, {"mesh_id", std::string(64, 'a')}}}}});
  ASSERT_TRUE(unknown_obstacle);
  EXPECT_EQ(unknown_obstacle->status, 404);

  // OBJ as model/obj, OFF as octet-stream with ?format=, in mm: the same geometry as STL.
  const auto tiny = testing::tiny_box();
  auto obj = c->Post("/v1/segment", testing::obj(tiny), "model/obj");
  auto off = c->Post("/v1/segment?format=off", testing::off(tiny), "application/octet-stream");
  auto stl =
      c->Post("/v1/segment?levels=0.001,0.002,0.004,0.008", testing::binary_stl(tiny), "model/stl");
  ASSERT_TRUE(obj && off && stl);
  ASSERT_EQ(obj->status, 200) << obj->body;
  ASSERT_EQ(off->status, 200) << off->body;
  ASSERT_EQ(stl->status, 200) << stl->body;
  EXPECT_EQ(json_of(obj)["mesh_id"], json_of(stl)["mesh_id"]);
  EXPECT_EQ(json_of(off)["mesh_id"], json_of(stl)["mesh_id"]);
  auto no_format = c->Post("/v1/segment", testing::off(tiny), "application/octet-stream");
  ASSERT_TRUE(no_format);
  EXPECT_EQ(no_format->status, 400);
  auto in_mm = c->Post("/v1/plan?unit=mm&max_grasps=2&contact_model=mesh",
                       to_binary_stl(make_pet_bottle(0.5), 1000), "model/stl");
  ASSERT_TRUE(in_mm);
  ASSERT_EQ(in_mm->status, 200) << in_mm->body;
  EXPECT_LE(json_of(in_mm)["grasps"].size(), 2u);
}

// issue 13: the canonical mesh on request (JSON body or query), so a client can draw the
// clusters. A box sent in millimetres with its vertices in another order: every face a
// cluster names lies on that cluster's plane (|f| at its corners, with f of unit norm in
// metres), and the six clusters together name every triangle once.
TEST(ServerAnswers, TheSegmentAnswerCarriesTheGeometryItsFaceIdsIndex) {
  ServerProcess server;
  auto c = server.client();
  const Mesh box = make_box({0.06, 0.04, 0.1});
  Json vertices = Json::array(), faces = Json::array();
  const int n = int(box.vertices.size());
  for (int k = n - 1; k >= 0; --k) {
    const auto& v = box.vertices[k];
    vertices.push_back({1000 * v.x() + 500, 1000 * v.y(), 1000 * v.z()});
  }
  for (const auto& f : box.faces) faces.push_back({n - 1 - f[0], n - 1 - f[1], n - 1 - f[2]});
  const auto r = post_json(*c, "/v1/segment",
                           {{"mesh", {{"vertices", vertices}, {"faces", faces}}},
                            {"unit", "mm"},
                            {"face_ids", true},
                            {"include", {"geometry"}}});
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const Json a = json_of(r);
  const Json& g = a["mesh"]["geometry"];
  ASSERT_EQ(g["triangle_count"], a["mesh"]["faces"]);
  ASSERT_EQ(g["vertex_count"], a["mesh"]["vertices"]);
  const std::vector<uint32_t> p = testing::base64_words(g["positions"]),
                              t = testing::base64_words(g["triangles"]);
  ASSERT_EQ(t.size(), 3 * g["triangle_count"].get<size_t>());
  auto corner = [&](uint32_t v) {
    Eigen::Vector3d x;
    for (int i = 0; i < 3; ++i) {
      float f;
      std::memcpy(&f, &p[3 * v + i], 4);
      x[i] = g["origin"][i].get<double>() + f;
    }
    return x;
  };
  EXPECT_NEAR(corner(t[0]).x(), 0.5, 0.031);  // metres, where it was sent (500 mm)
  const Json& clusters = a["levels"][0]["clusters"];
  ASSERT_EQ(clusters.size(), 6u);
  std::vector<int> named(t.size() / 3, 0);
  for (const Json& cl : clusters) {
    const Json& q = cl["coefficients"];
    for (int f : cl["face_ids"]) {
      ++named[f];
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d x = corner(t[3 * f + k]);
        const double value = q[6].get<double>() * x.x() + q[7].get<double>() * x.y() +
                             q[8].get<double>() * x.z() + q[9].get<double>();
        EXPECT_LT(std::abs(value), 1e-6) << "face " << f << " of cluster " << cl["id"];
      }
    }
  }
  for (size_t f = 0; f < named.size(); ++f) EXPECT_EQ(named[f], 1) << "face " << f;
  const auto wrong =
      post_json(*c, "/v1/segment", {{"mesh_id", a["mesh_id"]}, {"include", {"faces"}}});
  ASSERT_TRUE(wrong);
  EXPECT_EQ(wrong->status, 400);
  EXPECT_NE(wrong->body.find("include[0]: must be one of geometry"), std::string::npos)
      << wrong->body;
  const auto plain = post_json(*c, "/v1/segment", {{"mesh_id", a["mesh_id"]}});
  ASSERT_TRUE(plain);
  EXPECT_FALSE(json_of(plain)["mesh"].contains("geometry"));
}

// issue 13: each returned contact's pressure field on request, in a plan (JSON body and
// query) and a score: the cells' means sum to the contact's force integral, its grid is
// a few hundred cells, and a score of a plan's grasp gives the plan's field back.
TEST(ServerAnswers, PlanAndScoreCarryThePadsPressureFieldsOnRequest) {
  ServerProcess server;
  auto c = server.client();
  const auto planned = c->Post("/v1/plan?max_grasps=2&include=pressure", bottle_stl(), "model/stl");
  ASSERT_TRUE(planned);
  ASSERT_EQ(planned->status, 200) << planned->body;
  const Json a = json_of(planned);
  ASSERT_FALSE(a["grasps"].empty());
  for (const Json& g : a["grasps"])
    for (const Json& contact : g["contacts"]) {
      const Json& p = contact["pressure"];
      ASSERT_TRUE(p.is_object()) << contact.dump();
      const int ny = p["ny"], nz = p["nz"];
      ASSERT_EQ(p["values"].size(), size_t(ny) * nz);
      EXPECT_GT(ny * nz, 100);
      EXPECT_LT(ny * nz, 700);
      double sum = 0;
      for (double v : p["values"]) {
        EXPECT_GE(v, 0);
        sum += v;
      }
      const double force = p["force_integral"];
      EXPECT_GT(force, 0);
      EXPECT_NEAR(sum * p["dy"].get<double>() * p["dz"].get<double>(), force, 1e-6 * force);
      EXPECT_EQ(p["regions"], contact["regions"]);
      // The grid's frame: x_axis is the pad's closing direction, against the normal.
      for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(p["x_axis"][i].get<double>(), -contact["normal"][i].get<double>(), 1e-12);
    }
  const Json grasp = a["grasps"][0];
  const auto scored = post_json(
      *c, "/v1/score", {{"mesh_id", a["mesh_id"]}, {"grasp", grasp}, {"include", {"pressure"}}});
  ASSERT_TRUE(scored);
  ASSERT_EQ(scored->status, 200) << scored->body;
  const Json score_answer = json_of(scored);
  const Json& back = score_answer["grasp"]["contacts"][0]["pressure"];
  EXPECT_NEAR(back["force_integral"].get<double>(),
              grasp["contacts"][0]["pressure"]["force_integral"].get<double>(),
              1e-6 * grasp["contacts"][0]["pressure"]["force_integral"].get<double>());
  const auto plain = post_json(*c, "/v1/plan", {{"mesh_id", a["mesh_id"]}, {"max_grasps", 1}});
  ASSERT_TRUE(plain);
  EXPECT_FALSE(json_of(plain)["grasps"][0]["contacts"][0].contains("pressure"));
  const auto wrong =
      post_json(*c, "/v1/plan", {{"mesh_id", a["mesh_id"]}, {"include", {"geometry"}}});
  ASSERT_TRUE(wrong);
  EXPECT_EQ(wrong->status, 400);
  EXPECT_NE(wrong->body.find("include[0]: must be one of pressure"), std::string::npos)
      << wrong->body;
}

TEST(ServerCache, EightConcurrentRequestsForOneNewMeshRunOneSegmentation) {
  ServerProcess server;
  const std::string stl = to_binary_stl(make_tokkuri());
  std::vector<std::future<std::pair<int, Json>>> answers;
  for (int i = 0; i < 8; ++i)
    answers.push_back(std::async(std::launch::async, [&, i] {
      auto c = server.client();
      auto r = i % 2 ? c->Post("/v1/plan", stl, "model/stl")
                     : post_json(*c, "/v1/segment", {{"mesh", mesh_file("stl", stl)}});
      return std::make_pair(r ? r->status : -1, r ? json_of(r) : Json());
    }));
  std::set<std::string> ids;
  int not_cached = 0;
  for (auto& f : answers) {
    const auto [status, body] = f.get();
    ASSERT_EQ(status, 200) << body.dump();
    ids.insert(body["mesh_id"].get<std::string>());
    not_cached += !body["cached"].get<bool>();
  }
  EXPECT_EQ(ids.size(), 1u);
  EXPECT_GE(not_cached, 1);  // the leader and those that waited for it; the rest were hits
  const std::string metrics = server.client()->Get("/metrics")->body;
  EXPECT_EQ(testing::metric(metrics, "quadgrasp_segmentations_total"), 1);
  EXPECT_EQ(testing::metric(metrics, "quadgrasp_imports_total"), 1);
}

// Evicted: the LRU keeps the cache under --cache-bytes. An evicted entry is shelved
// first (its segmentation kept, its planning structures dropped): its id still plans,
// the same grasps, with no import or segmentation; shelved ones go once the shelf is
// over its share of the bound, and such an id is a 404.
TEST(ServerCache, LeastRecentlyUsedMeshesAreShelvedThenEvictedUnderTheByteBound) {
  // One whole pet bottle (~5.8 MB, ~6 once planned), not two; its shelf (35 %, 3.7 MB)
  // holds three shelved ones (~1 MB each).
  ServerProcess server({"--cache-bytes", "10MiB", "--cache-shelf-percent", "35"});
  auto c = server.client();
  const std::string first = json_of(c->Post("/v1/segment", bottle_stl(), "model/stl"))["mesh_id"];
  const api::Json plan_before = json_of(post_json(*c, "/v1/plan", {{"mesh_id", first}}));
  auto moved_bottle = [](int k) {
    return to_binary_stl(
        transformed(make_pet_bottle(), Eigen::Isometry3d(Eigen::Translation3d(0.01 * k, 0, 0))));
  };
  auto second = c->Post("/v1/segment", moved_bottle(1), "model/stl");
  ASSERT_EQ(second->status, 200);
  const std::string second_id = json_of(second)["mesh_id"];
  EXPECT_NE(second_id, first);
  auto status = c->Get(("/v1/meshes/" + first).c_str());
  ASSERT_EQ(status->status, 200);
  const api::Json shelved = json_of(status);
  ASSERT_EQ(shelved["segmentations"].size(), 1u);
  EXPECT_TRUE(shelved["segmentations"][0]["shelved"].get<bool>());
  EXPECT_LT(shelved["bytes"].get<double>(), 2e6);  // mesh + segmentation, not ~6 MB
  EXPECT_FALSE(json_of(c->Get(("/v1/meshes/" + second_id).c_str()))["segmentations"][0]["shelved"]
                   .get<bool>());
  std::string metrics = c->Get("/metrics")->body;
  EXPECT_LE(testing::metric(metrics, "quadgrasp_cache_bytes"), 10.0 * 1024 * 1024);
  EXPECT_EQ(testing::metric(metrics, "quadgrasp_cache_evictions"), 1);
  EXPECT_EQ(testing::metric(metrics, "quadgrasp_cache_shelved"), 1);

  // The shelved id plans again: the structures rebuilt, the same answer.
  const api::Json plan_after = json_of(post_json(*c, "/v1/plan", {{"mesh_id", first}}));
  EXPECT_FALSE(plan_after["cached"].get<bool>());
  EXPECT_GT(plan_after["timing_ms"]["segment"].get<double>(), 0);
  EXPECT_EQ(plan_after["grasps"], plan_before["grasps"]);
  metrics = c->Get("/metrics")->body;
  EXPECT_EQ(testing::metric(metrics, "quadgrasp_cache_restores"), 1);
  EXPECT_EQ(testing::metric(metrics, "quadgrasp_segmentations_total"), 2);  // none again
  EXPECT_EQ(testing::metric(metrics, "quadgrasp_imports_total"), 2);
  EXPECT_TRUE(json_of(c->Get(("/v1/meshes/" + second_id).c_str()))["segmentations"][0]["shelved"]
                  .get<bool>());

  // More bottles than the shelf's quarter holds: the least recently shelved go.
  int k = 2;
  for (; k < 24 && c->Get(("/v1/meshes/" + first).c_str())->status == 200; ++k)
    ASSERT_EQ(c->Post("/v1/segment", moved_bottle(k), "model/stl")->status, 200);
  EXPECT_EQ(c->Get(("/v1/meshes/" + first).c_str())->status, 404) << k << " bottles";
  EXPECT_EQ(post_json(*c, "/v1/plan", {{"mesh_id", first}})->status, 404);
  metrics = c->Get("/metrics")->body;
  EXPECT_GE(testing::metric(metrics, "quadgrasp_cache_shelved"), 3) << k << " bottles";
  EXPECT_GE(testing::metric(metrics, "quadgrasp_cache_shelf_drops"), 1);
  EXPECT_LE(testing::metric(metrics, "quadgrasp_cache_bytes"), 10.0 * 1024 * 1024);
  EXPECT_EQ(testing::metric(metrics, "quadgrasp_cache_entries"), 1);
}

// --cache-shelf-percent 0: an evicted mesh is not shelved, its id is a 404 at once.
TEST(ServerCache, WithoutAShelfAnEvictedMeshIsGoneAtOnce) {
  // One whole pet bottle (~5.8 MB), not two.
  ServerProcess server({"--cache-bytes", "8MiB", "--cache-shelf-percent", "0"});
  auto c = server.client();
  const std::string first = json_of(c->Post("/v1/segment", bottle_stl(), "model/stl"))["mesh_id"];
  const std::string moved = to_binary_stl(
      transformed(make_pet_bottle(), Eigen::Isometry3d(Eigen::Translation3d(0.01, 0, 0))));
  ASSERT_EQ(c->Post("/v1/segment", moved, "model/stl")->status, 200);
  EXPECT_EQ(c->Get(("/v1/meshes/" + first).c_str())->status, 404);
  const std::string metrics = c->Get("/metrics")->body;
  EXPECT_EQ(testing::metric(metrics, "quadgrasp_cache_shelved"), 0);
  EXPECT_EQ(testing::metric(metrics, "quadgrasp_cache_evictions"), 1);
  EXPECT_EQ(testing::metric(metrics, "quadgrasp_cache_entries"), 1);
}

// Every bad input of the importer's tests, over HTTP, raw and as base64 JSON: a 4xx
// problem with the importer's message, and the server stays up.
TEST(ServerInput, TheImportersBadInputsGet4xxAndTheServerStaysUp) {
  ServerProcess server;
  auto c = server.client();
  const auto sphere = testing::tiny_sphere(10, 12);
  const auto box = testing::tiny_box();
  struct Case {
    std::string name, format, bytes;
  };
  std::vector<Case> cases;
  auto add_truncated = [&](const std::string& name, const std::string& format,
                           const std::string& bytes) {
    for (double f : {0.1, 0.5, 0.9})
      cases.push_back({name + " cut", format, bytes.substr(0, size_t(f * bytes.size()))});
  };
  add_truncated("binary stl", "stl", testing::binary_stl(sphere));
  add_truncated("binary ply", "ply", testing::binary_ply(sphere));
  add_truncated("glb", "glb", testing::glb(sphere));
  add_truncated("ascii ply", "ply", testing::ascii_ply(sphere));
  std::string garbage(4096, '\0');
  for (size_t i = 0; i < garbage.size(); ++i) garbage[i] = char((i * 2654435761u) >> 13);
  for (const char* f : {"stl", "obj", "ply", "off", "glb"}) {
    cases.push_back({std::string("garbage as ") + f, f, garbage});
    cases.push_back({std::string("empty ") + f, f, ""});
  }
  std::string billion = testing::binary_stl(box);
  const uint32_t n = 1'000'000'000;
  std::memcpy(&billion[80], &n, 4);
  cases.push_back({"binary stl of a billion faces", "stl", billion});
  std::string off = testing::off(box);
  off.replace(off.find("8 12 0"), 6, "8 1000000000 0");
  cases.push_back({"off of a billion faces", "off", off});
  testing::TinyMesh nan_box = box;
  nan_box.vertices[3][1] = std::nanf("");
  cases.push_back({"obj with nan", "obj", testing::obj(nan_box)});
  cases.push_back({"obj with mtllib /etc/passwd", "obj",
                   testing::obj(box, "mtllib /etc/passwd\n") + "f 1 2 99\n"});
  if (std::filesystem::is_directory("/usr/share/assimp/models/invalid"))
    for (const auto& entry :
         std::filesystem::directory_iterator("/usr/share/assimp/models/invalid")) {
      const auto format = mesh_format_from_filename(entry.path().string());
      if (format)
        cases.push_back({entry.path().filename().string(), std::string(to_string(*format)),
                         testing::read_file(entry.path().string())});
    }
  for (const Case& k : cases) {
    auto raw =
        c->Post(("/v1/segment?format=" + k.format).c_str(), k.bytes, "application/octet-stream");
    ASSERT_TRUE(raw) << k.name;
    EXPECT_GE(raw->status, 400) << k.name;
    EXPECT_LT(raw->status, 500) << k.name << ": " << raw->body;
    EXPECT_EQ(raw->get_header_value("Content-Type"), "application/problem+json") << k.name;
    EXPECT_FALSE(json_of(raw)["detail"].get<std::string>().empty()) << k.name;
    auto wrapped = post_json(*c, "/v1/plan", {{"mesh", mesh_file(k.format, k.bytes)}});
    ASSERT_TRUE(wrapped) << k.name;
    EXPECT_EQ(wrapped->status, raw->status) << k.name << ": " << wrapped->body;
  }
  EXPECT_GT(cases.size(), 20u);
  auto health = c->Get("/healthz");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
  EXPECT_TRUE(server.running());
  const auto good = c->Post("/v1/segment", testing::binary_stl(box), "model/stl");
  ASSERT_TRUE(good);
  EXPECT_EQ(good->status, 200);
}

// A minimal OpenAPI 3.0 checker: every field of `value` must be declared by `schema`
// (properties, items, oneOf, $ref, a one-schema allOf, nullable), with the declared JSON
// type, and every required field present.
class OpenApi {
 public:
  explicit OpenApi(Json doc) : doc_(std::move(doc)) {}

  const Json& resolve(const Json& s) const {
    // {"allOf": [{"$ref": ...}], "description": ...}: a $ref with a description of its own
    // (OpenAPI 3.0 ignores the siblings of a $ref).
    if (s.contains("allOf") && s["allOf"].size() == 1 && !s.contains("type"))
      return resolve(s["allOf"][0]);
    if (!s.contains("$ref")) return s;
    const std::string ref = s["$ref"];
    return resolve(doc_.at(Json::json_pointer(ref.substr(1))));
  }

  void check(const Json& value, const Json& schema_in, const std::string& path,
             std::vector<std::string>& errors) const {
    const Json& schema = resolve(schema_in);
    if (schema.contains("oneOf")) {
      for (const Json& option : schema["oneOf"]) {
        std::vector<std::string> e;
        check(value, option, path, e);
        if (e.empty()) return;
      }
      errors.push_back(path + ": matches no oneOf option");
      return;
    }
    if (value.is_null()) {
      if (!schema.value("nullable", false)) errors.push_back(path + ": null, not nullable");
      return;
    }
    const std::string type = schema.value("type", "");
    auto fail = [&](const std::string& what) {
      errors.push_back(path + ": " + what + " (" + value.dump().substr(0, 80) + ")");
    };
    if (type == "object") {
      if (!value.is_object()) return fail("not an object");
      const Json& props = schema.value("properties", Json::object());
      for (const auto& [key, v] : value.items()) {
        if (props.contains(key))
          check(v, props[key], path + "." + key, errors);
        else if (schema.value("additionalProperties", Json(true)) == false || !props.empty())
          errors.push_back(path + "." + key + ": not in the document");
      }
      for (const auto& r : schema.value("required", Json::array()))
        if (!value.contains(r.get<std::string>()))
          errors.push_back(path + "." + r.get<std::string>() + ": required, missing");
    } else if (type == "array") {
      if (!value.is_array()) return fail("not an array");
      if (schema.contains("minItems") && value.size() < schema["minItems"].get<size_t>())
        fail("too few items");
      if (schema.contains("maxItems") && value.size() > schema["maxItems"].get<size_t>())
        fail("too many items");
      for (size_t i = 0; i < value.size(); ++i)
        check(value[i], schema["items"], path + "[" + std::to_string(i) + "]", errors);
    } else if (type == "string") {
      if (!value.is_string()) return fail("not a string");
      if (schema.contains("enum") &&
          std::find(schema["enum"].begin(), schema["enum"].end(), value) == schema["enum"].end())
        fail("not in the enum");
    } else if (type == "integer") {
      if (!value.is_number_integer()) fail("not an integer");
    } else if (type == "number") {
      if (!value.is_number()) fail("not a number");
    } else if (type == "boolean") {
      if (!value.is_boolean()) fail("not a boolean");
    } else {
      fail("the document gives no type");
    }
  }

  // The schema of an answer: paths[path][method].responses[status].content[type].schema.
  const Json& answer_schema(const std::string& path, const std::string& method, int status,
                            const std::string& type) const {
    return doc_.at("paths")
        .at(path)
        .at(method)
        .at("responses")
        .at(std::to_string(status))
        .at("content")
        .at(type)
        .at("schema");
  }

  std::vector<std::string> check_answer(const std::string& path, const std::string& method,
                                        const httplib::Result& r) const {
    std::vector<std::string> errors;
    std::string type = r->get_header_value("Content-Type");
    try {
      check(Json::parse(r->body), answer_schema(path, method, r->status, type),
            method + " " + path + " " + std::to_string(r->status), errors);
    } catch (const std::exception& e) {
      errors.push_back(method + " " + path + " " + std::to_string(r->status) + " " + type +
                       ": not documented (" + e.what() + ")");
    }
    return errors;
  }

 private:
  Json doc_;
};

TEST(ServerOpenApi, EveryFieldTheServerEmitsIsInTheDocument) {
  ServerProcess server;
  auto c = server.client();
  const OpenApi doc(json_of(c->Get("/openapi.json")));
  std::vector<std::string> errors;
  auto expect_documented = [&](const std::string& path, const std::string& method,
                               const httplib::Result& r) {
    ASSERT_TRUE(r) << path;
    const auto e = doc.check_answer(path, method, r);
    errors.insert(errors.end(), e.begin(), e.end());
  };
  // Meshes whose plans have every kind of source (constriction with ccp, plane pairs, ...).
  const auto bottle =
      c->Post("/v1/segment?face_ids=true&include=geometry", bottle_stl(), "model/stl");
  expect_documented("/v1/segment", "post", bottle);
  const std::string id = json_of(bottle)["mesh_id"];
  const auto plan = post_json(
      *c, "/v1/plan",
      {{"mesh_id", id}, {"max_grasps", 40}, {"object_pose", {{"position", {0, 0, 0.7}}}}});
  expect_documented("/v1/plan", "post", plan);
  const auto box_plan =
      c->Post("/v1/plan", to_binary_stl(make_box({0.05, 0.06, 0.1})), "model/stl");
  expect_documented("/v1/plan", "post", box_plan);
  const Json grasp = json_of(plan)["grasps"][0];
  expect_documented("/v1/score", "post",
                    post_json(*c, "/v1/score", {{"mesh_id", id}, {"grasp", grasp}}));
  // The pressure fields on request (issue 13), in a plan and a score.
  const auto with_pressure =
      post_json(*c, "/v1/plan", {{"mesh_id", id}, {"max_grasps", 3}, {"include", {"pressure"}}});
  expect_documented("/v1/plan", "post", with_pressure);
  const auto scored_pressure =
      post_json(*c, "/v1/score", {{"mesh_id", id}, {"grasp", grasp}, {"include", {"pressure"}}});
  expect_documented("/v1/score", "post", scored_pressure);
  Json far = grasp;
  far["pose"] = {{"position", {1, 1, 1}}};
  const auto rejected = post_json(*c, "/v1/score", {{"mesh_id", id}, {"grasp", far}});
  EXPECT_FALSE(json_of(rejected)["rejected"].is_null());
  expect_documented("/v1/score", "post", rejected);
  expect_documented("/v1/meshes/{id}", "get", c->Get(("/v1/meshes/" + id).c_str()));
  expect_documented("/v1/version", "get", c->Get("/v1/version"));
  expect_documented("/healthz", "get", c->Get("/healthz"));
  expect_documented("/readyz", "get", c->Get("/readyz"));
  // Problems.
  expect_documented("/v1/plan", "post",
                    post_json(*c, "/v1/plan", {{"mesh_id", std::string(64, '0')}}));
  expect_documented("/v1/plan", "post",
                    post_json(*c, "/v1/plan", {{"mesh_id", id}, {"max_grasps", "many"}}));
  expect_documented("/v1/plan", "post", c->Post("/v1/plan", "x", "text/plain"));
  expect_documented(
      "/v1/segment", "post",
      c->Post("/v1/segment?format=ply", "ply\nformat ascii 1.0\n", "application/octet-stream"));
  expect_documented("/v1/meshes/{id}", "get",
                    c->Get(("/v1/meshes/" + std::string(64, '1')).c_str()));
  for (const auto& e : errors) ADD_FAILURE() << e;
  EXPECT_TRUE(json_of(plan)["grasps"][0].contains("pose_world"));
}

// issue 11 over HTTP: the object, gravity, support and ranking fields in a raw-mesh query
// and a JSON body, echoed and documented; every bad value a 400 naming its field; a mesh
// that is not closed cannot give a density's mass or a volume centroid: 422. Where the
// planner computes the grip force and robust figures, they are plausible: no grip holds
// the weight with less than m·g/(2μ) per pad, and the robust figures are never better.
TEST(ServerFigures, ObjectSupportAndRankingAreEchoedCheckedAndDocumented) {
  ServerProcess server;
  auto c = server.client();
  const OpenApi doc(json_of(c->Get("/openapi.json")));
  std::vector<std::string> errors;
  auto documented = [&](const std::string& path, const httplib::Result& r) {
    ASSERT_TRUE(r) << path;
    const auto e = doc.check_answer(path, "post", r);
    errors.insert(errors.end(), e.begin(), e.end());
  };
  const auto first =
      c->Post("/v1/plan?support=lowest&mass=0.35&max_grasps=3", bottle_stl(), "model/stl");
  ASSERT_EQ(first->status, 200) << first->body;
  documented("/v1/plan", first);
  const Json a = json_of(first);
  EXPECT_EQ(a["object"]["mass"], 0.35);
  EXPECT_EQ(a["object"]["center_of_mass_from"], "volume_centroid");
  EXPECT_EQ(a["gravity"], Json::array({0.0, 0.0, -9.81}));
  EXPECT_EQ(a["pose_tolerance"], Json({{"position", 0.002}, {"angle", 0.05}}));
  EXPECT_EQ(a["rank_by"], "stability_index");
  EXPECT_EQ(a["support"]["normal"], Json::array({0.0, 0.0, 1.0}));
  EXPECT_NEAR(a["support"]["point"][2].get<double>(), 0, 1e-3) << "the bottle stands on z = 0";
  ASSERT_FALSE(a["grasps"].empty()) << a["warnings"];
  const double mu = a["gripper"]["friction"], m_g = 0.35 * 9.81;
  for (const Json& g : a["grasps"]) {
    const std::string what = "grasp " + g["id"].dump();
    EXPECT_LT(g["approach"][2].get<double>(), 0.9) << what << ": from below the table";
    if (g.contains("required_grip_force")) {
      EXPECT_GE(g["required_grip_force"].get<double>(), 0.99 * m_g / (2 * mu)) << what;
      EXPECT_LT(g["required_grip_force"].get<double>(), 1000) << what;
      if (g.contains("robust_required_grip_force")) {
        EXPECT_GE(g["robust_required_grip_force"].get<double>(),
                  g["required_grip_force"].get<double>() * (1 - 1e-9))
            << what;
      }
    }
    if (g.contains("robust_index")) {
      EXPECT_LE(g["robust_index"].get<double>(), g["stability_index"].get<double>() + 1e-12)
          << what;
    }
    EXPECT_FALSE(g.contains("holds")) << what << ": no max_grip_force";
  }
  const std::string id = a["mesh_id"];

  // The same in JSON, with a density, a gripper limit and a tolerance.
  const auto dense = post_json(*c, "/v1/plan",
                               {{"mesh_id", id},
                                {"max_grasps", 2},
                                {"support", "lowest"},
                                {"object", {{"density", 500}}},
                                {"gripper", {{"max_grip_force", 15}}},
                                {"pose_tolerance", {{"position", 0.005}}},
                                {"min_separation", {{"position", 0.01}, {"angle", 0.3}}}});
  ASSERT_EQ(dense->status, 200) << dense->body;
  documented("/v1/plan", dense);
  const Json d = json_of(dense);
  EXPECT_EQ(d["object"]["mass_from"], "density");
  EXPECT_NEAR(d["object"]["mass"].get<double>(), 500 * d["object"]["volume"].get<double>(), 1e-12);
  EXPECT_GT(d["object"]["volume"].get<double>(), 1e-4) << "a bottle of some 100 ml or more";
  EXPECT_EQ(d["gripper"]["max_grip_force"], 15.0);
  EXPECT_EQ(d["pose_tolerance"]["position"], 0.005);
  EXPECT_EQ(d["min_separation"], Json({{"position", 0.01}, {"angle", 0.3}}));
  for (const Json& g : d["grasps"])
    if (g.contains("required_grip_force")) {
      ASSERT_TRUE(g.contains("holds"));
      EXPECT_EQ(g["holds"].get<bool>(), g["required_grip_force"].get<double>() <= 15);
      EXPECT_NEAR(g["grip_force_margin"].get<double>(), 15 - g["required_grip_force"].get<double>(),
                  1e-9);
    }
  const auto scored = post_json(*c, "/v1/score",
                                {{"mesh_id", id},
                                 {"grasp", a["grasps"][0]},
                                 {"object", {{"mass", 0.35}, {"center_of_mass", {0, 0, 0.1}}}},
                                 {"gravity", {0, 0, -9.81}},
                                 {"pose_tolerance", nullptr}});
  ASSERT_EQ(scored->status, 200) << scored->body;
  documented("/v1/score", scored);
  const Json s = json_of(scored);
  EXPECT_EQ(s["object"]["center_of_mass"], Json::array({0.0, 0.0, 0.1}));
  EXPECT_EQ(s["object"]["center_of_mass_from"], "request");
  EXPECT_TRUE(s["pose_tolerance"].is_null());
  EXPECT_FALSE(s["grasp"].contains("robust_index"));

  // Bad values: 400 naming the field, before any work.
  const std::vector<std::pair<std::string, std::string>> bad_queries = {
      {"/v1/plan?mass=heavy", "mass: 'heavy' is not a number"},
      {"/v1/plan?support=floor", "support: must be \"lowest\""},
      {"/v1/plan?rank_by=required_grip_force", "rank_by: required_grip_force needs an object"},
      {"/v1/plan?mass=1&density=1000", "object: give exactly one of mass (kg) and density"},
      {"/v1/plan?gravity=0,0,0", "gravity: its magnitude is 0 m/s²"},
      {"/v1/plan?weight=1", "weight: unknown query parameter"}};
  for (const auto& [path, detail] : bad_queries) {
    const auto r = c->Post(path.c_str(), bottle_stl(), "model/stl");
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 400) << path << ": " << r->body;
    EXPECT_EQ(json_of(r)["detail"].get<std::string>().rfind(detail, 0), 0u)
        << path << ": " << r->body;
    documented("/v1/plan", r);
  }
  const std::vector<std::pair<Json, std::string>> bad_bodies = {
      {{{"object", {{"mass", -1}}}}, "object.mass: must be a mass in (0, 10000] kg"},
      {{{"object", {{"mass", 1}, {"volume", 1}}}}, "object.volume: unknown field of object"},
      {{{"pose_tolerance", {{"angle", 2}}}},
       "pose_tolerance.angle: must be an angle in [0, 0.5] rad"},
      {{{"rank_by", "robust_index"}, {"pose_tolerance", nullptr}},
       "rank_by: robust_index needs a pose tolerance"},
      {{{"min_separation", {{"position", -1}}}}, "min_separation.position: must be a length"},
      {{{"gripper", {{"max_grip_force", 0}}}},
       "gripper.max_grip_force: must be a force in (0, 100000] N"},
      {{{"supports", "lowest"}}, "supports: unknown field of a plan request"}};
  for (const auto& [extra, detail] : bad_bodies) {
    Json body = extra;
    body["mesh_id"] = id;
    const auto r = post_json(*c, "/v1/plan", body);
    EXPECT_EQ(r->status, 400) << extra.dump() << ": " << r->body;
    EXPECT_EQ(json_of(r)["detail"].get<std::string>().rfind(detail, 0), 0u) << r->body;
  }
  const auto ranked_score = post_json(
      *c, "/v1/score", {{"mesh_id", id}, {"grasp", a["grasps"][0]}, {"rank_by", "epsilon"}});
  EXPECT_EQ(ranked_score->status, 400) << ranked_score->body;
  EXPECT_NE(json_of(ranked_score)["detail"].get<std::string>().find("a score has one grasp"),
            std::string::npos);

  // The 12-triangle box without two faces: not closed. A density or no centre of mass is
  // a 422 naming what to give; mass and centre of mass together are answered.
  testing::TinyMesh open = testing::tiny_box();
  open.faces.resize(10);
  const std::string open_stl = testing::binary_stl(open);
  const std::vector<std::pair<std::string, std::string>> unprocessable = {
      {"/v1/plan?density=1000", "object.density: the mesh is not closed"},
      {"/v1/plan?mass=0.2", "object.center_of_mass: required for this mesh: it is not closed"}};
  for (const auto& [path, detail] : unprocessable) {
    const auto r = c->Post(path.c_str(), open_stl, "model/stl");
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 422) << path << ": " << r->body;
    EXPECT_EQ(json_of(r)["type"], "urn:quadgrasp:problem:unprocessable-mesh");
    EXPECT_EQ(json_of(r)["detail"].get<std::string>().rfind(detail, 0), 0u) << r->body;
    documented("/v1/plan", r);
  }
  const auto given =
      c->Post("/v1/plan?mass=0.2&center_of_mass=0.02,0.04,0.05", open_stl, "model/stl");
  EXPECT_EQ(given->status, 200) << given->body;
  documented("/v1/plan", given);
  for (const auto& e : errors) ADD_FAILURE() << e;
}

bool has_warning(const Json& answer, const std::string& text) {
  for (const auto& w : answer.at("warnings"))
    if (w.get<std::string>().find(text) != std::string::npos) return true;
  return false;
}

// A mesh scaled about its origin so that its largest bounding-box side is `side_m`.
Mesh scaled_to(const Mesh& mesh, double side_m) {
  Eigen::Vector3d lo = mesh.vertices[0], hi = lo;
  for (const auto& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() *= side_m / (hi - lo).maxCoeff();
  return transformed(mesh, X);
}

// Four files of one box: as it is, inside out, with a sliver triangle, and double-sided.
// They share a mesh id, so all but the first answer from the cache; each answer still
// reports what its own file needed (faces reoriented, faces dropped), not the first file's.
TEST(ServerWarnings, EachFileOfACachedMeshReportsItsOwnImportFacts) {
  ServerProcess server;
  auto c = server.client();
  const Mesh box = make_box({0.06, 0.04, 0.10});
  Mesh inside_out = box, with_sliver = box, double_sided = box;
  for (Face& f : inside_out.faces) std::swap(f[1], f[2]);
  for (const Face& f : box.faces) double_sided.faces.push_back({f[0], f[2], f[1]});
  with_sliver.faces.push_back({0, 0, 1});  // two corners the same: no area
  const std::string reoriented = std::to_string(box.faces.size()) + " faces were reoriented";
  auto segment = [&](const Mesh& m) {
    auto r = c->Post("/v1/segment", to_binary_stl(m), "model/stl");
    EXPECT_TRUE(r && r->status == 200);
    return r ? json_of(r) : Json();
  };
  const Json first = segment(inside_out);
  EXPECT_FALSE(first["cached"].get<bool>());
  EXPECT_TRUE(has_warning(first, reoriented)) << first["warnings"];
  const Json plain = segment(box);
  EXPECT_TRUE(plain["cached"].get<bool>());
  EXPECT_EQ(plain["mesh_id"], first["mesh_id"]);
  EXPECT_FALSE(has_warning(plain, "reoriented")) << plain["warnings"];
  EXPECT_EQ(plain["mesh"]["degenerate_faces_dropped"], 0);
  const Json sliver = segment(with_sliver);
  EXPECT_EQ(sliver["mesh_id"], first["mesh_id"]);
  EXPECT_EQ(sliver["mesh"]["degenerate_faces_dropped"], 1);
  EXPECT_EQ(sliver["mesh"]["duplicate_faces_dropped"], 0);
  const Json both_sides = segment(double_sided);
  EXPECT_EQ(both_sides["mesh_id"], first["mesh_id"]);
  EXPECT_EQ(both_sides["mesh"]["duplicate_faces_dropped"], box.faces.size());
  EXPECT_TRUE(has_warning(both_sides, "double-sided")) << both_sides["warnings"];
  EXPECT_FALSE(has_warning(segment(box), "double-sided")) << "its own file's facts";
  EXPECT_TRUE(has_warning(segment(inside_out), reoriented)) << "sent before";
  auto plan = c->Post("/v1/plan", to_binary_stl(box), "model/stl");
  ASSERT_TRUE(plan && plan->status == 200);
  EXPECT_FALSE(has_warning(json_of(plan), "reoriented")) << json_of(plan)["warnings"];
  auto plan_inside_out = c->Post("/v1/plan", to_binary_stl(inside_out), "model/stl");
  ASSERT_TRUE(plan_inside_out && plan_inside_out->status == 200);
  EXPECT_TRUE(has_warning(json_of(plan_inside_out), reoriented));
}

// issue 9: every answer has `warnings`; an empty plan says why, and a mesh in the wrong
// unit or posed through the table says so.
TEST(ServerWarnings, EveryAnswerHasWarningsAndEveryEmptyPlanNamesItsCause) {
  ServerProcess server;
  auto c = server.client();
  const std::string small_bottle = to_binary_stl(make_pet_bottle(0.5));
  const Json segment = json_of(c->Post("/v1/segment", small_bottle, "model/stl"));
  ASSERT_TRUE(segment.contains("warnings")) << segment.dump().substr(0, 300);
  EXPECT_EQ(segment["warnings"], Json::array());
  const std::string id = segment["mesh_id"];
  const Json plan = json_of(post_json(*c, "/v1/plan", {{"mesh_id", id}, {"max_grasps", 2}}));
  ASSERT_GE(plan["grasps"].size(), 1u);
  EXPECT_EQ(plan["warnings"], Json::array());

  // A 2.3 m bottle, read in metres: no grasp, and the unit questioned.
  const auto big =
      c->Post("/v1/plan", to_binary_stl(scaled_to(make_pet_bottle(0.5), 2.3)), "model/stl");
  ASSERT_EQ(big->status, 200) << big->body;
  const Json b = json_of(big);
  EXPECT_TRUE(b["grasps"].empty());
  ASSERT_GE(b["warnings"].size(), 2u) << b.dump().substr(0, 300);
  EXPECT_EQ(b["warnings"][0].get<std::string>().rfind("no grasp: ", 0), 0u) << b["warnings"];
  EXPECT_TRUE(has_warning(b, "the object is 2.3 m across")) << b["warnings"];
  EXPECT_TRUE(has_warning(b, "is the unit right? it was read in m")) << b["warnings"];

  // The shipped bottle's numbers (metres) read as millimetres: 0.23 mm tall.
  const Json tiny = json_of(c->Post("/v1/plan?unit=mm", small_bottle, "model/stl"));
  EXPECT_TRUE(tiny["grasps"].empty());
  EXPECT_EQ(tiny["warnings"][0].get<std::string>().rfind("no grasp: ", 0), 0u) << tiny["warnings"];
  EXPECT_TRUE(has_warning(
      tiny,
      "the object is 0.23 mm across (the largest side of its bounding box), under 5 mm: is "
      "the unit right? it was read in mm; with unit m it would be"))
      << tiny["warnings"];

  // A 200 mm cube: wider than the 85 mm stroke every way.
  const Json cube =
      json_of(c->Post("/v1/plan", to_binary_stl(make_box({0.2, 0.2, 0.2}, 0.5)), "model/stl"));
  EXPECT_TRUE(cube["grasps"].empty());
  ASSERT_FALSE(cube["warnings"].empty());
  EXPECT_EQ(cube["warnings"][0].get<std::string>().rfind("no grasp: ", 0), 0u) << cube["warnings"];
  EXPECT_TRUE(has_warning(cube, "max_opening 85 mm")) << cube["warnings"];

  // The 12-triangle box: whatever it gets, an empty answer says why.
  const Json box12 =
      json_of(c->Post("/v1/plan", testing::binary_stl(testing::tiny_box()), "model/stl"));
  if (box12["grasps"].empty()) {
    ASSERT_FALSE(box12["warnings"].empty());
    EXPECT_EQ(box12["warnings"][0].get<std::string>().rfind("no grasp: ", 0), 0u)
        << box12["warnings"];
  }

  // The bottle (z from 0 to 230 mm in O) placed 40 mm into a table at z_W = 0.
  const Json table = {{"type", "plane"}, {"point", {0, 0, 0}}, {"normal", {0, 0, 1}}};
  const Json sunk = json_of(post_json(
      *c, "/v1/plan",
      {{"mesh_id", id}, {"obstacles", {table}}, {"object_pose", {{"position", {0.5, 0, -0.04}}}}}));
  EXPECT_TRUE(has_warning(sunk, "the object lies up to 40 mm below obstacles[0] (a plane)"))
      << sunk["warnings"];
  EXPECT_TRUE(has_warning(sunk, "is object_pose right?")) << sunk["warnings"];
  if (sunk["grasps"].empty()) {
    EXPECT_EQ(sunk["warnings"][0].get<std::string>().rfind("no grasp: ", 0), 0u);
  }
  // Standing on it: no warning.
  const Json standing = json_of(
      post_json(*c, "/v1/plan", {{"mesh_id", id}, {"obstacles", {table}}, {"max_grasps", 1}}));
  EXPECT_FALSE(has_warning(standing, "below")) << standing["warnings"];

  // Score: a pose that holds nothing says why; one that holds says nothing.
  const Json held =
      json_of(post_json(*c, "/v1/score", {{"mesh_id", id}, {"grasp", plan["grasps"][0]}}));
  EXPECT_EQ(held["warnings"], Json::array());
  const Json far = json_of(post_json(
      *c, "/v1/score", {{"mesh_id", id}, {"grasp", {{"pose", {{"position", {1, 1, 1}}}}}}}));
  ASSERT_FALSE(far["rejected"].is_null());
  ASSERT_FALSE(far["warnings"].empty());
  EXPECT_EQ(far["warnings"][0].get<std::string>().rfind(
                "no grasp: this pose is rejected (" + far["rejected"].get<std::string>() + ": ", 0),
            0u)
      << far["warnings"];
}

// issue 9: a pose in one form at a time, optional parts with defaults, quaternions
// checked, and gripper messages that name the field the client sent.
TEST(ServerInput, PosesQuaternionsAndGripperRulesAreCheckedAndNamed) {
  ServerProcess server;
  auto c = server.client();
  const std::string id =
      json_of(c->Post("/v1/segment", to_binary_stl(make_pet_bottle(0.5)), "model/stl"))["mesh_id"];
  const Json identity_matrix = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  const Json shifted_matrix = {1, 0, 0, 0.1, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  struct Case {
    std::string name;
    Json body;  // merged into {mesh_id}
    int status;
    std::string detail;  // a part of the problem's detail
  };
  const std::vector<Case> cases = {
      {"object_pose matrix and position",
       {{"object_pose", {{"matrix", identity_matrix}, {"position", {0, 0, 0}}}}},
       400,
       "object_pose: both matrix and position/orientation given"},
      {"object_pose matrix and orientation",
       {{"object_pose", {{"matrix", identity_matrix}, {"orientation", {0, 0, 0, 1}}}}},
       400,
       "object_pose: both matrix and position/orientation given"},
      {"box pose matrix and position",
       {{"obstacles",
         {{{"type", "box"},
           {"pose", {{"matrix", shifted_matrix}, {"position", {0.1, 0, 0}}}},
           {"size", {0.01, 0.01, 0.01}}}}}},
       400,
       "obstacles[0].pose: both matrix and position/orientation given"},
      {"object_pose without position",
       {{"object_pose", {{"orientation", {0, 0, 0.6, 0.8}}}}},
       200,
       ""},
      {"object_pose empty", {{"object_pose", Json::object()}}, 200, ""},
      {"object_pose misspelt",
       {{"object_pose", {{"positon", {0, 0, 1}}}}},
       400,
       "object_pose.positon: unknown field of a pose"},
      {"zero quaternion",
       {{"object_pose", {{"orientation", {0, 0, 0, 0}}}}},
       400,
       "object_pose.orientation: not a rotation"},
      {"zero quaternion with position",
       {{"object_pose", {{"position", {0, 0, 0}}, {"orientation", {0, 0, 0, 0}}}}},
       400,
       "object_pose.orientation: not a rotation"},
      {"quaternion of norm 2",
       {{"object_pose", {{"orientation", {0, 0, 0, 2}}}}},
       400,
       "object_pose.orientation: not a unit quaternion (x, y, z, w): its norm is 2.0"},
      {"quaternion of norm 1.0005 (normalised)",
       {{"object_pose", {{"orientation", {0, 0, 0, 1.0005}}}}},
       200,
       ""},
      {"pad_width 1e-6", {{"gripper", {{"pad_width", 1e-6}}}}, 400, "pad_width (1e-06 m)"},
      {"pad_length over finger_length",
       {{"gripper", {{"pad_length", 0.1}}}},
       400,
       "pad_length (0.1 m) must not exceed finger_length (0.06 m)"},
      {"min_opening over max_opening",
       {{"gripper", {{"min_opening", 0.1}}}},
       400,
       "min_opening (0.1 m) must be below max_opening (0.085 m)"},
      {"closing_depth out of range",
       {{"gripper", {{"closing_depth", 0.1}}}},
       400,
       "gripper.closing_depth: must be"},
      {"box obstacle without pose",
       {{"obstacles", {{{"type", "box"}, {"size", {0.01, 0.01, 0.01}}}}}},
       400,
       "obstacles[0].pose: required for a box obstacle"},
      {"plane obstacle misspelt",
       {{"obstacles", {{{"type", "plane"}, {"point", {0, 0, 0}}, {"normall", {0, 0, 1}}}}}},
       400,
       "obstacles[0].normall: unknown field of a plane obstacle"},
  };
  for (const Case& k : cases) {
    Json body = k.body;
    body["mesh_id"] = id;
    body["max_grasps"] = 1;
    const auto r = post_json(*c, "/v1/plan", body);
    ASSERT_TRUE(r) << k.name;
    EXPECT_EQ(r->status, k.status) << k.name << ": " << r->body;
    if (!k.detail.empty()) {
      EXPECT_NE(json_of(r)["detail"].get<std::string>().find(k.detail), std::string::npos)
          << k.name << ": " << r->body;
    }
  }
  // A pose without position is the origin; a quaternion alone rotates about it.
  const auto rotated = json_of(post_json(
      *c, "/v1/plan",
      {{"mesh_id", id}, {"max_grasps", 1}, {"object_pose", {{"orientation", {0, 0, 1, 0}}}}}));
  ASSERT_FALSE(rotated["grasps"].empty());
  const Json& g = rotated["grasps"][0];
  for (int i = 0; i < 2; ++i)  // a half turn about z: x and y change sign, z stays
    EXPECT_NEAR(g["pose_world"]["position"][i].get<double>(),
                -g["pose"]["position"][i].get<double>(), 1e-9);
  EXPECT_NEAR(g["pose_world"]["position"][2].get<double>(), g["pose"]["position"][2].get<double>(),
              1e-9);

  // A grasp of a plan answer (position, orientation and matrix, agreeing) scores as it
  // is; the same with a matrix that disagrees is refused.
  Json grasp = g;
  EXPECT_EQ(post_json(*c, "/v1/score", {{"mesh_id", id}, {"grasp", grasp}})->status, 200);
  grasp["pose"]["matrix"][3] = grasp["pose"]["matrix"][3].get<double>() + 0.01;
  const auto conflict = post_json(*c, "/v1/score", {{"mesh_id", id}, {"grasp", grasp}});
  EXPECT_EQ(conflict->status, 400);
  EXPECT_NE(json_of(conflict)["detail"].get<std::string>().find(
                "grasp.pose: matrix and position/orientation disagree (they are 0.01 m"),
            std::string::npos)
      << conflict->body;
  grasp["pose"].erase("position");
  grasp["pose"].erase("orientation");
  EXPECT_EQ(post_json(*c, "/v1/score", {{"mesh_id", id}, {"grasp", grasp}})->status, 200);
}

// The OpenAPI document's `required` lists are what the server requires: a request with
// only the required fields (of every object, at every depth) is answered, and one
// missing any required field is refused naming it. `mesh` / `mesh_id` (exactly one of
// them, which `required` cannot say) are kept throughout.
TEST(ServerOpenApi, TheRequiredListsOfTheRequestsAreWhatTheServerRequires) {
  ServerProcess server;
  auto c = server.client();
  const Json doc_json = json_of(c->Get("/openapi.json"));
  const OpenApi doc(doc_json);
  const Mesh bottle = make_pet_bottle(0.5);
  const std::string stl = to_binary_stl(bottle);
  const Json planned = json_of(c->Post("/v1/plan?max_grasps=40", stl, "model/stl"));
  const std::string id = planned["mesh_id"];
  Json source;  // a constriction's, with its ccp, if there is one
  for (const auto& g : planned["grasps"])
    if (source.is_null() || g["source"].contains("ccp")) source = g["source"];
  ASSERT_FALSE(source.is_null());
  Json vertices = Json::array(), faces = Json::array();
  const Mesh cube = make_box({0.02, 0.02, 0.02}, 0.3);
  for (const auto& v : cube.vertices) vertices.push_back({v.x(), v.y(), v.z()});
  for (const auto& f : cube.faces) faces.push_back({f[0], f[1], f[2]});
  const Json obstacles = {{{"type", "plane"}, {"point", {0, 0, -0.01}}, {"normal", {0, 0, 1}}},
                          {{"type", "box"},
                           {"pose", {{"position", {0.3, 0, 0}}, {"orientation", {0, 0, 0, 1}}}},
                           {"size", {0.1, 0.1, 0.1}}},
                          {{"type", "mesh"}, {"mesh", {{"vertices", vertices}, {"faces", faces}}}}};
  const Json pose = {{"position", {0, 0, 0.01}}, {"orientation", {0, 0, 0, 1}}};
  const Json gripper = {{"pad_width", 0.02}, {"friction", 0.6}, {"max_grip_force", 40}};
  struct Route {
    std::string path, schema;
    Json body;
  };
  const std::vector<Route> routes = {
      {"/v1/segment",
       "SegmentRequest",
       {{"mesh", {{"vertices", vertices}, {"faces", faces}}},
        {"unit", "m"},
        {"levels", {0.002}},
        {"face_ids", true}}},
      {"/v1/plan",
       "PlanRequest",
       {{"mesh", mesh_file("stl", stl)},
        {"unit", "m"},
        {"levels", {0.001, 0.002, 0.004, 0.008}},
        {"gripper", gripper},
        {"obstacles", obstacles},
        {"object_pose", pose},
        {"max_grasps", 2},
        {"contact_model", "quadric"},
        {"object", {{"mass", 0.35}, {"center_of_mass", {0, 0, 0.1}}}},
        {"gravity", {0, 0, -9.81}},
        {"pose_tolerance", {{"position", 0.002}, {"angle", 0.05}}},
        {"support", "lowest"},
        {"rank_by", "stability_index"},
        {"min_separation", {{"position", 0.005}, {"angle", 0.26}}}}},
      {"/v1/score",
       "ScoreRequest",
       {{"mesh_id", id},
        {"gripper", gripper},
        {"obstacles", obstacles},
        {"object_pose", pose},
        {"contact_model", "mesh"},
        {"grasp", {{"pose", planned["grasps"][0]["pose"]}, {"source", source}}},
        {"object", {{"density", 1000}}},
        {"gravity", {0, 0, -9.81}},
        {"pose_tolerance", {{"position", 0.002}}},
        {"support", "lowest"}}},
  };
  const std::set<std::string> always = {"mesh", "mesh_id"};
  // The option of a oneOf that `value` matches.
  auto chosen = [&](const Json& value, const Json& schema_in) -> const Json& {
    const Json& schema = doc.resolve(schema_in);
    if (!schema.contains("oneOf")) return schema;
    for (const Json& option : schema["oneOf"]) {
      std::vector<std::string> e;
      doc.check(value, option, "", e);
      if (e.empty()) return doc.resolve(option);
    }
    ADD_FAILURE() << value.dump().substr(0, 200) << " matches no option";
    return schema;
  };
  // Every object in `value` with its schema and JSON pointer.
  using Visit = std::function<void(const Json&, const Json&, const Json::json_pointer&)>;
  std::function<void(const Json&, const Json&, const Json::json_pointer&, const Visit&)> walk =
      [&](const Json& value, const Json& schema_in, const Json::json_pointer& at,
          const Visit& visit) {
        const Json& schema = chosen(value, schema_in);
        if (value.is_object() && schema.value("type", "") == "object") {
          visit(value, schema, at);
          const Json& props = schema.value("properties", Json::object());
          for (const auto& [key, v] : value.items())
            if (props.contains(key)) walk(v, props[key], at / key, visit);
        } else if (value.is_array() && schema.value("type", "") == "array") {
          for (size_t i = 0; i < value.size(); ++i) walk(value[i], schema["items"], at / i, visit);
        }
      };
  for (const Route& route : routes) {
    const Json& schema = doc_json["components"]["schemas"][route.schema];
    auto full = post_json(*c, route.path, route.body);
    ASSERT_EQ(full->status, 200) << route.path << ": " << full->body;
    // Only the required fields, at every depth.
    Json minimal = route.body;
    std::vector<std::pair<Json::json_pointer, Json>> objects;
    walk(route.body, schema, Json::json_pointer(),
         [&](const Json&, const Json& s, const Json::json_pointer& at) {
           objects.push_back({at, s});
         });
    for (auto it = objects.rbegin(); it != objects.rend(); ++it) {  // deepest first
      std::set<std::string> keep = always;
      for (const auto& r : it->second.value("required", Json::array()))
        keep.insert(r.get<std::string>());
      Json& object = minimal[it->first];
      for (auto field = object.begin(); field != object.end();)
        field = keep.count(field.key()) ? std::next(field) : object.erase(field);
    }
    auto only_required = post_json(*c, route.path, minimal);
    EXPECT_EQ(only_required->status, 200)
        << route.path << " " << minimal.dump().substr(0, 400) << ": " << only_required->body;
    // Each required field left out.
    size_t refused = 0;
    for (const auto& [at, s] : objects)
      for (const auto& r : s.value("required", Json::array())) {
        Json without = route.body;
        without[at].erase(r.get<std::string>());
        auto answer = post_json(*c, route.path, without);
        ++refused;
        EXPECT_EQ(answer->status, 400) << route.path << " without " << at.to_string() << "/" << r
                                       << ": " << answer->body.substr(0, 300);
        if (answer->status == 400) {
          EXPECT_NE(json_of(answer)["detail"].get<std::string>().find(r.get<std::string>()),
                    std::string::npos)
              << route.path << " without " << at.to_string() << "/" << r << ": " << answer->body;
        }
      }
    std::printf("%s: %zu required fields left out, each refused\n", route.path.c_str(), refused);
    EXPECT_GT(refused, route.schema == "SegmentRequest" ? 1u : 6u);
  }
}

TEST(ServerMemory, PeakResidentMemoryStaysUnderOneGigabyte) {
  ServerProcess server;
  auto c = server.client();
  // The largest mesh the other tests send, several times, concurrently and as JSON.
  const std::string big = to_binary_stl(make_pet_bottle(2.0));
  std::vector<std::future<int>> done;
  for (int i = 0; i < 4; ++i)
    done.push_back(std::async(std::launch::async, [&, i] {
      auto client = server.client();
      auto r = i % 2 ? client->Post("/v1/plan", big, "model/stl")
                     : post_json(*client, "/v1/plan", {{"mesh", mesh_file("stl", big)}});
      return r ? r->status : -1;
    }));
  for (auto& f : done) EXPECT_EQ(f.get(), 200);
  const size_t peak = server.peak_rss_bytes();
  std::printf("server peak RSS %.1f MiB\n", peak / 1048576.0);
  EXPECT_GT(peak, 0u);
  EXPECT_LT(peak, size_t{1} << 30);
}

}  // namespace
}  // namespace quadgrasp
