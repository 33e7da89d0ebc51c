// The importer on good input: every format of one mesh gives one mesh id, units, welding,
// degenerate faces, node transforms, no file read but the body, the worker machinery
// (timeouts, crashes, early exits, descriptors, threads), and the shared meshes.
#include <dirent.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "core/common/errors.h"
#include "core/common/sanitizers.h"
#include "core/import/mesh_canonical.h"
#include "core/import/mesh_import.h"
#include "tests/support/child_processes.h"
#include "tests/support/missing_worker.h"
#include "tests/support/test_meshes.h"
#include "tests/support/tiny_mesh_files.h"

namespace quadgrasp {
namespace {

using testing::TinyMesh;

ImportOptions options_for(MeshFormat format, LengthUnit unit = LengthUnit::m) {
  ImportOptions o;
  o.format = format;
  o.unit = unit;
  return o;
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// Signed volume (divergence theorem): positive when the faces point outwards.
double volume(const Mesh& m) {
  double v = 0;
  for (const Face& f : m.faces)
    v += m.vertices[f[0]].dot(m.vertices[f[1]].cross(m.vertices[f[2]])) / 6;
  return v;
}

struct NamedFile {
  std::string name;
  MeshFormat format;
  std::string bytes;
};

std::vector<NamedFile> every_format(const TinyMesh& m) {
  return {{"binary stl", MeshFormat::stl, testing::binary_stl(m)},
          {"ascii stl", MeshFormat::stl, testing::ascii_stl(m)},
          {"obj", MeshFormat::obj, testing::obj(m)},
          {"ascii ply", MeshFormat::ply, testing::ascii_ply(m)},
          {"binary ply", MeshFormat::ply, testing::binary_ply(m)},
          {"off", MeshFormat::off, testing::off(m)},
          {"glb", MeshFormat::glb, testing::glb(m)}};
}

TEST(MeshFormatNames, ParseCaseInsensitivelyAndFromFileEndings) {
  EXPECT_EQ(parse_mesh_format("STL"), MeshFormat::stl);
  EXPECT_EQ(parse_mesh_format("Obj"), MeshFormat::obj);
  EXPECT_EQ(parse_mesh_format("gltf"), MeshFormat::glb);
  EXPECT_EQ(parse_mesh_format("3ds"), std::nullopt);
  EXPECT_EQ(mesh_format_from_filename("/tmp/a.b/bottle.PLY"), MeshFormat::ply);
  EXPECT_EQ(mesh_format_from_filename("bottle"), std::nullopt);
  EXPECT_EQ(mesh_format_from_filename("dir.stl/bottle"), std::nullopt);
  EXPECT_EQ(mesh_format_from_filename(".off"), std::nullopt);
  for (MeshFormat f :
       {MeshFormat::stl, MeshFormat::obj, MeshFormat::ply, MeshFormat::off, MeshFormat::glb})
    EXPECT_EQ(parse_mesh_format(to_string(f)), f);
}

TEST(LengthUnits, MetresPerUnit) {
  EXPECT_EQ(metres_per_unit(*parse_length_unit("m")), 1.0);
  EXPECT_EQ(metres_per_unit(*parse_length_unit("CM")), 0.01);
  EXPECT_EQ(metres_per_unit(*parse_length_unit("mm")), 0.001);
  EXPECT_EQ(metres_per_unit(*parse_length_unit("in")), 0.0254);
  EXPECT_EQ(parse_length_unit("ft"), std::nullopt);
  for (LengthUnit u : {LengthUnit::m, LengthUnit::cm, LengthUnit::mm, LengthUnit::in})
    EXPECT_EQ(parse_length_unit(to_string(u)), u);
}

TEST(MeshImport, EveryFormatOfABoxGivesTheSameWeldedMeshAndId) {
  const TinyMesh box = testing::tiny_box();
  std::string first_id;
  for (const NamedFile& file : every_format(box)) {
    SCOPED_TRACE(file.name);
    ImportStats stats;
    const ImportedMesh m = import_mesh(file.bytes, options_for(file.format), &stats);
    EXPECT_EQ(m.mesh.vertices.size(), 8u);  // STL's 36 corners welded to 8
    EXPECT_EQ(m.mesh.faces.size(), 12u);
    EXPECT_EQ(m.info.degenerate_faces_dropped, 0u);
    EXPECT_EQ(m.info.unit, "m");
    EXPECT_EQ(m.info.mesh_id.size(), 64u);
    EXPECT_EQ(m.info.bbox_min, Eigen::Vector3d(double{-0.01f}, double{0.02f}, double{0.003f}));
    EXPECT_EQ(m.info.bbox_max, Eigen::Vector3d(double{0.05f}, double{0.06f}, double{0.103f}));
    EXPECT_NEAR(volume(m.mesh), 0.06 * 0.04 * 0.1, 1e-9);  // outward faces kept
    EXPECT_TRUE(stats.worker_started);
    EXPECT_TRUE(stats.worker_peak_rss_exact);
    EXPECT_GT(stats.worker_peak_rss_bytes, 0u);
    if (first_id.empty()) first_id = m.info.mesh_id;
    EXPECT_EQ(m.info.mesh_id, first_id);
  }
}

// Blender 2.4x wrote its banner into the PLY header without the comment keyword;
// assimp skips such a line (assimp-testmodels' PLY/Wuson.ply), and obj_info, before the
// first element or after an element's properties, and so do the checks (a property
// after one they refuse: bad_input_test.cc).
TEST(MeshImport, PlyHeaderLinesWithoutAKeywordAreSkippedOutsideAPropertyList) {
  const TinyMesh box = testing::tiny_box();
  const std::string plain = testing::ascii_ply(box);
  const std::string comment = "comment tiny\n";
  std::string blender = plain;
  ASSERT_NE(blender.find(comment), std::string::npos);
  blender.replace(blender.find(comment), comment.size(),
                  "Created by Blender3D 247 - www.blender.org, source file: \n");
  std::string between = plain;
  const std::string last_vertex_property = "property float z\n";
  ASSERT_NE(between.find(last_vertex_property), std::string::npos);
  between.insert(between.find(last_vertex_property) + last_vertex_property.size(),
                 "obj_info scanned\nCreated by hand\n");
  const ImportedMesh a = import_mesh(plain, options_for(MeshFormat::ply));
  for (const std::string& file : {blender, between}) {
    const ImportedMesh b = import_mesh(file, options_for(MeshFormat::ply));
    EXPECT_EQ(b.mesh.faces.size(), 12u);
    EXPECT_EQ(b.info.mesh_id, a.info.mesh_id);
  }
}

TEST(MeshImport, ASphereInEveryFormatGivesTheSameId) {
  const TinyMesh sphere = testing::tiny_sphere(12, 16);
  std::string first_id;
  for (const NamedFile& file : every_format(sphere)) {
    SCOPED_TRACE(file.name);
    const ImportedMesh m = import_mesh(file.bytes, options_for(file.format));
    EXPECT_EQ(m.mesh.vertices.size(), sphere.vertices.size());
    EXPECT_EQ(m.mesh.faces.size(), sphere.faces.size());
    if (first_id.empty()) first_id = m.info.mesh_id;
    EXPECT_EQ(m.info.mesh_id, first_id);
  }
}

TEST(MeshImport, MillimetresScaleByOneThousandthAndChangeOnlyTheId) {
  const std::string bytes = testing::obj(testing::tiny_box());
  const ImportedMesh m = import_mesh(bytes, options_for(MeshFormat::obj, LengthUnit::m));
  const ImportedMesh mm = import_mesh(bytes, options_for(MeshFormat::obj, LengthUnit::mm));
  EXPECT_EQ(mm.info.unit, "mm");
  ASSERT_EQ(mm.mesh.vertices.size(), m.mesh.vertices.size());
  for (size_t i = 0; i < m.mesh.vertices.size(); ++i)
    EXPECT_EQ(mm.mesh.vertices[i], m.mesh.vertices[i] * 0.001);
  EXPECT_EQ(mm.mesh.faces, m.mesh.faces);
  EXPECT_EQ(mm.info.bbox_max, m.info.bbox_max * 0.001);
  EXPECT_NE(mm.info.mesh_id, m.info.mesh_id);
  const ImportedMesh in = import_mesh(bytes, options_for(MeshFormat::obj, LengthUnit::in));
  EXPECT_EQ(in.mesh.vertices[0], m.mesh.vertices[0] * 0.0254);
}

TEST(MeshImport, DegenerateFacesAreDroppedAndCounted) {
  // The box plus a face with a repeated corner, one whose corners are distinct
  // vertices at one position (welded, then repeated), and an exactly collinear one.
  std::string bytes = testing::obj(testing::tiny_box());
  bytes += "v -0.01 0.02 0.003\n";           // 9: same position as vertex 1
  bytes += "v 0 0 0\nv 0.5 0 0\nv 1 0 0\n";  // 10-12: on one line
  bytes += "f 1 1 2\nf 1 9 2\nf 10 11 12\n";
  const ImportedMesh m = import_mesh(bytes, options_for(MeshFormat::obj));
  EXPECT_EQ(m.info.degenerate_faces_dropped, 3u);
  EXPECT_EQ(m.mesh.faces.size(), 12u);
  EXPECT_EQ(m.mesh.vertices.size(), 8u);  // 10-12 were used only by a dropped face
  EXPECT_EQ(
      m.info.mesh_id,
      import_mesh(testing::obj(testing::tiny_box()), options_for(MeshFormat::obj)).info.mesh_id);
}

TEST(CanonicalMesh, VertexAndFaceOrderAndRotationDoNotChangeTheId) {
  const TinyMesh box = testing::tiny_box();
  std::vector<Eigen::Vector3d> v;
  for (const auto& p : box.vertices) v.emplace_back(p[0], p[1], p[2]);
  std::vector<Face> f;
  for (const auto& t : box.faces) f.push_back({t[0], t[1], t[2]});
  const ImportedMesh a = canonical_mesh(v, f, LengthUnit::m, {});

  // Reverse the vertices, rotate every face's corners, reverse the faces.
  std::vector<Eigen::Vector3d> v2(v.rbegin(), v.rend());
  std::vector<Face> f2;
  const int n = static_cast<int>(v.size());
  for (auto it = f.rbegin(); it != f.rend(); ++it)
    f2.push_back({n - 1 - (*it)[1], n - 1 - (*it)[2], n - 1 - (*it)[0]});
  const ImportedMesh b = canonical_mesh(v2, f2, LengthUnit::m, {});
  EXPECT_EQ(a.info.mesh_id, b.info.mesh_id);
  EXPECT_EQ(a.mesh.faces, b.mesh.faces);
  EXPECT_EQ(mesh_hash(a.mesh), a.info.mesh_id);
  // The canonical form: sorted vertices, each face starting at its smallest index.
  EXPECT_TRUE(std::is_sorted(a.mesh.faces.begin(), a.mesh.faces.end()));
  for (const Face& face : a.mesh.faces) EXPECT_LT(face[0], std::min(face[1], face[2]));
  for (size_t i = 1; i < a.mesh.vertices.size(); ++i)
    EXPECT_TRUE(std::lexicographical_compare(
        a.mesh.vertices[i - 1].data(), a.mesh.vertices[i - 1].data() + 3, a.mesh.vertices[i].data(),
        a.mesh.vertices[i].data() + 3));

  // A face flipped against its neighbours on the closed box is turned back
  // (mesh_canonical.h); on an open mesh (the box without its last face) it is other
  // geometry.
  std::vector<Face> flipped = f;
  std::swap(flipped[0][1], flipped[0][2]);
  const ImportedMesh turned = canonical_mesh(v, flipped, LengthUnit::m, {});
  EXPECT_EQ(turned.info.mesh_id, a.info.mesh_id);
  EXPECT_EQ(turned.info.faces_reoriented, 1u);
  f.pop_back();
  flipped.pop_back();
  EXPECT_NE(canonical_mesh(v, flipped, LengthUnit::m, {}).info.mesh_id,
            canonical_mesh(v, f, LengthUnit::m, {}).info.mesh_id);
}

TEST(CanonicalMesh, MinusZeroWeldsWithZero) {
  const std::vector<Eigen::Vector3d> v = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-0.0, 0, -0.0}};
  const ImportedMesh m = canonical_mesh(v, {{0, 1, 2}, {3, 2, 1}}, LengthUnit::m, {});
  EXPECT_EQ(m.mesh.vertices.size(), 3u);
  EXPECT_FALSE(std::signbit(m.mesh.vertices[0].x()));
}

TEST(CanonicalMesh, RefusesBrokenInputWithAClearMessage) {
  const std::vector<Eigen::Vector3d> v = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const auto kind_of = [](auto&& f) -> std::optional<InputErrorKind> {
    try {
      f();
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
      return e.kind();
    }
    return std::nullopt;
  };
  EXPECT_EQ(kind_of([&] {
              canonical_mesh(v, {{0, 1, 3}}, LengthUnit::m, {});
            }),
            InputErrorKind::malformed);
  EXPECT_EQ(kind_of([&] {
              canonical_mesh(v, {{0, -1, 2}}, LengthUnit::m, {});
            }),
            InputErrorKind::malformed);
  EXPECT_EQ(kind_of([&] { canonical_mesh(v, {}, LengthUnit::m, {}); }), InputErrorKind::malformed);
  EXPECT_EQ(kind_of([&] {
              canonical_mesh(v, {{0, 0, 1}}, LengthUnit::m, {});
            }),
            InputErrorKind::malformed);  // nothing left
  auto nan = v;
  nan[1].y() = std::nan("");
  EXPECT_EQ(kind_of([&] {
              canonical_mesh(nan, {{0, 1, 2}}, LengthUnit::m, {});
            }),
            InputErrorKind::malformed);
  auto inf = v;
  inf[2].z() = -HUGE_VAL;
  EXPECT_EQ(kind_of([&] {
              canonical_mesh(inf, {{0, 1, 2}}, LengthUnit::in, {});
            }),
            InputErrorKind::malformed);
  ImportLimits small;
  small.max_faces = 1;
  EXPECT_EQ(kind_of([&] {
              canonical_mesh(v, {{0, 1, 2}, {0, 2, 1}}, LengthUnit::m, small);
            }),
            InputErrorKind::too_large);
  small = {};
  small.max_vertices = 2;
  EXPECT_EQ(kind_of([&] {
              canonical_mesh(v, {{0, 1, 2}}, LengthUnit::m, small);
            }),
            InputErrorKind::too_large);
}

TEST(MeshImport, ObjMaterialLibrariesAreNeverOpened) {
  // /dev/zero would never end; ../../etc/passwd and the absolute path exist on every
  // Linux machine. The importer must read none of them and still import the geometry.
  for (const char* lib : {"/dev/zero", "../../etc/passwd", "/etc/passwd", "/proc/self/environ"}) {
    SCOPED_TRACE(lib);
    const std::string bytes =
        testing::obj(testing::tiny_box(), std::string("mtllib ") + lib + "\nusemtl stolen\n");
    // Reading /dev/zero would end at the worker's limit, in an InputError, not 12 faces.
    const ImportedMesh m = import_mesh(bytes, options_for(MeshFormat::obj));
    EXPECT_EQ(m.mesh.faces.size(), 12u);
  }
}

TEST(MeshImport, GlbExternalBuffersAreNeverOpened) {
  for (const char* uri : {"/etc/passwd", "../../etc/passwd", "/dev/zero", "file:///etc/hostname"}) {
    SCOPED_TRACE(uri);
    EXPECT_THROW(
        import_mesh(testing::glb(testing::tiny_box(), {}, uri), options_for(MeshFormat::glb)),
        InputError);
  }
}

TEST(MeshImport, GlbNodeTransformsArePlacedAndMirrorsKeepFacesOutward) {
  const TinyMesh box = testing::tiny_box();
  // Column-major: translation (1, 2, 3).
  const ImportedMesh moved =
      import_mesh(testing::glb(box, {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 1, 2, 3, 1}),
                  options_for(MeshFormat::glb));
  EXPECT_NEAR(moved.info.bbox_min.x(), 1 - 0.01, 1e-6);
  EXPECT_NEAR(moved.info.bbox_min.y(), 2 + 0.02, 1e-6);
  EXPECT_NEAR(moved.info.bbox_max.z(), 3 + 0.103, 1e-6);
  // A mirror in x turns the winding; the importer turns it back.
  const ImportedMesh mirrored =
      import_mesh(testing::glb(box, {-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}),
                  options_for(MeshFormat::glb));
  EXPECT_NEAR(mirrored.info.bbox_max.x(), 0.01, 1e-7);
  EXPECT_NEAR(volume(mirrored.mesh), 0.06 * 0.04 * 0.1, 1e-9);
}

TEST(MeshImport, LimitsAreEnforcedAsTooLarge) {
  const std::string bytes = testing::binary_stl(testing::tiny_sphere(12, 16));
  ImportOptions o = options_for(MeshFormat::stl);
  o.limits.max_faces = 100;
  try {
    import_mesh(bytes, o);
    FAIL() << "imported over the face limit";
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), InputErrorKind::too_large);
  }
  o = options_for(MeshFormat::stl);
  o.limits.max_input_bytes = 1000;
  EXPECT_THROW(import_mesh(bytes, o), InputError);
  o = options_for(MeshFormat::stl);
  o.limits.max_vertices = 100;
  try {
    import_mesh(bytes, o);
    FAIL() << "imported over the vertex limit";
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), InputErrorKind::too_large);
  }
}

