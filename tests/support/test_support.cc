#include "tests/support/test_support.h"

#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

namespace tessera::testing {

TempDir::TempDir() {
  std::random_device rd;
  const auto base = std::filesystem::temp_directory_path();
  for (int attempt = 0; attempt < 100; ++attempt) {
    auto candidate = base / ("tessera-test-" + std::to_string(rd()));
    if (std::filesystem::create_directory(candidate)) {
      path_ = candidate;
      return;
    }
  }
  throw std::runtime_error("cannot create a temporary folder");
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::filesystem::path RealDataPath(const std::string& relative) {
  std::filesystem::path shared = TESSERA_SHARED_DIR;
  if (const char* env = std::getenv("TESSERA_SHARED")) shared = env;
  const auto path = shared / "realdata" / relative;
  if (shared.empty() || !std::filesystem::exists(path)) return {};
  return path;
}

std::filesystem::path SourcePath(const std::string& relative) {
  return std::filesystem::path(TESSERA_SOURCE_DIR) / relative;
}

std::filesystem::path TesseraBinDir() {
  if (const char* env = std::getenv("TESSERA_BIN")) return env;
  return TESSERA_BIN_DIR;
}

std::string ReadFileBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

void WriteFileBytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace tessera::testing
