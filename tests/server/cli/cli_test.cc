// The command line's contract: JSON on stdout, exit 0; bad input: exit 2 and one
// readable line on stderr, within seconds; `-` reads standard input.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <tuple>

#include "api/base64.h"
#include "core/grasp/gripper.h"
#include "core/shapes/mesh_generators.h"
#include "tests/support/test_meshes.h"
#include "tests/support/tiny_mesh_files.h"

namespace quadgrasp {
namespace {

struct CliRun {
  int status = -1;
  std::string out, err;
  double seconds = 0;
};

CliRun run(const std::string& args, const std::string& stdin_path = "") {
  const std::string err_path = testing::write_temp_file("cli_stderr.txt", "");
  std::string command = testing::bin_dir() + "/quadgrasp " + args + " 2> " + err_path;
  if (!stdin_path.empty()) command += " < " + stdin_path;
  CliRun r;
  const auto start = std::chrono::steady_clock::now();
  FILE* pipe = popen(command.c_str(), "r");
  char buffer[65536];
  size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) r.out.append(buffer, n);
  const int status = pclose(pipe);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = testing::read_file(err_path);
  return r;
}

TEST(CommandLine, SegmentPrintsTheAnswerAndExitsZero) {
  const std::string path =
      testing::write_temp_file("hourglass.stl", to_binary_stl(make_hourglass(0.02, 0.03, 0.05)));
  const CliRun r = run("segment " + path);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto answer = nlohmann::json::parse(r.out);
  EXPECT_EQ(answer["mesh_id"].get<std::string>().size(), 64u);
  EXPECT_EQ(answer["levels"].size(), 4u);
  EXPECT_EQ(answer["levels"][0]["clusters"][0]["type"], "one_sheet_hyperboloid");
  EXPECT_TRUE(answer["levels"][0]["clusters"][0].contains("radii"));
  EXPECT_FALSE(answer["levels"][0]["clusters"][0].contains("face_ids"));
  EXPECT_TRUE(answer["timing_ms"].contains("segment"));
}

TEST(CommandLine, PlanAndScoreFromStandardInputInMillimetres) {
  const std::string path =
      testing::write_temp_file("bottle_mm.stl", to_binary_stl(make_pet_bottle(0.5), 1000.0));
  const CliRun plan = run("plan - --format stl --unit mm --max-grasps 2", path);
  ASSERT_EQ(plan.status, 0) << plan.err;
  const auto answer = nlohmann::json::parse(plan.out);
  ASSERT_EQ(answer["grasps"].size(), 2u);
  EXPECT_EQ(answer["gripper"]["pad_width"], 0.022);
  const std::string grasp = testing::write_temp_file("grasp.json", answer["grasps"][0].dump());
  const CliRun score = run("score - --format stl --unit mm --grasp " + grasp, path);
  ASSERT_EQ(score.status, 0) << score.err;
  const auto scored = nlohmann::json::parse(score.out);
  EXPECT_NEAR(scored["grasp"]["stability_index"].get<double>(),
              answer["grasps"][0]["stability_index"].get<double>(),
              0.01 * answer["grasps"][0]["stability_index"].get<double>());
}

// Every number anywhere in a JSON answer, with where it is; NaN and ±inf print as null.
void expect_all_numbers_finite(const nlohmann::json& j, const std::string& path = "") {
  if (j.is_number()) {
    EXPECT_TRUE(std::isfinite(j.get<double>())) << path;
  } else if (j.is_object()) {
    for (const auto& [key, value] : j.items()) expect_all_numbers_finite(value, path + "." + key);
  } else if (j.is_array()) {
    for (size_t i = 0; i < j.size(); ++i)
      expect_all_numbers_finite(j[i], path + "[" + std::to_string(i) + "]");
  }
}
// A grasp that holds: no field null, every number finite.
void expect_grasp_complete(const nlohmann::json& g, const std::string& what) {
  for (const char* key : {"width", "stability_index", "epsilon"}) {
    ASSERT_TRUE(g.contains(key)) << what << " " << key;
    EXPECT_TRUE(g[key].is_number()) << what << " " << key << ": " << g[key];
  }
  ASSERT_EQ(g["contacts"].size(), 2u) << what;
  for (const auto& c : g["contacts"])
    for (const char* key : {"e_n", "area"})
      EXPECT_TRUE(c[key].is_number()) << what << " " << key << ": " << c[key];
  expect_all_numbers_finite(g, what);
}

// Wuson.stl at unit cm (Debian's assimp test models): three of its eight grasps had a pad
// on a needle-thin feature pressed in one cell, e_n and the index NaN (null in JSON),
// ranked among the valid ones (issue 9). Plan with both contact models, score each grasp.
TEST(CommandLine, EveryNumberOfAPlanOnWusonIsFinite) {
  const std::string wuson = "/usr/share/assimp/models/STL/Wuson.stl";
  if (!std::ifstream(wuson)) GTEST_SKIP() << wuson << " is absent (assimp-testmodels)";
  for (const char* model : {"quadric", "mesh"}) {
    const CliRun plan = run("plan " + wuson + " --unit cm --contact-model " + std::string(model));
    ASSERT_EQ(plan.status, 0) << plan.err;
    const auto answer = nlohmann::json::parse(plan.out);
    ASSERT_FALSE(answer["grasps"].empty()) << model;
    expect_all_numbers_finite(answer, model);
    double previous = INFINITY;
    for (const auto& g : answer["grasps"]) {
      const std::string what = std::string(model) + " grasp " + g["id"].dump();
      expect_grasp_complete(g, what);
      if (!g["stability_index"].is_number()) continue;
      EXPECT_LE(g["stability_index"].get<double>(), previous) << what << ": ranked by the index";
      previous = g["stability_index"].get<double>();
      const std::string grasp = testing::write_temp_file("wuson_grasp.json", g.dump());
      const CliRun score =
          run("score " + wuson + " --unit cm --contact-model " + model + " --grasp " + grasp);
      ASSERT_EQ(score.status, 0) << score.err;
      const auto scored = nlohmann::json::parse(score.out);
      EXPECT_TRUE(scored["rejected"].is_null()) << what << ": " << scored["rejected"];
      expect_grasp_complete(scored["grasp"], what + " (score)");
    }
  }
}

// A rejected score holds nothing: no width, no contacts, no index, no epsilon (null, not
// placeholders of zeros at the origin); the pose that was asked about stays.
TEST(CommandLine, RejectedScoreHasNullFiguresAndKeepsItsPose) {
  const std::string path =
      testing::write_temp_file("bottle_rejected.stl", to_binary_stl(make_pet_bottle(2.0)));
  const CliRun plan = run("plan " + path + " --max-grasps 1");
  ASSERT_EQ(plan.status, 0) << plan.err;
  const auto top = nlohmann::json::parse(plan.out)["grasps"][0];
  auto far = top;
  far["pose"] = {{"position", {1, 1, 1}}};
  // The palm's side of the grasp is solid: a plane through the TCP facing along approach.
  const std::string table = testing::write_temp_file(
      "solid_behind.json",
      nlohmann::json::array(
          {{{"type", "plane"}, {"point", top["pose"]["position"]}, {"normal", top["approach"]}}})
          .dump());
  const std::vector<std::tuple<std::string, nlohmann::json, std::string, std::string>> cases = {
      {"no_contact", far, "", "no_contact"},
      {"obstacle", top, " --obstacles " + table, "obstacle"}};
  for (const auto& [name, grasp, extra, reason] : cases) {
    const std::string grasp_path = testing::write_temp_file("rejected_grasp.json", grasp.dump());
    const CliRun r = run("score " + path + " --grasp " + grasp_path + extra);
    ASSERT_EQ(r.status, 0) << name << ": " << r.err;
    const auto answer = nlohmann::json::parse(r.out);
    EXPECT_EQ(answer["rejected"], reason) << name;
    const auto& g = answer["grasp"];
    for (const char* key : {"width", "contacts", "stability_index", "epsilon"}) {
      ASSERT_TRUE(g.contains(key)) << name << " " << key;
      EXPECT_TRUE(g[key].is_null()) << name << " " << key << ": " << g[key];
    }
    ASSERT_TRUE(g["pose"]["position"].is_array()) << name;
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(g["pose"]["position"][i].get<double>(),
                  grasp["pose"]["position"][i].get<double>(), 1e-6)
          << name;
  }
}

// issue 10: --obstacles takes the server's obstacle forms, base64 mesh files included.
// A 4 mm slab through the TCP, across the approach, cuts both fingers: sent as
// {vertices, faces} or as a base64 STL, the grasp is rejected for the obstacle alike;
// a mesh_id, which the command line cannot resolve, is refused by name.
TEST(CommandLine, MeshObstacleAsBase64FileRejectsLikeTheSameArrays) {
  const std::string path =
      testing::write_temp_file("bottle_slab.stl", to_binary_stl(make_pet_bottle(2.0)));
  const CliRun plan = run("plan " + path + " --max-grasps 1");
  ASSERT_EQ(plan.status, 0) << plan.err;
  const auto top = nlohmann::json::parse(plan.out)["grasps"][0];
  const std::string grasp = testing::write_temp_file("slab_grasp.json", top.dump());
  ASSERT_TRUE(
      nlohmann::json::parse(run("score " + path + " --grasp " + grasp).out)["rejected"].is_null());

  Mesh slab = make_box(Eigen::Vector3d(0.5, 0.5, 0.004));
  Eigen::Vector3d approach, p_WT;
  for (int i = 0; i < 3; ++i) {
    approach[i] = top["approach"][i].get<double>();
    p_WT[i] = top["pose"]["position"][i].get<double>();
  }
  const Eigen::Matrix3d R =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), approach).toRotationMatrix();
  nlohmann::json vertices = nlohmann::json::array(), faces = nlohmann::json::array();
  for (auto& v : slab.vertices) {
    v = R * v + p_WT;
    vertices.push_back({v.x(), v.y(), v.z()});
  }
  for (const auto& f : slab.faces) faces.push_back({f[0], f[1], f[2]});
  const std::vector<std::pair<std::string, nlohmann::json>> forms = {
      {"arrays", {{"vertices", vertices}, {"faces", faces}}},
      {"base64 stl", {{"format", "stl"}, {"data", api::encode_base64(to_binary_stl(slab))}}}};
  for (const auto& [name, mesh] : forms) {
    const std::string obstacles = testing::write_temp_file(
        "slab.json", nlohmann::json::array({{{"type", "mesh"}, {"mesh", mesh}}}).dump());
    const CliRun r = run("score " + path + " --grasp " + grasp + " --obstacles " + obstacles);
    ASSERT_EQ(r.status, 0) << name << ": " << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["rejected"], "obstacle") << name;
  }

  const std::string by_id = testing::write_temp_file(
      "slab_id.json", R"([{"type": "mesh", "mesh_id": ")" + std::string(64, 'a') + R"("}])");
  const CliRun r = run("score " + path + " --grasp " + grasp + " --obstacles " + by_id);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("obstacles[0].mesh_id: the command line holds no meshes"), std::string::npos)
      << r.err;
}

