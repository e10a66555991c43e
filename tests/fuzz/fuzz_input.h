#pragma once

// What every fuzz target shares (docs/RELIABILITY.md, Fuzzing): the readers take paths, so the
// input is written to a file on the way, and a reader may refuse it only with InputError, the
// one-line error of docs/design.md (Errors). Any other exception escapes to libFuzzer, which
// reports it as a crash, as it does a sanitizer's finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/util/error.h"

namespace tessera::fuzz {

// A folder of this process's own under /dev/shm (memory, not disk) where there is one, removed
// at exit.
inline const std::filesystem::path& WorkDir() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path shm = "/dev/shm";
    const auto d =
        (std::filesystem::is_directory(shm) ? shm : std::filesystem::temp_directory_path()) /
        ("tessera-fuzz-" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    std::atexit([] { std::filesystem::remove_all(WorkDir()); });
    return d;
  }();
  return dir;
}

inline std::filesystem::path WriteInput(const std::string& name, const uint8_t* data, size_t size) {
  const std::filesystem::path path = WorkDir() / name;
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

// Runs `read`, accepting a refusal by InputError only.
template <typename Read>
void Refusable(Read&& read) {
  try {
    read();
  } catch (const InputError&) {
  }
}

}  // namespace tessera::fuzz
