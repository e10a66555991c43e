#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "core/util/error.h"

namespace tessera::testing {

// A fresh empty folder under the system temp dir, removed when the object goes away.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// ../shared/realdata/<relative>, or an empty path when the folder is absent (tests then skip).
std::filesystem::path RealDataPath(const std::string& relative);

// A file of the source tree, e.g. SourcePath("sample_data/tiny.json").
std::filesystem::path SourcePath(const std::string& relative);

// The folder holding the `tessera` binary of this build ($TESSERA_BIN overrides).
std::filesystem::path TesseraBinDir();

// Reads a whole file as bytes (for byte-for-byte comparisons).
std::string ReadFileBytes(const std::filesystem::path& path);
void WriteFileBytes(const std::filesystem::path& path, const std::string& bytes);

// Expects f() to throw an InputError whose `where: what` starts with the file (`file:N: what`
// when it is about one line, as every reader's error is) and holds `part`.
template <typename F>
void ExpectErrorNamingFile(F&& f, const std::filesystem::path& file, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string message = e.where() + ": " + e.what();
    EXPECT_EQ(message.rfind(file.string(), 0), 0u) << message;
    EXPECT_NE(message.find(part), std::string::npos) << message;
  }
}

}  // namespace tessera::testing

// Skips the test with a message when the real data file is not there.
#define TESSERA_REQUIRE_REALDATA(var, relative)                                 \
  const std::filesystem::path var = ::tessera::testing::RealDataPath(relative); \
  if (var.empty()) GTEST_SKIP() << "../shared/realdata/" << (relative) << " is absent"