TEST(CommandLine, BadInputExitsTwoWithOneLine) {
  const std::string truncated = to_binary_stl(make_sphere(0.04, 0.1)).substr(0, 1000);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"truncated.stl", truncated},
      {"garbage.obj", std::string(4096, '\x7f')},
      {"billion.off", "OFF\n1000000000 1000000000 0\n0 0 0\n"},
      {"nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"},
      {"points.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty "
       "float z\n"
       "end_header\n0 0 0\n1 0 0\n0 1 0\n"},
      {"unknown.xyz", "0 0 0\n"}};
  for (const auto& [name, bytes] : cases) {
    const CliRun r = run("segment " + testing::write_temp_file(name, bytes));
    EXPECT_EQ(r.status, 2) << name << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << name;
    ASSERT_FALSE(r.err.empty()) << name;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << name << ": " << r.err;
  }
  // Options out of range are bad input too.
  const std::string ok = testing::write_temp_file("ok.stl", to_binary_stl(make_sphere(0.04, 0.1)));
  EXPECT_EQ(run("segment " + ok + " --levels -1").status, 2);
  EXPECT_EQ(run("segment " + ok + " --unit furlong").status, 2);
  EXPECT_EQ(run("segment /no/such/file.stl").status, 2);
  EXPECT_EQ(run("plan " + ok + " --contact-model magic").status, 2);
}

