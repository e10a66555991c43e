// End-to-end tests of the `tessera` binary: what a user types, what they see, and that bad input
// leaves the project byte for byte as it was.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "io/fixtures/fixture_recordings.h"
#include "tests/app/cli_runner.h"
#include "tests/support/test_support.h"

namespace tessera::testing {
namespace {

namespace fs = std::filesystem;

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    project_ = dir_ / "lab.db";
    ASSERT_EQ(RunTessera("init '" + project_.string() + "'").status, 0);
  }
  CliRun Run(const std::string& args) {
    return RunTessera("--project '" + project_.string() + "' " + args);
  }
  CliRun Tessera(const std::string& command, const std::string& args) {
    return RunTessera(command + " --project '" + project_.string() + "' " + args);
  }
  nlohmann::json InfoJson() {
    const CliRun run = Tessera("info", "--json");
    EXPECT_EQ(run.status, 0) << run.err;
    return nlohmann::json::parse(run.out);
  }
  // Runs a command that must fail on bad input and checks the project did not change.
  CliRun ExpectUnchanged(const std::string& command, const std::string& args) {
    const std::string before = ReadFileBytes(project_);
    CliRun run = Tessera(command, args);
    EXPECT_EQ(ReadFileBytes(project_), before) << "the project file changed";
    EXPECT_FALSE(fs::exists(project_.string() + "-wal") &&
                 fs::file_size(project_.string() + "-wal") > 0)
        << "a write is pending in the WAL";
    return run;
  }

  TempDir dir_;
  fs::path project_;
};

TEST(CliBasics, VersionNamesVersionAndCommit) {
  const CliRun run = RunTessera("--version");
  EXPECT_EQ(run.status, 0);
  EXPECT_NE(run.out.find("tessera 0."), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("commit "), std::string::npos) << run.out;
}

TEST(CliBasics, HelpListsEveryCommandWithAnExample) {
  const CliRun run = RunTessera("help");
  EXPECT_EQ(run.status, 0);
  for (const char* name : {"init", "import", "info", "frames", "render-frame", "relink", "help"}) {
    EXPECT_NE(run.out.find(std::string("  ") + name + " "), std::string::npos) << name;
    EXPECT_NE(run.out.find(std::string("e.g. tessera ") + name), std::string::npos) << name;
  }
}

TEST(CliBasics, UnknownCommandAndOptionAreOneLineErrors) {
  ExpectInputError(RunTessera("frobnicate"), "frobnicate");
  ExpectInputError(RunTessera("info --bogus"), "--bogus");
}

TEST(CliBasics, MissingProjectIsNamed) {
  TempDir dir;
  ExpectInputError(RunTessera("info --project '" + (dir / "none.db").string() + "'"), "none.db");
  EXPECT_FALSE(fs::exists(dir / "none.db"));
}

TEST(CliBasics, DefaultProjectComesFromTheEnvironment) {
  TempDir dir;
  ASSERT_EQ(RunTessera("init env.db", dir.path()).status, 0);
  const CliRun run = RunTessera("info --json", dir.path());  // ./tessera.db is absent
  EXPECT_EQ(run.status, 2);
  setenv("TESSERA_PROJECT", (dir / "env.db").c_str(), 1);
  const CliRun env = RunTessera("info --json", dir.path());
  unsetenv("TESSERA_PROJECT");
  EXPECT_EQ(env.status, 0) << env.err;
}

TEST_F(CliTest, InitRefusesAnExistingFile) {
  const std::string before = ReadFileBytes(project_);
  ExpectInputError(RunTessera("init '" + project_.string() + "'"), project_.string());
  EXPECT_EQ(ReadFileBytes(project_), before);
}

TEST_F(CliTest, ImportsFixturesAndReimportIsANoOp) {
  WriteTumFixture(dir_ / "tum", 4);
  WriteTesseraFixture(dir_ / "tess", 3);
  const CliRun first =
      Tessera("import", "'" + (dir_ / "tum").string() + "' '" + (dir_ / "tess").string() + "'");
  ASSERT_EQ(first.status, 0) << first.err;
  nlohmann::json info = InfoJson();
  EXPECT_EQ(info["counts"]["recordings"], 2);
  EXPECT_EQ(info["counts"]["frames"], 7);
  EXPECT_EQ(info["recordings"][0]["format"], "tum");
  EXPECT_EQ(info["recordings"][0]["extrinsics_source"], "floor_fit");
  EXPECT_EQ(info["recordings"][1]["extrinsics_source"], "recording");

  const std::string before = ReadFileBytes(project_);
  const CliRun again = Tessera("import", "'" + (dir_ / "tum").string() + "'");
  EXPECT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.out.find("already imported as recording 1"), std::string::npos) << again.out;
  EXPECT_EQ(ReadFileBytes(project_), before);
}

