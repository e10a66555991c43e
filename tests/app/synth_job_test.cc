#include "app/jobs/synth_job.h"

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/jobs/import_job.h"
#include "core/util/error.h"
#include "io/db/project_database.h"
#include "tests/support/test_support.h"

namespace tessera {
namespace {
namespace fs = std::filesystem;

// sample_data/tiny.json with `edit` applied, written into `dir`.
fs::path TinyVariant(const fs::path& dir, const std::function<void(nlohmann::json&)>& edit) {
  nlohmann::json config =
      nlohmann::json::parse(testing::ReadFileBytes(testing::SourcePath("sample_data/tiny.json")));
  edit(config);
  const fs::path path = dir / "config.json";
  testing::WriteFileBytes(path, config.dump(2));
  return path;
}

// Fewer frames, for the tests that generate more than once.
void Shorten(nlohmann::json& config) {
  for (const char* s : {"2", "3", "4"}) config["sequences"][s]["frames"] = 2;
  config["sequences"]["1"]["frames"] = 3;
  config["home"]["frames"] = 3;
}

SynthResult Generate(const fs::path& config, const fs::path& out, int threads = 0,
                     std::optional<uint64_t> seed = {}) {
  SynthOptions options;
  options.config = config;
  options.out = out;
  options.threads = threads;
  options.seed = seed;
  NullProgress progress;
  return RunSynth(options, progress);
}

std::map<std::string, std::string> FilesUnder(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (entry.is_regular_file()) {
      files[fs::relative(entry.path(), root).string()] = testing::ReadFileBytes(entry.path());
    }
  }
  return files;
}

std::vector<std::string> Lines(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(SynthJobTest, TinyWritesRecordingsVotesAndTheSrlLayout) {
  testing::TempDir dir;
  const SynthResult result = Generate(testing::SourcePath("sample_data/tiny.json"), dir / "out");
  EXPECT_EQ(result.persons, 4);
  EXPECT_EQ(result.subjects, 3);
  EXPECT_EQ(result.recordings.size(), 4u * 4u + 1u);
  EXPECT_EQ(result.frames, 4 * (8 + 3 * 6) + 10);
  EXPECT_GT(result.srl_clouds, 4 * 8);
  EXPECT_FALSE(fs::exists(dir / "out.partial"));

  const auto votes = Lines(dir / "out" / "votes.csv");
  ASSERT_FALSE(votes.empty());
  EXPECT_EQ(votes[0], "annotator,person,attribute,value");
  EXPECT_EQ(votes.size(), 1u + 3u * 4u * 5u);
  const auto manifest = nlohmann::json::parse(testing::ReadFileBytes(dir / "out" / "synth.json"));
  EXPECT_EQ(manifest["frames"], result.frames);
  // Each person's stance (schemas/synth_output.md), within its drawn range.
  const auto persons =
      nlohmann::json::parse(testing::ReadFileBytes(dir / "out" / "persons.json"))["persons"];
  ASSERT_EQ(persons.size(), 4u);
  for (const auto& p : persons) {
    EXPECT_GT(p["stance"]["feet_apart"].get<double>(), 0.0) << p["code"];
    EXPECT_LE(p["stance"]["feet_apart"].get<double>(), 0.35) << p["code"];
    EXPECT_GE(p["stance"]["toe_out_deg"].get<double>(), -5.0) << p["code"];
    EXPECT_LE(p["stance"]["toe_out_deg"].get<double>(), 20.0) << p["code"];
  }

  // Every recording imports, with the frames and persons the generator says it wrote.
  ProjectDatabase::Create(dir / "p.db");
  ImportOptions import;
  import.project = dir / "p.db";
  for (const auto& r : result.recordings)
    import.paths.push_back(dir / "out" / "recordings" / r.name);
  NullProgress progress;
  const ImportResult imported = RunImport(import, progress);
  ASSERT_EQ(imported.recordings.size(), result.recordings.size());
  for (size_t i = 0; i < imported.recordings.size(); ++i) {
    EXPECT_EQ(imported.recordings[i].frames, result.recordings[i].frames);
    EXPECT_EQ(imported.recordings[i].extrinsics_source, "recording");
  }

  // So does the SRL layout, as the real dataset's reader reads it.
  ProjectDatabase::Create(dir / "srl.db");
  ImportOptions srl;
  srl.project = dir / "srl.db";
  srl.paths = {dir / "out" / "srl"};
  srl.format = RecordingFormat::kSrl;
  const ImportResult srl_imported = RunImport(srl, progress);
  ASSERT_EQ(srl_imported.recordings.size(), 1u);
  EXPECT_EQ(srl_imported.recordings[0].frames, result.srl_clouds);
  EXPECT_EQ(srl_imported.recordings[0].persons, 4);
}

// groundtruth.txt holds what the annotators' majority says, as the real one does.
TEST(SynthJobTest, SrlGroundtruthIsTheMajorityOfTheVotes) {
  testing::TempDir dir;
  SynthOptions options;
  options.config = TinyVariant(dir.path(), [](nlohmann::json& c) {
    c["population"]["persons"] = 30;
    c["population"]["subjects"] = 25;
  });
  options.out = dir / "out";
  options.persons_only = true;
  NullProgress progress;
  const SynthResult result = RunSynth(options, progress);
  EXPECT_EQ(result.frames, 0);
  EXPECT_TRUE(fs::is_empty(dir / "out" / "recordings"));

  std::map<std::pair<std::string, std::string>, std::pair<int, int>> counts;  // yes, no
  const auto votes = Lines(dir / "out" / "votes.csv");
  for (size_t i = 1; i < votes.size(); ++i) {
    std::stringstream line(votes[i]);
    std::string annotator, person, attribute, value;
    std::getline(line, annotator, ',');
    std::getline(line, person, ',');
    std::getline(line, attribute, ',');
    std::getline(line, value, ',');
    auto& c = counts[{person, attribute}];
    c.first += value == "yes";
    c.second += value == "no";
  }
  const auto persons =
      nlohmann::json::parse(testing::ReadFileBytes(dir / "out" / "persons.json"))["persons"];
  int decided = 0;
  for (const std::string& line : Lines(dir / "out" / "srl" / "groundtruth.txt")) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream fields(line);
    int id = 0, age = 0, unused = 0, glasses = 0, jacket = 0, hat = 0, u7 = 0, u8 = 0;
    int sleeves = 0, hair = 0, trousers = 0;
    std::string gender;
    fields >> id >> gender >> age >> unused >> glasses >> jacket >> hat >> u7 >> u8 >> sleeves >>
        hair >> trousers;
    ASSERT_TRUE(fields) << line;
    const std::string code = persons[static_cast<size_t>(id - 1)]["code"];
    const std::map<std::string, int> labels = {{"gender", gender == "male"},
                                               {"long_hair", hair},
                                               {"long_sleeves", sleeves},
                                               {"long_trousers", trousers},
                                               {"jacket", jacket}};
    for (const auto& [attribute, label] : labels) {
      const auto [yes, no] = counts[{code, attribute}];
      if (yes + no >= 2 && yes != no) {
        EXPECT_EQ(label, yes > no ? 1 : 0) << code << " " << attribute;
        ++decided;
      }
    }
  }
  EXPECT_GT(decided, 30 * 5 * 9 / 10);
}

TEST(SynthJobTest, SameSeedGivesIdenticalFilesWhateverTheThreads) {
  testing::TempDir dir;
  const fs::path config = TinyVariant(dir.path(), Shorten);
  Generate(config, dir / "one", 1);
  Generate(config, dir / "two", 2);
  Generate(config, dir / "other", 2, 99);
  const auto one = FilesUnder(dir / "one");
  EXPECT_GT(one.size(), 100u);
  EXPECT_TRUE(one == FilesUnder(dir / "two"));
  const auto other = FilesUnder(dir / "other");
  EXPECT_NE(one.at("persons.json"), other.at("persons.json"));
  EXPECT_NE(one.at("votes.csv"), other.at("votes.csv"));
}

TEST(SynthJobTest, BadConfigWritesNothing) {
  testing::TempDir dir;
  const fs::path config =
      TinyVariant(dir.path(), [](nlohmann::json& c) { c["population"]["colour"] = "blue"; });
  try {
    Generate(config, dir / "out");
    FAIL() << "an unknown key was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("population.colour"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_FALSE(fs::exists(dir / "out.partial"));
}

TEST(SynthJobTest, ExistingOrUnreachableOutputIsRefused) {
  testing::TempDir dir;
  fs::create_directory(dir / "out");
  testing::WriteFileBytes(dir / "out" / "keep.txt", "mine");
  const fs::path tiny = testing::SourcePath("sample_data/tiny.json");
  EXPECT_THROW(Generate(tiny, dir / "out"), InputError);
  EXPECT_EQ(testing::ReadFileBytes(dir / "out" / "keep.txt"), "mine");
  EXPECT_THROW(Generate(tiny, dir / "missing" / "out"), InputError);
  // A file where the output's folder should be: not writable as a folder.
  EXPECT_THROW(Generate(tiny, dir / "out" / "keep.txt" / "out"), InputError);
  EXPECT_FALSE(fs::exists(dir / "missing"));
  // A `.partial` folder beside the output is somebody's: refused, not removed, unless asked
  // (tests/io/files/temporary_files_test.cc).
  fs::create_directory(dir / "new.partial");
  testing::WriteFileBytes(dir / "new.partial" / "work.txt", "in progress");
  EXPECT_THROW(Generate(tiny, dir / "new"), InputError);
  EXPECT_EQ(testing::ReadFileBytes(dir / "new.partial" / "work.txt"), "in progress");
  EXPECT_FALSE(fs::exists(dir / "new"));
}

class StopWhenRendering final : public ProgressSink {
 public:
  explicit StopWhenRendering(std::stop_source& stop) : stop_(stop) {}
  void Report(std::string_view stage, int64_t, int64_t) override {
    if (stage == "rendering") stop_.request_stop();
  }

 private:
  std::stop_source& stop_;
};

TEST(SynthJobTest, StoppedRunLeavesNothingBehind) {
  testing::TempDir dir;
  SynthOptions options;
  options.config = testing::SourcePath("sample_data/tiny.json");
  options.out = dir / "out";
  std::stop_source stop;
  StopWhenRendering progress(stop);
  EXPECT_THROW(RunSynth(options, progress, stop.get_token()), Cancelled);
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_FALSE(fs::exists(dir / "out.partial"));
}

}  // namespace
}  // namespace tessera