// A server without its import worker (a binary copied alone) refuses to start, naming the
// path it looked for and how to name another, instead of answering every file with 500.
TEST(CommandLine, ServeWithoutItsImportWorkerRefusesToStart) {
  const std::string err_path = testing::write_temp_file("serve_stderr.txt", "");
  const std::string command = "QUADGRASP_IMPORT_WORKER=/nonexistent/quadgrasp-import timeout 20 " +
                              testing::bin_dir() + "/quadgrasp serve --listen 127.0.0.1:0 2> " +
                              err_path;
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  const std::string err = testing::read_file(err_path);
  EXPECT_EQ(err.find("\"listening\""), std::string::npos) << err;
  EXPECT_NE(err.find("cannot run the import worker /nonexistent/quadgrasp-import"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("QUADGRASP_IMPORT_WORKER"), std::string::npos) << err;
}

// A non-finite vertex is named with the file's own coordinates, not with what the
// node transform (identity here) makes of them (NaN in all three).
TEST(CommandLine, ANonFiniteVertexIsNamedWithItsOwnCoordinates) {
  for (const auto& [bytes, values] : std::vector<std::pair<std::string, std::string>>{
           {"v 0 0 0\nv 1 0 0\nv 0.25 nan -2\nf 1 2 3\n", "(0.25, nan, -2)"},
           {"v 0 0 0\nv 1 0 0\nv 0 1 inf\nf 1 2 3\n", "(0, 1, inf)"}}) {
    const CliRun r = run("segment " + testing::write_temp_file("nonfinite.obj", bytes));
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("vertex 2 has a non-finite coordinate " + values), std::string::npos)
        << r.err;
  }
}