// --intrinsics overrides the recording's calibration; the text is parsed to its end (it had
// refused every value: `std::ws` on a stream at its end fails it).
TEST_F(CliTest, IntrinsicsAreTakenAndABadOneIsOneLine) {
  WriteTumFixture(dir_ / "tum", 2);
  ExpectInputError(
      ExpectUnchanged("import", "--intrinsics 640,480 '" + (dir_ / "tum").string() + "'"),
      "--intrinsics: expected W,H,FX,FY,CX,CY");
  const CliRun run = Tessera(
      "import", "--intrinsics 640,480,500,501,320.5,240.5 '" + (dir_ / "tum").string() + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(project_.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* fx = nullptr;
  sqlite3_prepare_v2(db, "SELECT fx FROM recordings", -1, &fx, nullptr);
  ASSERT_EQ(sqlite3_step(fx), SQLITE_ROW);
  EXPECT_DOUBLE_EQ(sqlite3_column_double(fx, 0), 500.0);  // the given one, not freiburg's 517.3
  sqlite3_finalize(fx);
  sqlite3_close(db);
}

TEST_F(CliTest, ImportJsonReportsEachRecording) {
  WriteTumFixture(dir_ / "tum", 2);
  const CliRun run = Tessera("import", "--json '" + (dir_ / "tum").string() + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  ASSERT_EQ(j["recordings"].size(), 1u);
  EXPECT_EQ(j["recordings"][0]["frames"], 2);
  EXPECT_EQ(j["recordings"][0]["already_imported"], false);
}

TEST_F(CliTest, MissingPathLeavesProjectUnchanged) {
  ExpectInputError(ExpectUnchanged("import", "'" + (dir_ / "nowhere").string() + "'"), "nowhere");
}

TEST_F(CliTest, EmptyFolderIsRefused) {
  fs::create_directories(dir_ / "empty");
  ExpectInputError(ExpectUnchanged("import", "'" + (dir_ / "empty").string() + "'"), "empty");
}

TEST_F(CliTest, EightBitDepthIsRefusedNamingTheFile) {
  WriteTumFixture(dir_ / "tum", 3);
  std::ifstream list(dir_ / "tum/depth.txt");
  std::string line, last;
  while (std::getline(list, line)) last = line;
  const fs::path depth = dir_ / "tum" / last.substr(last.find(' ') + 1);
  cv::imwrite(depth.string(), cv::Mat(480, 640, CV_8UC1, cv::Scalar(100)));
  ExpectInputError(ExpectUnchanged("import", "'" + (dir_ / "tum").string() + "'"),
                   depth.filename().string());
}

TEST_F(CliTest, RgbAndDepthOfDifferentSizesAreRefused) {
  WriteTumFixture(dir_ / "tum", 2);
  std::ifstream list(dir_ / "tum/rgb.txt");
  std::string line, last;
  while (std::getline(list, line)) last = line;
  const fs::path rgb = dir_ / "tum" / last.substr(last.find(' ') + 1);
  cv::imwrite(rgb.string(), cv::Mat(240, 320, CV_8UC3, cv::Scalar(1, 2, 3)));
  ExpectInputError(ExpectUnchanged("import", "'" + (dir_ / "tum").string() + "'"),
                   rgb.filename().string());
}

TEST_F(CliTest, TruncatedPcdIsRefused) {
  const std::string header =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
      "WIDTH 100\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 100\nDATA binary\n";
  WriteFileBytes(dir_ / "cut.pcd", header + std::string(12 * 50, '\0'));
  ExpectInputError(ExpectUnchanged("import", "'" + (dir_ / "cut.pcd").string() + "'"), "cut.pcd");
}

TEST_F(CliTest, ProjectThatIsNotSqliteIsRefusedAndUntouched) {
  const fs::path fake = dir_ / "notes.db";
  WriteFileBytes(fake, "these are my notes, not a database\n");
  WriteTumFixture(dir_ / "tum", 2);
  const CliRun run =
      RunTessera("import --project '" + fake.string() + "' '" + (dir_ / "tum").string() + "'");
  ExpectInputError(run, "notes.db");
  EXPECT_EQ(ReadFileBytes(fake), "these are my notes, not a database\n");
  EXPECT_FALSE(fs::exists(fake.string() + "-wal"));
}

TEST_F(CliTest, ProjectOfANewerSchemaIsRefusedAndUntouched) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(project_.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "PRAGMA user_version = 999", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  WriteTumFixture(dir_ / "tum", 2);
  ExpectInputError(ExpectUnchanged("import", "'" + (dir_ / "tum").string() + "'"), "newer");
}

TEST_F(CliTest, FramesListsWithFilters) {
  WriteTesseraFixture(dir_ / "tess", 3);
  ASSERT_EQ(Tessera("import", "'" + (dir_ / "tess").string() + "'").status, 0);
  const CliRun all = Tessera("frames", "--json");
  ASSERT_EQ(all.status, 0) << all.err;
  EXPECT_EQ(nlohmann::json::parse(all.out)["frames"].size(), 3u);
  const CliRun some = Tessera("frames", "--json --from 1 --to 1");
  ASSERT_EQ(some.status, 0) << some.err;
  const auto frames = nlohmann::json::parse(some.out)["frames"];
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0]["index"], 1);
  EXPECT_GE(frames[0]["persons"], 1);
}

TEST_F(CliTest, RenderFrameWritesEachView) {
  WriteTesseraFixture(dir_ / "tess", 2);
  ASSERT_EQ(Tessera("import", "'" + (dir_ / "tess").string() + "'").status, 0);
  for (const std::string view : {"rgb", "depth", "cloud"}) {
    const fs::path out = dir_ / (view + ".png");
    const CliRun run = Tessera(
        "render-frame", "--recording 1 --frame 1 --view " + view + " --out '" + out.string() + "'");
    ASSERT_EQ(run.status, 0) << run.err;
    const cv::Mat image = cv::imread(out.string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(image.empty()) << view;
    if (view != "cloud") {
      EXPECT_EQ(image.cols, 512);
      EXPECT_EQ(image.rows, 424);
    }
  }
}

TEST_F(CliTest, RenderFrameRefusesBadArguments) {
  WriteTesseraFixture(dir_ / "tess", 2);
  ASSERT_EQ(Tessera("import", "'" + (dir_ / "tess").string() + "'").status, 0);
  const std::string out = (dir_ / "x.png").string();
  ExpectInputError(Tessera("render-frame", "--recording 1 --frame 9 --out '" + out + "'"), "9");
  ExpectInputError(Tessera("render-frame", "--recording 7 --frame 0 --out '" + out + "'"), "7");
  ExpectInputError(
      Tessera("render-frame", "--recording 1 --frame 0 --view top --out '" + out + "'"), "top");
  ExpectInputError(Tessera("render-frame", "--recording 1 --frame 0 --out '" +
                                               (dir_ / "no/dir/x.png").string() + "'"),
                   "does not exist");
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(CliTest, RelinkMovesTheRootAndRefusesAWrongFolder) {
  WriteTesseraFixture(dir_ / "tess", 2);
  ASSERT_EQ(Tessera("import", "'" + (dir_ / "tess").string() + "'").status, 0);
  fs::rename(dir_ / "tess", dir_ / "moved");
  fs::create_directories(dir_ / "wrong");
  ExpectInputError(ExpectUnchanged("relink", "--recording 1 '" + (dir_ / "wrong").string() + "'"),
                   "wrong");
  const CliRun ok = Tessera("relink", "--recording 1 '" + (dir_ / "moved").string() + "'");
  ASSERT_EQ(ok.status, 0) << ok.err;
  const auto info = InfoJson();
  EXPECT_EQ(info["recordings"][0]["root"], (dir_ / "moved").string());
  const CliRun render = Tessera(
      "render-frame", "--recording 1 --frame 0 --out '" + (dir_ / "after.png").string() + "'");
  EXPECT_EQ(render.status, 0) << render.err;
}

TEST(CliSynth, PersonsOnlyRunPrintsASummary) {
  TempDir dir;
  const CliRun run = RunTessera("synth --config '" + SourcePath("sample_data/tiny.json").string() +
                                "' --out '" + (dir / "out").string() + "' --persons-only");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("4 persons of 3 subjects"), std::string::npos) << run.out;
  EXPECT_TRUE(fs::exists(dir / "out" / "votes.csv"));
  EXPECT_TRUE(fs::exists(dir / "out" / "srl" / "groundtruth.txt"));
}

TEST(CliSynth, BadConfigIsOneLineNamingTheFileAndMember) {
  TempDir dir;
  ExpectInputError(RunTessera("synth --config '" + (dir / "none.json").string() + "' --out '" +
                              (dir / "out").string() + "'"),
                   "none.json");
  WriteFileBytes(dir / "bad.json", "{\"dataset\": \"x\", \"seed\": -3,");
  ExpectInputError(RunTessera("synth --config '" + (dir / "bad.json").string() + "' --out '" +
                              (dir / "out").string() + "'"),
                   "bad.json");
  ExpectInputError(RunTessera("synth --out '" + (dir / "out").string() + "'"), "--config");
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
}  // namespace tessera::testing
