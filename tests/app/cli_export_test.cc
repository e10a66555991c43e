// `tessera export` and `tessera dataset info` as a user runs them, checked by an outside reader
// (Debian's python3-h5py) and for bad input: nothing changes but one line on stderr.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "tests/app/cli_runner.h"
#include "tests/support/test_support.h"

namespace tessera::testing {
namespace {

namespace fs = std::filesystem;

const fs::path kTiny = TESSERA_TINY_PROJECT_DIR;

class CliExport : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kTiny / "complete")) GTEST_FAIL() << "the tiny_project fixture did not run";
    fs::copy_file(kTiny / "project.db", project_);
    before_ = ReadFileBytes(project_);
  }
  void TearDown() override { EXPECT_EQ(ReadFileBytes(project_), before_) << "project changed"; }
  // `command` first: --project belongs to the subcommand.
  CliRun Run(const std::string& command, const std::string& args) {
    return RunTessera(command + " --project '" + project_.string() + "' " + args);
  }

  TempDir dir_;
  fs::path project_ = dir_ / "project.db";
  std::string before_;
};

TEST_F(CliExport, AnOutsideReaderFindsTheProjectInTheFile) {
  const fs::path out = dir_ / "tiny.h5";
  const CliRun run = Run("export", "--json '" + out.string() + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto result = nlohmann::json::parse(run.out);
  EXPECT_GT(result["samples"].get<int>(), 100);
  const std::string check = "/usr/bin/python3 '" +
                            SourcePath("tests/app/check_dataset.py").string() + "' '" +
                            out.string() + "' '" + project_.string() + "' " +
                            std::to_string(result["skipped"]["empty"].get<int>());
  EXPECT_EQ(std::system(check.c_str()), 0) << check;
  EXPECT_EQ(std::system(("h5dump -H '" + out.string() + "' > /dev/null").c_str()), 0);
}

TEST_F(CliExport, DatasetInfoCountsWhatWasExported) {
  const fs::path out = dir_ / "tiny.h5";
  ASSERT_EQ(Run("export", "-q --sequence-kind srl_1 '" + out.string() + "'").status, 0);
  const CliRun info = RunTessera("dataset info --json '" + out.string() + "'");
  ASSERT_EQ(info.status, 0) << info.err;
  const auto summary = nlohmann::json::parse(info.out);
  const int samples = summary["samples"];
  EXPECT_GT(samples, 10);
  EXPECT_EQ(summary["sequences"]["srl_1 / 1"]["samples"], samples);
  for (const auto& attribute : summary["attributes"]) {
    const auto& s = attribute["samples"];
    EXPECT_EQ(
        s["yes"].get<int>() + s["no"].get<int>() + s["too_few"].get<int>() + s["tie"].get<int>(),
        samples);
  }
  const CliRun text = RunTessera("dataset info '" + out.string() + "'");
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("long_hair"), std::string::npos);
  EXPECT_NE(text.out.find("srl_1 / 1"), std::string::npos);
}

// A list option takes one value per use (or commas), so it never swallows OUT.
TEST_F(CliExport, ListOptionsLeaveTheOutputNameAlone) {
  const fs::path a = dir_ / "a.h5", b = dir_ / "b.h5";
  ASSERT_EQ(
      Run("export", "-q --sequence-kind srl_1 --sequence-kind home '" + a.string() + "'").status,
      0);
  ASSERT_EQ(Run("export", "-q --sequence-kind srl_1,home '" + b.string() + "'").status, 0);
  const auto info =
      nlohmann::json::parse(RunTessera("dataset info --json '" + a.string() + "'").out);
  EXPECT_EQ(info["sequences"].size(), 2u);
  EXPECT_EQ(ReadFileBytes(a), ReadFileBytes(b));
}

TEST_F(CliExport, BadInputIsOneLineAndChangesNothing) {
  ExpectInputError(Run("export", "'" + (dir_ / "missing" / "x.h5").string() + "'"), "missing");
  ExpectInputError(Run("export", "--attribute nope '" + (dir_ / "x.h5").string() + "'"), "nope");
  ExpectInputError(Run("export", "--frame-step home=x '" + (dir_ / "x.h5").string() + "'"),
                   "--frame-step");
  ExpectInputError(Run("export", "--source robot '" + (dir_ / "x.h5").string() + "'"), "robot");
  ExpectInputError(Run("export", "--recording 999 '" + (dir_ / "x.h5").string() + "'"), "999");
  EXPECT_FALSE(fs::exists(dir_ / "x.h5"));

  const fs::path existing = dir_ / "old.h5";
  WriteFileBytes(existing, "an older dataset");
  ExpectInputError(Run("export", "'" + existing.string() + "'"), "--force");
  EXPECT_EQ(ReadFileBytes(existing), "an older dataset");

  ExpectInputError(RunTessera("dataset info '" + existing.string() + "'"), existing.string());
  ExpectInputError(RunTessera("dataset info '" + (dir_ / "none.h5").string() + "'"), "none.h5");
}

// A full disk, simulated by a small tmpfs: needs root (CI runs as root) and is skipped otherwise.
TEST_F(CliExport, AFullDiskKeepsTheOldDatasetAndLeavesNoPartialFile) {
  const fs::path disk = dir_ / "small_disk";
  fs::create_directory(disk);
  if (geteuid() != 0 || mount("tmpfs", disk.c_str(), "tmpfs", 0, "size=1m") != 0)
    GTEST_SKIP() << "mounting a tmpfs needs root";
  const fs::path existing = disk / "tiny.h5";
  WriteFileBytes(existing, "an older dataset");
  const CliRun run = Run("export", "--force '" + existing.string() + "'");
  ExpectInputError(run, existing.parent_path().string());
  EXPECT_NE(run.err.find("No space left"), std::string::npos) << run.err;
  EXPECT_EQ(ReadFileBytes(existing), "an older dataset");
  EXPECT_EQ(std::distance(fs::directory_iterator(disk), fs::directory_iterator()), 1);
  EXPECT_EQ(umount(disk.c_str()), 0);
}

}  // namespace
}  // namespace tessera::testing
