// `tessera train-detector`, `detect` and `evaluate-detector` as a user runs them on the detect
// fixture (small Kinect v1 home scenes), and their answers to bad input.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "tests/app/cli_runner.h"
#include "tests/support/test_support.h"

namespace tessera::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kFixture = TESSERA_DETECT_PROJECT_DIR;

class CliDetect : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kFixture / "complete"))
      GTEST_FAIL() << "the detect_project fixture did not run";
    fs::copy_file(kFixture / "project.db", project_);
  }
  std::string Project() const { return "--project '" + project_.string() + "' "; }
  std::string Model() const { return "--model '" + (kFixture / "detector.json").string() + "' "; }
  CliRun Detect(const std::string& args) { return RunTessera("detect " + Project() + args); }
  // Every detector detection: frame, track, head, score, silhouette; in a fixed order.
  std::string DetectorRows() const {
    sqlite3* db = nullptr;
    sqlite3_open_v2(project_.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
    sqlite3_stmt* s = nullptr;
    sqlite3_prepare_v2(db, R"sql(
      SELECT d.frame_id, t.name, d.head_x, d.head_y, d.head_z, d.score, hex(d.silhouette),
             (SELECT group_concat(h.x || ',' || h.confidence) FROM hands h WHERE h.detection_id = d.id)
      FROM detections d LEFT JOIN tracks t ON t.id = d.track_id
      WHERE d.source = 'detector' ORDER BY d.frame_id, d.head_x)sql",
                       -1, &s, nullptr);
    std::string out;
    while (sqlite3_step(s) == SQLITE_ROW) {
      for (int c = 0; c < 8; ++c) {
        const auto* text = sqlite3_column_text(s, c);
        out += text ? reinterpret_cast<const char*>(text) : "-";
        out += c < 7 ? " " : "\n";
      }
    }
    sqlite3_finalize(s);
    sqlite3_close(db);
    return out;
  }

  TempDir dir_;
  fs::path project_ = dir_ / "project.db";
};

TEST_F(CliDetect, StoresTracksThatPersonsAssignLinksIntoTheExport) {
  const CliRun run = Detect(Model() + "--json");
  ASSERT_EQ(run.status, 0) << run.err;
  const json result = json::parse(run.out);
  ASSERT_EQ(result["recordings"].size(), 6u);
  int64_t detections = 0, tracks = 0;
  for (const json& r : result["recordings"]) {
    detections += r["detections"].get<int64_t>();
    tracks += r["tracks"].get<int64_t>();
  }
  EXPECT_GT(detections, 50);
  EXPECT_GT(tracks, 6);
  ASSERT_EQ(RunTessera("persons assign " + Project() +
                       "--recording 1 --track detector_001 "
                       "--person found_1")
                .status,
            0);
  const fs::path out = dir_ / "found.h5";
  const CliRun exported =
      RunTessera("export " + Project() + "--source detector --json '" + out.string() + "'");
  ASSERT_EQ(exported.status, 0) << exported.err;
  EXPECT_GT(json::parse(exported.out)["samples"].get<int>(), 0);
}

