// The importer on bad input: every case must end in an InputError with one readable
// line, never a crash of this process, a hang or an exhausted machine (the
// worker's peak memory stays under its 1 GiB limit). Most cases run twice: with the
// in-process pre-checks (the normal path), and without them, to show that the worker
// alone contains what assimp does with the bytes.
#include <chrono>
#include <cstring>
#include <filesystem>
#include <random>

#include <gtest/gtest.h>

#include "core/common/errors.h"
#include "core/common/sanitizers.h"
#include "core/import/mesh_import.h"
#include "tests/support/test_meshes.h"
#include "tests/support/tiny_mesh_files.h"

namespace quadgrasp {
namespace {

using testing::TinyMesh;

// Some inputs make assimp loop forever (a binary PLY cut inside its header does): the
// worker's wall-clock limit ends those in an InputError (4 s keeps this test quick). A
// hang the limit does not end shows as the test's timeout, not as a timed assertion.
constexpr double kWorkerSeconds = 4;
constexpr size_t kGiB = size_t{1} << 30;

struct Outcome {
  bool imported = false;  // no exception at all
  size_t faces = 0;
  std::optional<InputErrorKind> kind;  // set when an InputError was thrown
  std::string message;
  double seconds = 0;
  ImportStats stats;
};

Outcome run(std::string_view bytes, MeshFormat format, bool prechecks = true) {
  ImportOptions o;
  o.format = format;
  o.prechecks = prechecks;
  o.limits.worker_seconds = kWorkerSeconds;
  Outcome out;
  const auto t = std::chrono::steady_clock::now();
  try {
    out.faces = import_mesh(bytes, o, &out.stats).mesh.faces.size();
    out.imported = true;
  } catch (const InputError& e) {
    out.kind = e.kind();
    out.message = e.what();
  }  // anything else escapes and fails the test: it would be a 500
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  return out;
}

constexpr MeshFormat kFormats[] = {MeshFormat::stl, MeshFormat::obj, MeshFormat::ply,
                                   MeshFormat::off, MeshFormat::glb};

void expect_refused(const Outcome& o, const std::string& what) {
  EXPECT_FALSE(o.imported) << what << " imported " << o.faces << " faces";
  EXPECT_TRUE(o.kind.has_value()) << what;
  EXPECT_FALSE(o.message.empty()) << what;
  EXPECT_EQ(o.message.find('\n'), std::string::npos) << what << ": " << o.message;
  if (o.stats.worker_started && !kSanitizerBuild) {  // no address-space limit there
    EXPECT_LT(o.stats.worker_peak_rss_bytes, kGiB) << what;
  }
}

TEST(BadInput, AssimpsInvalidModelsAreRefusedInEveryFormat) {
  const std::filesystem::path dir = "/usr/share/assimp/models/invalid";
  if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << "assimp-testmodels not installed";
  size_t cases = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().filename() == "readme.txt") continue;
    const std::string bytes = testing::read_file(entry.path().string());
    std::vector<MeshFormat> hints(std::begin(kFormats), std::end(kFormats));
    if (auto own = mesh_format_from_filename(entry.path().string())) hints.push_back(*own);
    for (MeshFormat f : hints)
      for (bool prechecks : {true, false}) {
        const std::string what = entry.path().filename().string() + " as " +
                                 std::string(to_string(f)) + (prechecks ? "" : " (worker only)");
        const Outcome o = run(bytes, f, prechecks);
        ++cases;
        // malformed2.obj is a cube behind one empty "f" line: assimp alone reads the cube,
        // which is a fair reading; with the pre-checks it is refused as malformed.
        if (!prechecks && o.imported && entry.path().filename() == "malformed2.obj") continue;
        expect_refused(o, what);
      }
  }
  EXPECT_GT(cases, 100u);
}