// issue 13: `quadgrasp view MESH` serves on loopback with the mesh loaded and prints the
// viewer's URL (one line on stdout); the page and the mesh by id answer there; SIGTERM
// ends it cleanly. A bad mesh is bad input: exit 2, one line, no server left behind.
TEST(CommandLine, ViewServesTheViewerWithTheMeshAndPrintsItsUrl) {
  const std::string mesh =
      testing::write_temp_file("view.stl", to_binary_stl(make_sphere(0.04, 0.5)));
  const std::string err_path = testing::write_temp_file("view_stderr.txt", "");
  FILE* pipe = popen(("sh -c 'echo $$; exec " + testing::bin_dir() + "/quadgrasp view " + mesh +
                      " 2> " + err_path + "'")
                         .c_str(),
                     "r");
  ASSERT_NE(pipe, nullptr);
  char line[512];
  ASSERT_NE(fgets(line, sizeof line, pipe), nullptr);
  const int pid = std::atoi(line);
  ASSERT_GT(pid, 0);
  ASSERT_NE(fgets(line, sizeof line, pipe), nullptr) << testing::read_file(err_path);
  std::string url = line;
  url.erase(url.find_last_not_of("\n") + 1);
  const std::string prefix = "http://127.0.0.1:";
  ASSERT_EQ(url.rfind(prefix, 0), 0u) << url;
  const size_t id_at = url.find("/viewer?mesh_id=");
  ASSERT_NE(id_at, std::string::npos) << url;
  const std::string base = url.substr(0, id_at), id = url.substr(id_at + 16);
  EXPECT_EQ(id.size(), 64u);
  auto http_status = [](const std::string& curl_args) {
    FILE* p = popen(("curl -s -o /dev/null -w '%{http_code}' " + curl_args).c_str(), "r");
    char code[16] = {};
    if (p) {
      if (!fgets(code, sizeof code, p)) code[0] = 0;
      pclose(p);
    }
    return std::atoi(code);
  };
  EXPECT_EQ(http_status("'" + url + "'"), 200);
  EXPECT_EQ(http_status(base + "/viewer/viewer.js"), 200);
  EXPECT_EQ(http_status("-H 'Content-Type: application/json' -d '{\"mesh_id\":\"" + id +
                        "\",\"include\":[\"geometry\"]}' " + base + "/v1/segment"),
            200);
  kill(pid, SIGTERM);
  const int status = pclose(pipe);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << testing::read_file(err_path);

  const CliRun bad = run("view " + testing::write_temp_file("bad_view.stl", "solid x\n"));
  EXPECT_EQ(bad.status, 2) << bad.err;
  EXPECT_TRUE(bad.out.empty()) << bad.out;
  EXPECT_NE(bad.err.find("quadgrasp: error: "), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("truncated"), std::string::npos) << bad.err;
}

// issue 13: --pressure on plan and score gives each contact its pressure field, as the
// server's "include": ["pressure"]: the cells' means sum to the force integral, and a
// score of the plan's grasp gives the same field back.
TEST(CommandLine, PlanAndScoreGiveThePressureFieldsOnRequest) {
  const std::string mesh =
      testing::write_temp_file("pressure.stl", to_binary_stl(make_sphere(0.04, 0.5)));
  const CliRun planned = run("plan " + mesh + " --max-grasps 2 --pressure");
  ASSERT_EQ(planned.status, 0) << planned.err;
  const auto answer = nlohmann::json::parse(planned.out);
  ASSERT_FALSE(answer["grasps"].empty());
  const auto& field = answer["grasps"][0]["contacts"][0]["pressure"];
  ASSERT_TRUE(field.is_object()) << planned.out.substr(0, 400);
  double sum = 0;
  for (double v : field["values"]) sum += v;
  const double force = field["force_integral"];
  EXPECT_NEAR(sum * field["dy"].get<double>() * field["dz"].get<double>(), force, 1e-6 * force);
  EXPECT_EQ(field["regions"], 1);  // a sphere: one patch
  EXPECT_FALSE(
      nlohmann::json::parse(run("plan " + mesh + " --max-grasps 1").out)["grasps"][0]["contacts"][0]
          .contains("pressure"));
  const std::string grasp =
      testing::write_temp_file("pressure_grasp.json", answer["grasps"][0].dump());
  const CliRun scored = run("score " + mesh + " --grasp " + grasp + " --pressure");
  ASSERT_EQ(scored.status, 0) << scored.err;
  const auto back = nlohmann::json::parse(scored.out)["grasp"]["contacts"][0]["pressure"];
  EXPECT_NEAR(back["force_integral"].get<double>(), force, 1e-6 * force);
}