// The curator's review from the command line: tracks split and merged back, a rejected track
// left out of the export, and bad input refused with the project unchanged.
TEST_F(CliDetect, TracksAreSplitMergedAndReviewedAndTheExportLeavesRejectedOut) {
  ASSERT_EQ(Detect(Model() + "--recording 1 -q").status, 0);
  auto tracks = [&] {
    const CliRun run = RunTessera("tracks list " + Project() + "--recording 1 --json");
    EXPECT_EQ(run.status, 0) << run.err;
    std::map<std::string, json> out;
    const json listed = json::parse(run.out);
    for (const json& t : listed["tracks"])
      if (t["track"].is_string()) out[t["track"].get<std::string>()] = t;
    return out;
  };
  const auto before = tracks();
  ASSERT_TRUE(before.count("detector_001"));
  const json first = before.at("detector_001");
  const int64_t count = first["detections"].get<int64_t>();
  ASSERT_GE(count, 2);
  const long middle = (first["first_frame"].get<long>() + first["last_frame"].get<long>() + 1) / 2;
  const CliRun split =
      RunTessera("tracks split " + Project() + "--recording 1 detector_001 --frame " +
                 std::to_string(middle) + " --name later");
  ASSERT_EQ(split.status, 0) << split.err;
  auto after = tracks();
  EXPECT_EQ(after.at("detector_001")["detections"].get<int64_t>() +
                after.at("later")["detections"].get<int64_t>(),
            count);
  EXPECT_GE(after.at("later")["first_frame"].get<long>(), middle);
  ASSERT_EQ(RunTessera("tracks merge " + Project() + "--recording 1 detector_001 later -q").status,
            0);
  EXPECT_EQ(tracks().at("detector_001")["detections"].get<int64_t>(), count);
  EXPECT_EQ(tracks().count("later"), 0u);

  ASSERT_EQ(RunTessera("persons assign " + Project() +
                       "--recording 1 --track detector_001 --person found_1 -q")
                .status,
            0);
  const auto samples = [&] {
    const fs::path out = dir_ / "found.h5";
    const CliRun exported = RunTessera("export " + Project() +
                                       "--source detector --force --json '" + out.string() + "'");
    EXPECT_EQ(exported.status, 0) << exported.err;
    return json::parse(exported.out);
  };
  const int all = samples()["samples"].get<int>();
  ASSERT_GT(all, 0);
  const CliRun rejected = RunTessera("detections reject " + Project() +
                                     "--recording 1 --track detector_001 --reviewer ana");
  ASSERT_EQ(rejected.status, 0) << rejected.err;
  EXPECT_NE(rejected.out.find(std::to_string(count) + " of " + std::to_string(count)),
            std::string::npos)
      << rejected.out;
  const json without = samples();
  EXPECT_LT(without["samples"].get<int>(), all);
  EXPECT_EQ(without["skipped"]["rejected"].get<int64_t>(), count);
  const CliRun listed =
      RunTessera("detections list " + Project() + "--recording 1 --track detector_001 --json");
  ASSERT_EQ(listed.status, 0) << listed.err;
  const json reviews = json::parse(listed.out);
  for (const json& d : reviews["detections"]) EXPECT_EQ(d["review"], "rejected");
  ASSERT_EQ(
      RunTessera("detections clear " + Project() + "--recording 1 --track detector_001 -q").status,
      0);
  EXPECT_EQ(samples()["samples"].get<int>(), all);

  const std::string bytes = ReadFileBytes(project_);
  ExpectInputError(RunTessera("tracks merge " + Project() + "--recording 1 detector_001 nope"),
                   "has no track 'nope'");
  ExpectInputError(
      RunTessera("tracks split " + Project() + "--recording 1 detector_001 --frame 99999"),
      "nothing to split");
  ExpectInputError(RunTessera("tracks rename " + Project() + "--recording 1 detector_001 'a b'"),
                   "blanks");
  ExpectInputError(RunTessera("detections accept " + Project() + "999999 --reviewer ana"),
                   "no detection 999999");
  EXPECT_NE(RunTessera("detections accept " + Project() + "1").status, 0);  // --reviewer required
  EXPECT_EQ(ReadFileBytes(project_), bytes);
}

TEST_F(CliDetect, OneOrTwoThreadsStoreTheSameDetections) {
  ASSERT_EQ(Detect(Model() + "--threads 1 -q").status, 0);
  const std::string one = DetectorRows();
  ASSERT_EQ(Detect(Model() + "--threads 2 -q").status, 0);
  EXPECT_FALSE(one.empty());
  EXPECT_EQ(DetectorRows(), one);
}

TEST_F(CliDetect, ARerunKeepsThePersonOrIsRefused) {
  ASSERT_EQ(Detect(Model() + "--recording 1 -q").status, 0);
  ASSERT_EQ(RunTessera("persons assign " + Project() +
                       "--recording 1 --track detector_001 "
                       "--person walker")
                .status,
            0);
  const CliRun again = Detect(Model() + "--recording 1");
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.out.find("detector_001 keeps person walker"), std::string::npos) << again.out;
  // A model that finds nobody would drop the walker's track: refused, nothing changed.
  json model;
  std::ifstream(kFixture / "detector.json") >> model;
  model["options"]["detection"]["threshold"] = 1e5;
  const fs::path blind = dir_ / "blind.json";
  std::ofstream(blind) << model.dump();
  const std::string before = DetectorRows();
  const CliRun refused = Detect("--model '" + blind.string() + "' --recording 1");
  ExpectInputError(refused, "--force");
  EXPECT_EQ(DetectorRows(), before);
  EXPECT_EQ(Detect("--model '" + blind.string() + "' --recording 1 --force").status, 0);
  EXPECT_TRUE(DetectorRows().empty());
}