TEST(BadInput, OutOfMemoryOffIsRefusedByTheHeaderCheckAndContainedByTheWorker) {
  const std::string path = "/usr/share/assimp/models/invalid/OutOfMemory.off";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "assimp-testmodels not installed";
  const std::string bytes = testing::read_file(path);
  ASSERT_EQ(bytes.size(), 309u);

  const Outcome checked = run(bytes, MeshFormat::off);
  expect_refused(checked, "OutOfMemory.off");
  EXPECT_EQ(checked.kind, InputErrorKind::malformed);
  EXPECT_NE(checked.message.find("353535235358 vertices"), std::string::npos) << checked.message;
  EXPECT_FALSE(checked.stats.worker_started);

  // Without the check assimp allocates for the declared vertex count (wrapped to 32
  // bits, 1.3e9 vertices: 16 GB): the address-space limit makes that a bad_alloc,
  // reported as too large.
  if (kSanitizerBuild) GTEST_SKIP() << "no address-space limit under a sanitizer (sanitizers.h)";
  const Outcome contained = run(bytes, MeshFormat::off, /*prechecks=*/false);
  expect_refused(contained, "OutOfMemory.off (worker only)");
  EXPECT_EQ(contained.kind, InputErrorKind::too_large);
  EXPECT_NE(contained.message.find("more than 1 GiB of memory"), std::string::npos)
      << contained.message;
  EXPECT_TRUE(contained.stats.worker_peak_rss_exact);
  std::printf("OutOfMemory.off: pre-check %.3f ms; worker only %.1f ms, peak RSS %.1f MiB: %s\n",
              1e3 * checked.seconds, 1e3 * contained.seconds,
              contained.stats.worker_peak_rss_bytes / 1048576.0, contained.message.c_str());
}

// Files of a sphere in every format, cut short at several places. Text files are cut
// just after the second token of a line, so the cut never leaves a shorter file that is
// valid (a cut at a line's end, or inside the last number of an OBJ, would).
TEST(BadInput, TruncatedFilesAreRefused) {
  const TinyMesh sphere = testing::tiny_sphere(10, 12);
  struct File {
    const char* name;
    MeshFormat format;
    std::string bytes;
    bool text;
  };
  const File files[] = {{"binary stl", MeshFormat::stl, testing::binary_stl(sphere), false},
                        {"ascii stl", MeshFormat::stl, testing::ascii_stl(sphere), true},
                        {"obj", MeshFormat::obj, testing::obj(sphere), true},
                        {"ascii ply", MeshFormat::ply, testing::ascii_ply(sphere), true},
                        {"binary ply", MeshFormat::ply, testing::binary_ply(sphere), false},
                        {"off", MeshFormat::off, testing::off(sphere), true},
                        {"glb", MeshFormat::glb, testing::glb(sphere), false}};
  for (const File& file : files) {
    ASSERT_TRUE(run(file.bytes, file.format).imported) << file.name;
    std::vector<size_t> cuts;
    for (double fraction : {0.02, 0.1, 0.3, 0.5, 0.7, 0.9, 0.97}) {
      size_t cut = static_cast<size_t>(fraction * file.bytes.size());
      if (file.text) {
        const size_t line = file.bytes.find('\n', cut) + 1;
        size_t end = line;
        for (int token = 0; token < 2; ++token) {
          while (file.bytes[end] == ' ') ++end;
          while (file.bytes[end] != ' ' && file.bytes[end] != '\n') ++end;
        }
        cut = end;
      }
      cuts.push_back(cut);
    }
    if (!file.text) cuts.insert(cuts.end(), {file.bytes.size() - 1, file.bytes.size() - 4});
    for (size_t cut : cuts) {
      const std::string what = std::string(file.name) + " cut at " + std::to_string(cut) + " of " +
                               std::to_string(file.bytes.size());
      const std::string_view cut_bytes(file.bytes.data(), cut);
      const Outcome checked = run(cut_bytes, file.format);
      expect_refused(checked, what);
      EXPECT_EQ(checked.kind, InputErrorKind::malformed) << what;
      // The worker alone must not crash this process or hang. It does not refuse all of
      // these: assimp reads a truncated ASCII PLY by repeating its last face line, for
      // one, which is why the pre-checks walk the body.
      const Outcome alone = run(cut_bytes, file.format, /*prechecks=*/false);
      if (alone.seconds > kWorkerSeconds)
        std::printf("%s, worker only: %s\n", what.c_str(), alone.message.c_str());
    }
  }
}