// issue 9: the command line's answers carry the same warnings as the server's.
TEST(CommandLine, AnswersCarryWarningsThatNameTheCause) {
  const std::string bottle =
      testing::write_temp_file("bottle_warn.stl", to_binary_stl(make_pet_bottle(0.5)));
  const CliRun segment = run("segment " + bottle);
  ASSERT_EQ(segment.status, 0) << segment.err;
  EXPECT_EQ(nlohmann::json::parse(segment.out)["warnings"], nlohmann::json::array());

  // The bottle (z from 0 to 230 mm) sunk 40 mm into a table, read in centimetres (2.3 mm tall).
  const std::string table = testing::write_temp_file(
      "table.json", R"([{"type": "plane", "point": [0, 0, 0], "normal": [0, 0, 1]}])");
  const std::string sunk = testing::write_temp_file("sunk.json", R"({"position": [0, 0, -0.04]})");
  const CliRun plan =
      run("plan " + bottle + " --max-grasps 2 --obstacles " + table + " --object-pose " + sunk);
  ASSERT_EQ(plan.status, 0) << plan.err;
  const auto answer = nlohmann::json::parse(plan.out);
  ASSERT_TRUE(answer["warnings"].is_array());
  bool below = false;
  for (const auto& w : answer["warnings"])
    below |= w.get<std::string>().rfind("the object lies up to 40 mm below obstacles[0] (a plane)",
                                        0) == 0;
  EXPECT_TRUE(below) << answer["warnings"];
  if (answer["grasps"].empty()) {
    EXPECT_EQ(answer["warnings"][0].get<std::string>().rfind("no grasp: ", 0), 0u);
  }

  const CliRun tiny = run("plan " + bottle + " --unit cm");
  ASSERT_EQ(tiny.status, 0) << tiny.err;
  const auto small = nlohmann::json::parse(tiny.out);
  EXPECT_TRUE(small["grasps"].empty());
  ASSERT_GE(small["warnings"].size(), 2u) << small["warnings"];
  EXPECT_EQ(small["warnings"][0].get<std::string>().rfind("no grasp: ", 0), 0u)
      << small["warnings"];
  EXPECT_EQ(small["warnings"][1],
            "the object is 2.3 mm across (the largest side of its bounding box), under 5 mm: is "
            "the unit right? it was "
            "read in cm; with unit m it would be 230 mm");

  const std::string far =
      testing::write_temp_file("far.json", R"({"pose": {"position": [1, 1, 1]}})");
  const CliRun score = run("score " + bottle + " --grasp " + far);
  ASSERT_EQ(score.status, 0) << score.err;
  const auto scored = nlohmann::json::parse(score.out);
  ASSERT_FALSE(scored["warnings"].empty());
  EXPECT_EQ(scored["warnings"][0].get<std::string>().rfind("no grasp: this pose is rejected (", 0),
            0u);
}

