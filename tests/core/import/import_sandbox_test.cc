// The import worker's seccomp sandbox (server/import_worker/sandbox.h), through the real
// client and the real quadgrasp-import: a forbidden call (a file, a socket, a program)
// kills the worker at once and the import fails with an error that names the sandbox,
// never a hang; files that ask assimp to read other files import as if they did not.
#include <gtest/gtest.h>

#include <chrono>

#include "core/common/errors.h"
#include "core/common/sanitizers.h"
#include "core/import/mesh_import.h"
#include "tests/support/child_processes.h"
#include "tests/support/test_meshes.h"
#include "tests/support/tiny_mesh_files.h"

namespace quadgrasp {
namespace {

ImportOptions sandbox_options(MeshFormat format) {
  ImportOptions o;
  o.format = format;
  return o;
}

class ImportSandbox : public ::testing::TestWithParam<const char*> {};

TEST_P(ImportSandbox, AForbiddenCallKillsTheWorkerAndTheImportSaysSo) {
  if (kSanitizerBuild) GTEST_SKIP() << "no seccomp filter under a sanitizer (sanitizers.h)";
  ImportOptions o = sandbox_options(MeshFormat::stl);
  // The real worker, told to make the call once inside its sandbox (as a hostile parse
  // would): it must die of it before it reads the request.
  o.worker_path = testing::shell_script(
      std::string("forbidden_") + GetParam() + ".sh",
      "exec '" + testing::bin_dir() + "/quadgrasp-import' \"$@\" --sandbox-test=" + GetParam());
  o.limits.worker_seconds = 5;
  const auto start = std::chrono::steady_clock::now();
  try {
    import_mesh(testing::binary_stl(testing::tiny_box()), o);
    FAIL() << "the worker survived a forbidden " << GetParam();
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), InputErrorKind::malformed);  // a 422
    EXPECT_NE(std::string(e.what()).find("stopped by its sandbox"), std::string::npos) << e.what();
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2.0);
  EXPECT_FALSE(testing::has_children());
}

INSTANTIATE_TEST_SUITE_P(Calls, ImportSandbox, ::testing::Values("open", "socket", "exec"));

TEST(ImportSandboxFiles, AnObjThatNamesOtherFilesImportsItsOwnTrianglesOnly) {
  // mtllib and a material library elsewhere: assimp is served only the request's bytes,
  // so it reads no other file (and, in the sandbox, could not).
  const std::string text = testing::obj(
      testing::tiny_box(), "mtllib /etc/passwd\nmtllib ../../../../proc/self/environ\nusemtl x\n");
  const ImportedMesh m = import_mesh(text, sandbox_options(MeshFormat::obj));
  EXPECT_EQ(m.mesh.faces.size(), testing::tiny_box().faces.size());
}

TEST(ImportSandboxFiles, AGlbWhoseBufferIsAnotherFileIsRefusedByName) {
  try {
    import_mesh(testing::glb(testing::tiny_box(), {}, "/etc/passwd"),
                sandbox_options(MeshFormat::glb));
    FAIL() << "imported a GLB whose buffer is /etc/passwd";
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), InputErrorKind::malformed);
    EXPECT_EQ(std::string(e.what()).find("sandbox"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(testing::has_children());
}

}  // namespace
}  // namespace quadgrasp