// ---- The worker machinery, with stand-in workers that misbehave on purpose. ----

TEST(ImportWorker, AHangingWorkerIsKilledAtTheWallClockLimitAndReaped) {
  ImportOptions o = options_for(MeshFormat::stl);
  // It never ends by itself: a limit that is not enforced hangs this test (ctest's timeout).
  o.worker_path = testing::shell_script("hang.sh", "exec /bin/sleep infinity");
  o.limits.worker_seconds = 0.5;
  try {
    import_mesh(testing::binary_stl(testing::tiny_box()), o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), InputErrorKind::too_large);
    EXPECT_NE(std::string(e.what()).find("took longer than 0.5 s"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(testing::has_children());
}

TEST(ImportWorker, ACrashIsReportedWithItsSignal) {
  ImportOptions o = options_for(MeshFormat::obj);
  o.worker_path = testing::shell_script("crash.sh", "kill -SEGV $$");
  try {
    import_mesh(testing::obj(testing::tiny_box()), o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), InputErrorKind::malformed);
    EXPECT_NE(std::string(e.what()).find("crashed on this OBJ file (signal 11, SIGSEGV)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(testing::has_children());
}

TEST(ImportWorker, AWorkerThatExitsWithoutReadingCostsNoSigpipe) {
  // 64 MB does not fit in a socket buffer: the writes fail once the worker is gone.
  // Were SIGPIPE raised, this test process would die here.
  ImportOptions o = options_for(MeshFormat::stl);
  o.worker_path = testing::shell_script("quit.sh", "exit 0");
  const std::string bytes = testing::binary_stl(testing::tiny_box()) + std::string(64 << 20, 'x');
  o.prechecks = false;
  EXPECT_THROW(import_mesh(bytes, o), std::runtime_error);
  EXPECT_FALSE(testing::has_children());
}

TEST(ImportWorker, AGarbageReplyIsRefused) {
  ImportOptions o = options_for(MeshFormat::stl);
  o.worker_path = testing::shell_script("garbage.sh",
                                        "/bin/cat > /dev/null; /usr/bin/head -c 1000 /dev/urandom");
  try {
    import_mesh(testing::binary_stl(testing::tiny_box()), o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("inconsistent"), std::string::npos) << e.what();
  }
}

TEST(ImportWorker, AMissingWorkerIsAServerErrorNotTheClients) {
  ImportOptions o = options_for(MeshFormat::stl);
  o.worker_path = "/nonexistent/quadgrasp-import";
  testing::expect_missing_worker_error(o);
}

TEST(ImportWorker, TheMemoryLimitTurnsIntoTooLarge) {
  if (kSanitizerBuild) GTEST_SKIP() << "no address-space limit under a sanitizer (sanitizers.h)";
  // 200k triangles: assimp's scene alone is ~30 MB, over a 48 MiB address space once
  // the libraries are mapped.
  ImportOptions o = options_for(MeshFormat::stl);
  o.limits.worker_memory_bytes = size_t{48} << 20;
  const std::string bytes = testing::binary_stl(testing::tiny_sphere(400, 250));
  try {
    import_mesh(bytes, o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), InputErrorKind::too_large);
    EXPECT_NE(std::string(e.what()).find("48 MiB"), std::string::npos) << e.what();
  }
}

TEST(ImportWorker, ConcurrentImportsAgreeAndLeakNothing) {
  const std::string stl = testing::binary_stl(testing::tiny_sphere(12, 16));
  const std::string obj = testing::obj(testing::tiny_sphere(12, 16));
  const std::string id = import_mesh(stl, options_for(MeshFormat::stl)).info.mesh_id;
  const size_t fds_before = testing::open_descriptors();
  std::atomic<int> agreed{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 6; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < 5; ++i) {
        const bool use_obj = (t + i) % 2;
        const ImportedMesh m = import_mesh(
            use_obj ? obj : stl, options_for(use_obj ? MeshFormat::obj : MeshFormat::stl));
        if (m.info.mesh_id == id) ++agreed;
      }
    });
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(agreed, 30);
  EXPECT_EQ(testing::open_descriptors(), fds_before);
  EXPECT_FALSE(testing::has_children());
}

// ---- ../shared/meshes, when it is there. ----

// The shared .stl and .ply hold float32 coordinates and get one id. The shared .obj
// files were printed from the generator's doubles with 9 digits, not from those floats:
// for about 1 % of the coordinates the 9-digit decimal lies on the other side of a float
// midpoint and names the neighbouring float (checked by hand: sphere.obj line 1116
// "-0.0328493137" is nearer 0xbd068d01 than the STL's 0xbd068d00). That is other
// geometry at the last bit, so its id differs; what must hold is the same counts and
// the same positions to one float step.
TEST(SharedMeshes, AnalyticMeshesAgreeAcrossFormatsAndMatchTheTruth) {
  const auto shared = testing::shared_dir();
  if (!shared) GTEST_SKIP() << "no ../shared/meshes";
  const std::string dir = *shared + "/meshes/analytic/";
  const nlohmann::json truth = nlohmann::json::parse(testing::read_file(dir + "truth.json"));
  ASSERT_FALSE(truth.empty());
  for (const auto& [name, t] : truth.items()) {
    SCOPED_TRACE(name);
    std::map<std::string, ImportedMesh> by_format;
    for (const char* ext : {"stl", "ply", "obj"}) {
      SCOPED_TRACE(ext);
      const std::string path = dir + name + "." + ext;
      const ImportedMesh m =
          import_mesh(testing::read_file(path), options_for(*mesh_format_from_filename(path)));
      EXPECT_EQ(m.mesh.faces.size(), t.at("faces").get<size_t>());
      EXPECT_EQ(m.mesh.vertices.size(), t.at("vertices").get<size_t>());
      EXPECT_EQ(m.info.degenerate_faces_dropped, 0u);
      EXPECT_GT(volume(m.mesh), 0);
      by_format[ext] = m;
    }
    const ImportedMesh& stl = by_format["stl"];
    const ImportedMesh& obj = by_format["obj"];
    EXPECT_EQ(by_format["ply"].info.mesh_id, stl.info.mesh_id);
    ASSERT_EQ(obj.mesh.vertices.size(), stl.mesh.vertices.size());
    size_t same = 0;
    for (size_t i = 0; i < stl.mesh.vertices.size(); ++i) {
      const Eigen::Vector3d& a = stl.mesh.vertices[i];
      const Eigen::Vector3d& b = obj.mesh.vertices[i];
      same += a == b;
      for (int k = 0; k < 3; ++k) {
        const float f = static_cast<float>(std::abs(a[k]));
        EXPECT_LE(std::abs(a[k] - b[k]), std::nextafter(f, 1.0f) - f) << "vertex " << i;
      }
    }
    EXPECT_GT(same, stl.mesh.vertices.size() * 9 / 10);
  }
}

TEST(SharedMeshes, EveryRealMeshImports) {
  const auto shared = testing::shared_dir();
  if (!shared) GTEST_SKIP() << "no ../shared/meshes";
  size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(*shared + "/meshes/real")) {
    const std::string path = entry.path().string();
    const auto format = mesh_format_from_filename(path);
    if (!format) continue;
    SCOPED_TRACE(path);
    ++files;
    const ImportedMesh m = import_mesh(testing::read_file(path), options_for(*format));
    EXPECT_GT(m.mesh.faces.size(), 100u);
    EXPECT_LE(m.mesh.vertices.size(), m.mesh.faces.size());  // welded: closed-ish surfaces
  }
  EXPECT_GE(files, 18u);
}