TEST(BadInput, GarbageBytesAreRefusedWhateverTheFormatHint) {
  std::mt19937 rng(20240613);
  std::string binary(4096, '\0'), text(4096, ' ');
  for (char& c : binary) c = static_cast<char>(rng() & 0xff);
  for (char& c : text) c = static_cast<char>(32 + rng() % 95);
  for (size_t i = 64; i < text.size(); i += 64) text[i] = '\n';
  for (const std::string* bytes : {&binary, &text})
    for (MeshFormat f : kFormats)
      for (bool prechecks : {true, false})
        expect_refused(run(*bytes, f, prechecks),
                       std::string(bytes == &binary ? "binary" : "text") + " garbage as " +
                           std::string(to_string(f)) + (prechecks ? "" : " (worker only)"));
}

// A gzip-compressed file or a zip archive sent as it is gets a message that says so in
// every format, not "truncated" or "not a PLY"; a binary STL whose free 80-byte header
// happens to begin with gzip's magic bytes is still read.
TEST(BadInput, CompressedFilesAndArchivesAreNamed) {
  // gzip: its magic and method (deflate); zip: a local file header.
  std::string gzip = "\x1f\x8b\x08", zip = "PK\x03\x04";
  std::mt19937 rng(20261224);
  for (int i = 0; i < 2000; ++i) {
    gzip += static_cast<char>(rng() & 0xff);
    zip += static_cast<char>(rng() & 0xff);
  }
  for (MeshFormat f : kFormats) {
    const std::string what(to_string(f));
    const Outcome g = run(gzip, f), z = run(zip, f);
    expect_refused(g, "gzip as " + what);
    expect_refused(z, "zip as " + what);
    EXPECT_EQ(g.kind, InputErrorKind::malformed) << what;
    EXPECT_NE(g.message.find("gzip-compressed"), std::string::npos) << what << ": " << g.message;
    EXPECT_NE(z.message.find("zip archive"), std::string::npos) << what << ": " << z.message;
  }
  std::string stl = testing::binary_stl(testing::tiny_box());
  stl.replace(0, 2, "\x1f\x8b");
  const Outcome read = run(stl, MeshFormat::stl);
  EXPECT_TRUE(read.imported) << read.message;
  EXPECT_EQ(read.faces, 12u);
}

TEST(BadInput, EmptyInputIsRefused) {
  for (MeshFormat f : kFormats)
    for (bool prechecks : {true, false})
      expect_refused(run("", f, prechecks), "empty " + std::string(to_string(f)));
}

std::string replace_once(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? s : s.replace(at, from.size(), to);
}

TEST(BadInput, HeaderCountsOfABillionAreRefusedWithoutAllocatingThem) {
  const TinyMesh box = testing::tiny_box();
  std::string stl = testing::binary_stl(box);
  const uint32_t billion = 1'000'000'000;
  std::memcpy(&stl[80], &billion, 4);
  const std::pair<std::string, std::pair<MeshFormat, std::string>> cases[] = {
      {"binary stl", {MeshFormat::stl, stl}},
      {"ascii ply faces",
       {MeshFormat::ply, replace_once(testing::ascii_ply(box), "face 12", "face 1000000000")}},
      {"ascii ply vertices",
       {MeshFormat::ply, replace_once(testing::ascii_ply(box), "vertex 8", "vertex 1000000000")}},
      {"binary ply faces",
       {MeshFormat::ply, replace_once(testing::binary_ply(box), "face 12", "face 1000000000")}},
      {"binary ply vertices",
       {MeshFormat::ply, replace_once(testing::binary_ply(box), "vertex 8", "vertex 1000000000")}},
      {"off faces", {MeshFormat::off, replace_once(testing::off(box), "8 12 0", "8 1000000000 0")}},
      {"off vertices",
       {MeshFormat::off, replace_once(testing::off(box), "8 12 0", "1000000000 12 0")}},
  };
  for (const auto& [name, c] : cases) {
    const Outcome checked = run(c.second, c.first);
    expect_refused(checked, name);
    EXPECT_EQ(checked.kind, InputErrorKind::malformed) << name;
    EXPECT_NE(checked.message.find("1000000000"), std::string::npos) << checked.message;
    EXPECT_FALSE(checked.stats.worker_started) << name;
    const Outcome alone = run(c.second, c.first, /*prechecks=*/false);
    expect_refused(alone, name + " (worker only)");
    EXPECT_TRUE(alone.stats.worker_started);
    std::printf("%s, worker only: %.1f ms, peak RSS %.1f MiB%s: %s\n", name.c_str(),
                1e3 * alone.seconds, alone.stats.worker_peak_rss_bytes / 1048576.0,
                alone.stats.worker_peak_rss_exact ? "" : " (upper bound)", alone.message.c_str());
  }
}

