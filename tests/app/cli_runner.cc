#include "tests/app/cli_runner.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

#include "tests/support/test_support.h"

namespace tessera::testing {

CliRun RunTessera(const std::string& args, const std::filesystem::path& cwd) {
  const std::string bin = TesseraBinDir().string();
  TempDir io;
  std::string command;
  if (!cwd.empty()) command = "cd '" + cwd.string() + "' && ";
  command += "'" + bin + "/tessera' " + args + " > '" + (io / "out").string() + "' 2> '" +
             (io / "err").string() + "' < /dev/null";
  const int raw = std::system(command.c_str());
  CliRun run;
  run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  run.out = ReadFileBytes(io / "out");
  run.err = ReadFileBytes(io / "err");
  return run;
}

int Lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

void ExpectInputError(const CliRun& run, const std::string& what) {
  EXPECT_EQ(run.status, 2) << run.err;
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_EQ(run.err.rfind("tessera: error: ", 0), 0u) << run.err;
  EXPECT_NE(run.err.find(what), std::string::npos) << run.err;
}

}  // namespace tessera::testing