// issue 9: the JSON files of the command line are checked as the server checks them.
TEST(CommandLine, PosesAndGripperFilesAreCheckedAndNamed) {
  const std::string bottle =
      testing::write_temp_file("bottle_pose.stl", to_binary_stl(make_pet_bottle(0.3)));
  const struct {
    std::string flag, json, message;  // message: empty = accepted
  } cases[] = {
      {"--object-pose",
       R"({"matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1], "position": [0, 0, 0]})",
       "object_pose: both matrix and position/orientation given"},
      {"--object-pose", R"({"orientation": [0, 0, 0, 0]})",
       "object_pose.orientation: not a rotation"},
      {"--object-pose", R"({"orientation": [0, 0, 0.6, 0.8]})", ""},
      {"--obstacles",
       R"([{"type": "box", "pose": {"matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1], "orientation": [0,0,0,1]}, "size": [0.1, 0.1, 0.1]}])",
       "obstacles[0].pose: both matrix and position/orientation given"},
      {"--gripper", R"({"pad_width": 1e-6})", "pad_width (1e-06 m)"},
      {"--grasp",
       R"({"pose": {"position": [0, 0, 0.1], "matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0.2, 0,0,0,1]}})",
       "grasp.pose: matrix and position/orientation disagree"},
      {"--grasp",
       R"({"pose": {"position": [0, 0, 0.1], "matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0.1, 0,0,0,1]}})",
       ""},
  };
  for (const auto& k : cases) {
    const std::string path = testing::write_temp_file("input.json", k.json);
    const std::string command = k.flag == "--grasp"
                                    ? "score " + bottle + " --grasp " + path
                                    : "plan " + bottle + " --max-grasps 1 " + k.flag + " " + path;
    const CliRun r = run(command);
    if (k.message.empty()) {
      EXPECT_EQ(r.status, 0) << k.json << ": " << r.err;
    } else {
      EXPECT_EQ(r.status, 2) << k.json;
      EXPECT_NE(r.err.find(k.message), std::string::npos) << k.json << ": " << r.err;
    }
  }
}

// issue 11: a JSON-valued flag takes inline JSON (a value starting with { or [) or a
// file's path; `--gripper '{"pad_width": 0.015}'` used to answer "cannot read".
TEST(CommandLine, JsonValuedFlagsTakeInlineJsonOrAFile) {
  const std::string bottle =
      testing::write_temp_file("bottle_inline.stl", to_binary_stl(make_pet_bottle(0.5)));
  const CliRun inline_gripper =
      run("plan " + bottle + " --max-grasps 1 --gripper '  {\"pad_width\": 0.015}'");
  ASSERT_EQ(inline_gripper.status, 0) << inline_gripper.err;
  EXPECT_EQ(nlohmann::json::parse(inline_gripper.out)["gripper"]["pad_width"], 0.015);
  const std::string file =
      testing::write_temp_file("gripper_inline.json", R"({"pad_width": 0.015})");
  const CliRun from_file = run("plan " + bottle + " --max-grasps 1 --gripper " + file);
  ASSERT_EQ(from_file.status, 0) << from_file.err;
  EXPECT_EQ(nlohmann::json::parse(from_file.out)["grasps"],
            nlohmann::json::parse(inline_gripper.out)["grasps"]);
  const CliRun inline_table = run("plan " + bottle +
                                  " --max-grasps 1 --obstacles '[{\"type\": \"plane\", \"point\": "
                                  "[0, 0, 0], \"normal\": [0, 0, 1]}]' "
                                  "--object-pose '{\"position\": [0, 0, 0.001]}'");
  ASSERT_EQ(inline_table.status, 0) << inline_table.err;
  EXPECT_TRUE(nlohmann::json::parse(inline_table.out)["grasps"][0].contains("pose_world"));
  const std::string grasp = nlohmann::json::parse(inline_gripper.out)["grasps"][0].dump();
  const CliRun inline_grasp =
      run("score " + bottle + " --gripper '{\"pad_width\": 0.015}' --grasp '" + grasp + "'");
  ASSERT_EQ(inline_grasp.status, 0) << inline_grasp.err;
  EXPECT_TRUE(nlohmann::json::parse(inline_grasp.out)["rejected"].is_null());

  const struct {
    std::string args, message;
  } bad[] = {
      {"--gripper '{\"pad_width\": 0.015'",
       "--gripper: starts with { but is not valid JSON (inline JSON, or the path of a JSON file)"},
      {"--gripper pad_width=0.015",
       "--gripper: cannot read the file pad_width=0.015 (a value starting with { or [ is read as "
       "inline JSON, any other as a file's path)"},
      {"--obstacles '[{]'",
       "--obstacles: starts with [ but is not valid JSON (inline JSON, or the path of a JSON "
       "file)"},
      {"--object '{\"mass\": 0}'", "object.mass: must be a mass in (0, 10000] kg"},
  };
  for (const auto& k : bad) {
    const CliRun r = run("plan " + bottle + " " + k.args);
    EXPECT_EQ(r.status, 2) << k.args;
    EXPECT_EQ(r.err, "quadgrasp: error: " + k.message + "\n") << k.args;
  }
  const CliRun help = run("plan --help");
  EXPECT_NE(help.out.find("inline JSON, or the path of a JSON file"), std::string::npos)
      << help.out;
}