TEST(BadInput, NonFiniteCoordinatesAreRefused) {
  const TinyMesh box = testing::tiny_box();
  TinyMesh nan_box = box, inf_box = box;
  nan_box.vertices[3][1] = std::nanf("");
  inf_box.vertices[5][2] = -HUGE_VALF;
  const std::pair<std::string, std::pair<MeshFormat, std::string>> cases[] = {
      {"obj nan", {MeshFormat::obj, replace_once(testing::obj(box), "v ", "v nan ")}},
      {"obj inf", {MeshFormat::obj, testing::obj(inf_box)}},
      {"ascii ply inf", {MeshFormat::ply, testing::ascii_ply(inf_box)}},
      {"ascii ply nan", {MeshFormat::ply, testing::ascii_ply(nan_box)}},
      {"off nan", {MeshFormat::off, testing::off(nan_box)}},
      {"ascii stl inf", {MeshFormat::stl, testing::ascii_stl(inf_box)}},
      {"binary stl nan", {MeshFormat::stl, testing::binary_stl(nan_box)}},
      {"binary ply inf", {MeshFormat::ply, testing::binary_ply(inf_box)}},
      {"glb nan", {MeshFormat::glb, testing::glb(nan_box)}},
  };
  for (const auto& [name, c] : cases) {
    const Outcome o = run(c.second, c.first);
    expect_refused(o, name);
    EXPECT_EQ(o.kind, InputErrorKind::malformed) << name;
  }
}

TEST(BadInput, OutOfRangeAndNegativeIndicesAreRefused) {
  const TinyMesh box = testing::tiny_box();
  TinyMesh high = box, negative = box;
  high.faces[4][1] = 99;
  negative.faces[7][2] = -3;
  std::string obj_zero = testing::obj(box) + "f 0 1 2\n";
  std::string obj_relative = testing::obj(box) + "f -9 1 2\n";  // 8 vertices before it
  const std::pair<std::string, std::pair<MeshFormat, std::string>> cases[] = {
      {"obj high", {MeshFormat::obj, testing::obj(high)}},
      {"obj zero", {MeshFormat::obj, obj_zero}},
      {"obj relative before the first", {MeshFormat::obj, obj_relative}},
      {"ascii ply high", {MeshFormat::ply, testing::ascii_ply(high)}},
      {"ascii ply negative", {MeshFormat::ply, testing::ascii_ply(negative)}},
      {"binary ply high", {MeshFormat::ply, testing::binary_ply(high)}},
      {"binary ply negative", {MeshFormat::ply, testing::binary_ply(negative)}},
      {"off high", {MeshFormat::off, testing::off(high)}},
      {"off negative", {MeshFormat::off, testing::off(negative)}},
      {"glb high", {MeshFormat::glb, testing::glb(high)}},
  };
  for (const auto& [name, c] : cases) {
    const Outcome o = run(c.second, c.first);
    expect_refused(o, name);
    EXPECT_EQ(o.kind, InputErrorKind::malformed) << name;
  }
  // A valid relative index is fine.
  EXPECT_TRUE(run(testing::obj(box) + "f -1 -2 -3\n", MeshFormat::obj).imported);
}

