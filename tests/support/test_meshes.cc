#include "tests/support/test_meshes.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace quadgrasp::testing {

std::optional<std::string> shared_dir() {
  const char* env = std::getenv("QUADGRASP_SHARED_DIR");
  std::filesystem::path dir = env ? env : QUADGRASP_SHARED_DIR;
  if (std::filesystem::is_directory(dir / "meshes")) return dir.string();
  return std::nullopt;
}

std::string bin_dir() {
  return QUADGRASP_BIN_DIR;
}
std::string source_dir() {
  return QUADGRASP_SOURCE_DIR;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

std::string write_temp_file(const std::string& name, const std::string& bytes) {
  auto dir =
      std::filesystem::temp_directory_path() / ("quadgrasp-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto path = dir / name;
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path.string());
  return path.string();
}

}  // namespace quadgrasp::testing
