#pragma once

#include <filesystem>
#include <string>

namespace tessera::testing {

struct CliRun {
  int status = -1;
  std::string out;
  std::string err;
};

// Runs the real `tessera` binary (from $TESSERA_BIN) with `args` (shell words) in `cwd`.
CliRun RunTessera(const std::string& args, const std::filesystem::path& cwd = {});

int Lines(const std::string& text);

// A bad-input failure: status 2, exactly one line on stderr of our form, naming `what`.
void ExpectInputError(const CliRun& run, const std::string& what);

}  // namespace tessera::testing
