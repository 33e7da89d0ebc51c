// Helpers shared by the tests and benchmarks: where things are, temporary files.
#pragma once

#include <optional>
#include <string>

namespace quadgrasp::testing {

// ../shared beside the checkout, if it is there. Tests that need it GTEST_SKIP()
// when this is empty: the project's own tests must pass without it.
std::optional<std::string> shared_dir();
// The build's bin/ folder (quadgrasp, quadgrasp-import).
std::string bin_dir();
std::string source_dir();

std::string read_file(const std::string& path);
// Writes bytes to a fresh file under the test's temporary folder; returns its path.
std::string write_temp_file(const std::string& name, const std::string& bytes);

}  // namespace quadgrasp::testing