TEST(BadInput, PointAndLineOnlyFilesAreRefusedAsHoldingNoTriangle) {
  const TinyMesh box = testing::tiny_box();
  std::string v;
  for (const auto& p : box.vertices)
    v += "v " + std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) +
         "\n";
  std::string ply_points = testing::ascii_ply(box);
  ply_points =
      replace_once(ply_points, "element face 12\nproperty list uchar int vertex_indices\n", "");
  ply_points.resize(ply_points.find("3 0 2 1"));
  std::string ply_lines = testing::ascii_ply(box);
  for (size_t at; (at = ply_lines.find("\n3 ")) != std::string::npos;)
    ply_lines.replace(at, 3, "\n2 ");
  // "3 a b c" is now "2 a b c": one value too many for a 2-list, so fix each line up.
  std::string fixed;
  for (size_t start = 0; start < ply_lines.size();) {
    size_t end = ply_lines.find('\n', start);
    std::string line = ply_lines.substr(start, end - start);
    if (line.rfind("2 ", 0) == 0) line = line.substr(0, line.rfind(' '));
    fixed += line + "\n";
    start = end + 1;
  }
  std::string off_lines = testing::off(box);
  for (size_t at; (at = off_lines.find("\n3 ")) != std::string::npos;)
    off_lines.replace(at, 3, "\n2 ");
  const std::pair<std::string, std::pair<MeshFormat, std::string>> cases[] = {
      {"obj points", {MeshFormat::obj, v + "p 1 2 3 4 5\n"}},
      {"obj lines", {MeshFormat::obj, v + "l 1 2 3 4\nl 5 6\n"}},
      {"obj two-corner faces", {MeshFormat::obj, v + "f 1 2\nf 3 4\nf 5 6\n"}},
      {"ply point cloud", {MeshFormat::ply, ply_points}},
      {"ply two-corner faces", {MeshFormat::ply, fixed}},
      {"off two-corner faces", {MeshFormat::off, off_lines}},
  };
  for (const auto& [name, c] : cases)
    for (bool prechecks : {true, false}) {
      const Outcome o = run(c.second, c.first, prechecks);
      expect_refused(o, name + (prechecks ? "" : " (worker only)"));
      EXPECT_EQ(o.kind, InputErrorKind::malformed) << name;
    }
}

TEST(BadInput, StructuralDamageGetsAPreciseMessage) {
  const TinyMesh box = testing::tiny_box();
  const std::string stl = testing::binary_stl(box);
  const std::pair<Outcome, std::string> cases[] = {
      {run(stl.substr(0, stl.size() - 10), MeshFormat::stl), "which take 84 + 50 * 12 = 684"},
      {run(replace_once(testing::ascii_stl(box), "endsolid tiny\n", ""), MeshFormat::stl),
       "without 'endsolid'"},
      {run(replace_once(testing::ascii_stl(box), "endloop", "vertex 1 2 3\nendloop"),
           MeshFormat::stl),
       "expected 'endloop'"},
      {run(replace_once(testing::ascii_ply(box), "end_header", "end_headr"), MeshFormat::ply),
       "no end_header line"},
      // assimp would end the vertex's properties there and read x alone
      {run(replace_once(testing::ascii_ply(box), "property float y",
                        "Created by\nproperty float y"),
           MeshFormat::ply),
       "PLY header line 7: a property after line 6, which ends the element's properties"},
      {run(replace_once(testing::ascii_ply(box), "property float y", "obj_info\nproperty float y"),
           MeshFormat::ply),
       "PLY header line 7: a property after line 6"},
      {run(replace_once(testing::ascii_ply(box), "element face 12", "element face twelve"),
           MeshFormat::ply),
       "PLY header line 8: an element needs a name and a count, found 'twelve'"},
      {run(replace_once(testing::off(box), "OFF", "0FF"), MeshFormat::off), "not an OFF file"},
      {run(testing::off(box) + "", MeshFormat::obj), "no faces"},
      {run(replace_once(testing::obj(box), "f 1 3 2", "f 1/1 3 2"), MeshFormat::obj),
       "corners mix forms"},
      {run(replace_once(testing::obj(box), "f 1 3 2", "f 1/1 3/1 2/1"), MeshFormat::obj),
       "index 1 is out of range (the file has 0 texture coordinates)"},
      {run(replace_once(testing::glb(box), "glTF", "gltf"), MeshFormat::glb), "'glTF'"},
  };
  for (const auto& [o, expected] : cases) {
    expect_refused(o, expected);
    EXPECT_NE(o.message.find(expected), std::string::npos) << o.message;
  }
}

}  // namespace
}  // namespace quadgrasp