TEST_F(CliDetect, FindsNobodyInTheRealGrabberFrame) {
  TESSERA_REQUIRE_REALDATA(folder, "pcl-grabber");
  fs::path pcd;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.path().extension() == ".pcd") pcd = entry.path();
  for (const char* detector : {"own", "pcl"}) {
    const CliRun run = RunTessera("detect " + Model() + "--detector " + detector + " --json '" +
                                  pcd.string() + "'");
    ASSERT_EQ(run.status, 0) << run.err;
    const json result = json::parse(run.out);
    ASSERT_EQ(result["clouds"].size(), 1u);
    EXPECT_EQ(result["clouds"][0]["source"], pcd.string());
    EXPECT_TRUE(result["clouds"][0]["detections"].empty()) << detector << ": " << run.out;
  }
}

TEST_F(CliDetect, EvaluatesEachConfigurationBesidePcl) {
  const CliRun run =
      RunTessera("evaluate-detector " + Project() + "--features frontal,width --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const json r = json::parse(run.out);
  std::vector<std::string> names;
  for (const json& d : r["detectors"]) {
    names.push_back(d["name"]);
    const double recall = d["recall"]["rate"], precision = d["precision"]["rate"];
    EXPECT_GE(recall, 0.0);
    EXPECT_LE(recall, 1.0);
    EXPECT_GE(precision, 0.0);
    EXPECT_LE(precision, 1.0);
    EXPECT_GT(d["recall"]["total"].get<int>(), 0);
  }
  EXPECT_EQ(names, (std::vector<std::string>{"own/frontal", "own/width", "pcl", "pcl/tuned"}));
  EXPECT_GT(r["detectors"][0]["recall"]["rate"].get<double>(), 0.5);
  EXPECT_FALSE(r["test_recordings"].empty());
  EXPECT_FALSE(r["train_recordings"].empty());
  for (const json& id : r["test_recordings"]) {
    for (const json& train : r["train_recordings"]) EXPECT_NE(id, train);
  }
}

TEST_F(CliDetect, TrainDetectorWritesAModelThatDetects) {
  const fs::path model = dir_ / "width.json";
  const CliRun run = RunTessera("train-detector " + Project() + "--features width --json --out '" +
                                model.string() + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  const json r = json::parse(run.out);
  EXPECT_GT(r["training"]["positives"].get<int>(), 10);
  json file;
  std::ifstream(model) >> file;
  EXPECT_EQ(file["format"], "tessera-person-detector");
  EXPECT_EQ(file["options"]["features"]["kind"], "width");
  EXPECT_EQ(Detect("--model '" + model.string() + "' --recording 2 -q").status, 0);
  ExpectInputError(RunTessera("train-detector " + Project() + "--out '" + model.string() + "'"),
                   "--force");
}

TEST_F(CliDetect, BadInputIsOneLineAndChangesNothing) {
  const std::string before = testing::ReadFileBytes(project_);
  ExpectInputError(Detect("--model '" + (dir_ / "missing.json").string() + "'"), "missing.json");
  const fs::path not_a_model = dir_ / "not_a_model.json";
  std::ofstream(not_a_model) << R"({"format": "tessera-attribute-model"})";
  ExpectInputError(Detect("--model '" + not_a_model.string() + "'"),
                   "not a valid Tessera detector");
  ExpectInputError(Detect(Model() + "--detector hog"), "--detector");
  ExpectInputError(Detect(Model() + "--recording 99"), "recording 99");
  ExpectInputError(Detect("--recording 1"), "--model");
  ExpectInputError(RunTessera("train-detector " + Project() + "--features height --out x.json"),
                   "--features");
  ExpectInputError(RunTessera("evaluate-detector " + Project() + "--detector own --features x"),
                   "--features");
  EXPECT_EQ(testing::ReadFileBytes(project_), before);
  TESSERA_REQUIRE_REALDATA(srl, "srl/test_cloud.pcd");
  ExpectInputError(RunTessera("detect " + Model() + "'" + srl.string() + "'"),
                   "is not an organized cloud");
}

}  // namespace
}  // namespace tessera::testing