TEST(SharedMeshes, PetBottleStlImportTime) {
  const auto shared = testing::shared_dir();
  if (!shared) GTEST_SKIP() << "no ../shared/meshes";
  const std::string bytes = testing::read_file(*shared + "/meshes/analytic/pet_bottle.stl");
  import_mesh(bytes, options_for(MeshFormat::stl));  // warm the page cache
  constexpr int kRuns = 10;
  double total = 0, worker = 0, canonical = 0, precheck = 0;
  size_t rss = 0;
  for (int i = 0; i < kRuns; ++i) {
    ImportStats st;
    const auto t = std::chrono::steady_clock::now();
    const ImportedMesh m = import_mesh(bytes, options_for(MeshFormat::stl), &st);
    total += seconds_since(t);
    worker += st.worker_seconds;
    canonical += st.canonical_seconds;
    precheck += st.precheck_seconds;
    rss = std::max(rss, st.worker_peak_rss_bytes);
    EXPECT_EQ(m.mesh.faces.size(), 18864u);
  }
  std::printf(
      "pet_bottle.stl (18864 faces): import %.1f ms (precheck %.2f, worker spawn+parse "
      "%.1f, canonical %.1f), worker peak RSS %.1f MiB\n",
      1e3 * total / kRuns, 1e3 * precheck / kRuns, 1e3 * worker / kRuns, 1e3 * canonical / kRuns,
      rss / 1048576.0);
  EXPECT_LT(total / kRuns, 1.0);
}

}  // namespace
}  // namespace quadgrasp