// issue 11: --object, --gravity, --pose-tolerance, --support, --rank-by, --min-separation
// reach the same parser as the server's fields and come back in the echo.
TEST(CommandLine, ObjectSupportAndRankingFlagsAreEchoedAndChecked) {
  const std::string bottle =
      testing::write_temp_file("bottle_object.stl", to_binary_stl(make_pet_bottle(0.5)));
  const CliRun plan = run("plan " + bottle +
                          " --max-grasps 3 --support lowest --object '{\"mass\": 0.35}'"
                          " --gravity 0,0,-9.8 --pose-tolerance off --rank-by epsilon"
                          " --min-separation '{\"position\": 0.01}'"
                          " --gripper '{\"max_grip_force\": 30}'");
  ASSERT_EQ(plan.status, 0) << plan.err;
  const auto a = nlohmann::json::parse(plan.out);
  EXPECT_EQ(a["gripper"]["max_grip_force"], 30.0);
  EXPECT_EQ(a["object"]["mass"], 0.35);
  EXPECT_EQ(a["object"]["mass_from"], "request");
  EXPECT_EQ(a["object"]["center_of_mass_from"], "volume_centroid");
  EXPECT_NEAR(a["object"]["center_of_mass"][2].get<double>(), 0.1, 0.04) << "inside the bottle";
  EXPECT_EQ(a["gravity"], nlohmann::json::array({0.0, 0.0, -9.8}));
  EXPECT_TRUE(a["pose_tolerance"].is_null());
  EXPECT_EQ(a["rank_by"], "epsilon");
  EXPECT_EQ(a["min_separation"]["position"], 0.01);
  // The bottle stands on z = 0: the plane is there, facing up, and no grasp comes from below.
  EXPECT_NEAR(a["support"]["point"][2].get<double>(), 0, 1e-3);
  EXPECT_EQ(a["support"]["normal"], nlohmann::json::array({0.0, 0.0, 1.0}));
  ASSERT_FALSE(a["grasps"].empty());
  for (const auto& g : a["grasps"]) {
    EXPECT_LT(g["approach"][2].get<double>(), 0.9) << g["pose"];
    expect_all_numbers_finite(g, "grasp " + g["id"].dump());
    EXPECT_FALSE(g.contains("robust_index")) << "the tolerance is off";
  }
  const std::string object = testing::write_temp_file("object.json", R"({"density": 1000})");
  const CliRun score =
      run("score " + bottle + " --object " + object +
          " --pose-tolerance '{\"position\": 0.005}' --grasp '" + a["grasps"][0].dump() + "'");
  ASSERT_EQ(score.status, 0) << score.err;
  const auto s = nlohmann::json::parse(score.out);
  EXPECT_EQ(s["object"]["mass_from"], "density");
  EXPECT_GT(s["object"]["volume"].get<double>(), 1e-4);
  EXPECT_NEAR(s["object"]["mass"].get<double>(), 1000 * s["object"]["volume"].get<double>(), 1e-9);
  EXPECT_EQ(s["pose_tolerance"]["position"], 0.005);
  EXPECT_FALSE(s.contains("rank_by"));

  // The 12-triangle box without two of its faces: not closed.
  testing::TinyMesh open = testing::tiny_box();
  open.faces.resize(10);
  const std::string open_box = testing::write_temp_file("open_box.stl", testing::binary_stl(open));
  const struct {
    std::string command, message;
  } bad[] = {
      {"plan " + bottle + " --rank-by required_grip_force",
       "rank_by: required_grip_force needs an object {mass or density} to weigh"},
      {"plan " + bottle + " --rank-by robust_index --pose-tolerance off",
       "rank_by: robust_index needs a pose tolerance, and pose_tolerance is null"},
      {"plan " + bottle + " --gravity 0,0,0", "gravity: its magnitude is 0 m/s²"},
      {"plan " + bottle + " --pose-tolerance '{\"position\": 1}'",
       "pose_tolerance.position: must be a length in [0, 0.05] m"},
      {"plan " + open_box + " --object '{\"density\": 1000}'",
       "object.density: the mesh is not closed"},
      {"score " + open_box + " --object '{\"mass\": 0.2}' --grasp '{\"pose\": {}}'",
       "object.center_of_mass: required for this mesh: it is not closed"},
  };
  for (const auto& k : bad) {
    const CliRun r = run(k.command);
    EXPECT_EQ(r.status, 2) << k.command;
    EXPECT_EQ(r.err.rfind("quadgrasp: error: " + k.message, 0), 0u) << k.command << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  const CliRun given_com = run("score " + open_box +
                               " --object '{\"mass\": 0.2, \"center_of_mass\": [0.02, 0.04, 0.05]}'"
                               " --grasp '{\"pose\": {}}'");
  EXPECT_EQ(given_com.status, 0) << given_com.err;
  EXPECT_EQ(run("plan " + bottle + " --support table").status, 2);
}

// Issue 11's acceptance on the shipped bottle (350 g), asked as a user would. Standing
// upright on a table, a side grasp at the waist needs m·g/(2μ) (its closing axis is
// horizontal through the bottle's axis). Lying on its side (z_O along x_W, so x_O points
// down), a top-down grasp at the cap needs many times the force of one at the waist: the
// weight's torque about the closing axis grows with the distance to the centre of mass
// and falls on the cap's smaller e_n (the paper's slip). With max_grip_force between the
// two, the waist holds and the cap does not.
TEST(CommandLine, TheLyingBottleSlipsAtTheCapAndHoldsAtTheWaist) {
  const std::string bottle = testing::source_dir() + "/clients/meshes/pet_bottle.stl";
  const double mass = 0.35, g = 9.81, mu = GripperParams{}.friction;
  const CliRun upright =
      run("plan " + bottle + " --support lowest --object '{\"mass\": 0.35}' --max-grasps 3");
  ASSERT_EQ(upright.status, 0) << upright.err;
  const auto u = nlohmann::json::parse(upright.out);
  ASSERT_FALSE(u["grasps"].empty());
  const auto& best = u["grasps"][0];
  EXPECT_NEAR(best["pose"]["position"][2].get<double>(), 0.085, 0.005) << "the waist";
  EXPECT_NEAR(best["approach"][2].get<double>(), 0, 0.05) << "a side grasp";
  EXPECT_NEAR(best["required_grip_force"].get<double>(), mass * g / (2 * mu),
              0.01 * mass * g / (2 * mu));

  // Lying: R_WO = a quarter turn about y_W. Top-down is approach_W = −z_W, i.e.
  // approach_O = +x_O.
  const std::string lying =
      " --support lowest --object '{\"mass\": 0.35}' --max-grasps 30"
      " --object-pose '{\"orientation\": [0, 0.70710678118654752, 0, "
      "0.70710678118654752]}' --gripper '{\"max_grip_force\": 30}'";
  const CliRun side = run("plan " + bottle + lying);
  ASSERT_EQ(side.status, 0) << side.err;
  const auto a = nlohmann::json::parse(side.out);
  const nlohmann::json *waist = nullptr, *cap = nullptr;
  for (const auto& grasp : a["grasps"]) {
    if (grasp["approach"][0].get<double>() < 0.95) continue;  // not top-down
    const double z = grasp["pose"]["position"][2].get<double>();
    if (!waist && std::abs(z - 0.085) < 0.01) waist = &grasp;
    if (!cap && z > 0.2) cap = &grasp;
  }
  ASSERT_TRUE(waist && cap) << "a top-down grasp at the waist and at the cap among the 30";
  const double f_waist = (*waist)["required_grip_force"].get<double>(),
               f_cap = (*cap)["required_grip_force"].get<double>();
  EXPECT_GT(f_cap, 5 * f_waist) << "waist " << f_waist << " N, cap " << f_cap << " N";
  // A lower bound from the torque alone: about the line through the two contact points
  // no contact force has a moment, only the pads' torsion, each at most μ N_i e_n,i with
  // N_i ≤ 2N; the weight m·g is +x_O here (x_O points down).
  auto vec = [](const nlohmann::json& v) {
    return Eigen::Vector3d(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
  };
  const Eigen::Vector3d p1 = vec((*cap)["contacts"][0]["position"]),
                        p2 = vec((*cap)["contacts"][1]["position"]),
                        com = vec(a["object"]["center_of_mass"]);
  const double torque =
      std::abs((p2 - p1).normalized().dot((com - p1).cross(Eigen::Vector3d(mass * g, 0, 0))));
  const double e_max = std::max((*cap)["contacts"][0]["e_n"].get<double>(),
                                (*cap)["contacts"][1]["e_n"].get<double>());
  EXPECT_GE(f_cap, torque / (2 * mu * e_max) * (1 - 1e-6));
  EXPECT_GT(torque, 0.1 * mass * g) << "the cap is over 10 cm from the centre of mass";
  ASSERT_LT(f_waist, 30);
  ASSERT_GT(f_cap, 30);
  EXPECT_EQ((*waist)["holds"], true);
  EXPECT_NEAR((*waist)["grip_force_margin"].get<double>(), 30 - f_waist, 1e-9);
  EXPECT_EQ((*cap)["holds"], false);
  EXPECT_LT((*cap)["grip_force_margin"].get<double>(), 0);
}

}  // namespace
}  // namespace quadgrasp
