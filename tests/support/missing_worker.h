// What a request meets when the import worker cannot be started: a server-side error
// (std::runtime_error naming the worker's path), never InputError, which would blame
// the client. For tests that point ImportOptions::worker_path nowhere.
#pragma once

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "core/common/errors.h"
#include "core/import/mesh_import.h"
#include "tests/support/tiny_mesh_files.h"

namespace quadgrasp::testing {

inline void expect_missing_worker_error(const ImportOptions& o) {
  try {
    import_mesh(binary_stl(tiny_box()), o);
    FAIL() << "imported without a worker";
  } catch (const InputError&) {
    FAIL() << "a missing worker is not the client's fault";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(o.worker_path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("QUADGRASP_IMPORT_WORKER"), std::string::npos) << e.what();
  }
}

}  // namespace quadgrasp::testing
