// `tessera evaluate --splits DIR` as a user runs it on the tiny fixture: split lists written for
// the dataset (named as `tessera export --layout srl` names its files) are the rounds, their
// samples the training and test sets; and every way a folder of lists can be wrong.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "io/dataset/dataset_file.h"
#include "io/db/project_database.h"
#include "tests/app/cli_runner.h"
#include "tests/support/test_support.h"

namespace tessera::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kTiny = TESSERA_TINY_PROJECT_DIR;

// A listed sample: its dataset row (-1 when not in the dataset), SRL file name and label.
struct Listed {
  long row = -1;
  std::string name;
  int label = 0;
};

class CliEvaluate : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kTiny / "complete")) GTEST_FAIL() << "the tiny_project fixture did not run";
    dataset_ = kTiny / "tiny.h5";
    fs::copy_file(kTiny / "project.db", project_);
    contents_ = DatasetReader::Open(dataset_).contents();
    NameSamples();
  }

  // The name each sample has in the SRL layout export: person_<row in /persons from 1>_<sequence,
  // 1 when none>_<rank among the person's samples of that sequence>.
  void NameSamples() {
    std::map<std::string, int> number;
    int n = 0;
    for (const DatasetPerson& p : contents_.persons) number[p.code] = ++n;
    std::map<std::pair<int, int>, int> count;
    for (const DatasetSample& s : contents_.samples) {
      const int person = number[s.person], sequence = s.sequence > 0 ? s.sequence : 1;
      char name[64];
      std::snprintf(name, sizeof name, "person_%03d_%d_%d_cloud.pcd", person, sequence,
                    ++count[{person, sequence}]);
      names_.push_back(name);
    }
  }

  const std::vector<int8_t>& Labels(const std::string& attribute) const {
    const auto& a = contents_.header.attributes;
    return contents_
        .sample_labels[static_cast<size_t>(std::find(a.begin(), a.end(), attribute) - a.begin())];
  }

  // Rows of `persons` (indices into /persons) whose SRL sequence is in [1, last], every `step`-th.
  std::vector<Listed> Rows(const std::string& attribute, const std::set<int>& persons, int last,
                           int step = 1) const {
    std::vector<Listed> rows;
    int k = 0;
    for (size_t row = 0; row < contents_.samples.size(); ++row) {
      const DatasetSample& s = contents_.samples[row];
      const int person = PersonIndex(s.person);
      if (!persons.count(person) || s.sequence < 1 || s.sequence > last) continue;
      if (Labels(attribute)[row] < 0 || k++ % step != 0) continue;
      rows.push_back({static_cast<long>(row), names_[row], Labels(attribute)[row]});
    }
    return rows;
  }
  int PersonIndex(const std::string& code) const {
    for (size_t p = 0; p < contents_.persons.size(); ++p) {
      if (contents_.persons[p].code == code) return static_cast<int>(p);
    }
    return -1;
  }

  static void WriteList(const fs::path& path, const std::string& attribute,
                        const std::string& sequences, const std::vector<Listed>& entries) {
    std::string text = "# Category: " + attribute + ", Random seed: 2000 - Active sequences: [" +
                       sequences + "] - Subsampling: 1 - Balance samples: False\n";
    for (const Listed& e : entries) {
      text += "/somewhere/else/" + e.name.substr(0, 10) + "/" + e.name + " " +
              std::to_string(e.label) + "\n";
    }
    WriteFileBytes(path, text);
  }

  CliRun Evaluate(const std::string& args) const {
    return RunTessera("evaluate --project '" + project_.string() + "' --dataset '" +
                      dataset_.string() + "' --cache '" + (dir_ / "cache").string() +
                      "' --weak 5 " + args);
  }

  // The attribute whose persons 0 and 1 (subjects 1 and 2) have different labels, and whose
  // person 2 (subject 3) is labelled: train on persons 0 and 1, test on person 2.
  std::string AttributeWithBothClasses() const {
    for (const std::string& a : contents_.header.attributes) {
      const size_t i = static_cast<size_t>(
          std::find(contents_.header.attributes.begin(), contents_.header.attributes.end(), a) -
          contents_.header.attributes.begin());
      const int8_t l0 = contents_.persons[0].labels[i], l1 = contents_.persons[1].labels[i];
      if (l0 >= 0 && l1 >= 0 && l0 != l1 && contents_.persons[2].labels[i] >= 0) return a;
    }
    return "";
  }

  TempDir dir_;
  fs::path dataset_;
  fs::path project_ = dir_ / "project.db";
  DatasetContents contents_;
  std::vector<std::string> names_;
};

TEST_F(CliEvaluate, SampleNamesAreTheFileNamesOfTheSrlLayoutExport) {
  const fs::path out = dir_ / "srl";
  const CliRun run = RunTessera("export -q --project '" + project_.string() + "' --layout srl '" +
                                out.string() + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  std::set<std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(out / "kinect2" / "clouds")) {
    const std::string name = entry.path().filename().string();
    if (name.size() > 10 && name.compare(name.size() - 10, 10, "_cloud.pcd") == 0) {
      files.insert(name);
    }
  }
  EXPECT_EQ(files, std::set<std::string>(names_.begin(), names_.end()));
  EXPECT_EQ(files.size(), contents_.samples.size());
}

TEST_F(CliEvaluate, SplitListsAreTheRoundsAndTheirSamplesTheSets) {
  const std::string a = AttributeWithBothClasses();
  ASSERT_FALSE(a.empty()) << "the tiny set has no attribute to split on";
  const fs::path lists = dir_ / "lists";
  fs::create_directories(lists / a / "fold2000");
  // seq1: persons 0 and 1 train, person 2 tests; one test label flipped, one entry of each side
  // not in the dataset.
  std::vector<Listed> train1 = Rows(a, {0, 1}, 1), test1 = Rows(a, {2}, 1);
  test1[0].label = 1 - test1[0].label;
  const Listed flipped = test1[0];
  train1.push_back({-1, "person_009_1_1_cloud.pcd", 1});
  test1.push_back({-1, "person_003_1_99_cloud.pcd", 0});
  WriteList(lists / (a + "_fold1000_train.txt"), a, "1", train1);
  WriteList(lists / (a + "_fold1000_test.txt"), a, "1", test1);
  // seq1-4 in the official repository's layout: every 2nd sample of the training persons.
  const std::vector<Listed> train4 = Rows(a, {0, 1}, 4, 2), test4 = Rows(a, {2}, 4);
  WriteList(lists / a / "fold2000" / "train.txt", a, "1, 2, 3, 4", train4);
  WriteList(lists / a / "fold2000" / "val.txt", a, "1, 2, 3, 4", test4);
  WriteFileBytes(lists / "README.txt", "fold1000 sequence 1, fold2000 sequences 1-4\n");

  const CliRun run = Evaluate("--json --name lists --splits '" + lists.string() + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  const json out = json::parse(run.out);
  const json& results = out["results"];
  EXPECT_EQ(results["protocol"], "srl_split_lists");
  EXPECT_EQ(results["attributes"].size(), 1u);  // the lists' category only
  const json& splits = results["splits"];
  EXPECT_EQ(splits["pairs"], 2);
  const size_t listed = train1.size() + test1.size() + train4.size() + test4.size();
  EXPECT_EQ(splits["listed"], listed);
  EXPECT_EQ(splits["matched"], listed - 2);
  EXPECT_EQ(splits["unmatched"], 2);
  EXPECT_EQ(splits["label_disagreements"], 1);
  EXPECT_EQ(results["warnings"].size(), 3u);
  EXPECT_NE(run.err.find("tessera: warning: " + (lists / (a + "_fold1000_train.txt")).string() +
                         ": 1 of " + std::to_string(train1.size()) + " listed samples"),
            std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("person_003_1_99_cloud.pcd"), std::string::npos) << run.err;

  const json& cells = results["attributes"][a]["cells"];
  ASSERT_EQ(cells.size(), results["cells"].size());  // every cell of the grid
  for (const char* key : {"ours/ycbcr/seq1", "hog/seq1"}) {
    const json& seq1 = cells[key]["rounds"];
    ASSERT_EQ(seq1.size(), 1u) << key;
    EXPECT_EQ(seq1[0]["split"], a + "_fold1000");
    EXPECT_EQ(seq1[0]["train_samples"], train1.size() - 1);  // as listed: no balancing
    EXPECT_EQ(seq1[0]["balanced_test_samples"], test1.size() - 1);
  }
  const json& seq14 = cells["ours/ycbcr/seq1-4"]["rounds"];
  ASSERT_EQ(seq14.size(), 1u);
  EXPECT_EQ(seq14[0]["split"], a + "/fold2000");
  EXPECT_EQ(seq14[0]["train_samples"], train4.size());
  const json& frames = seq14[0]["frames"];
  EXPECT_EQ(frames["tp"].get<size_t>() + frames["tn"].get<size_t>() + frames["fp"].get<size_t>() +
                frames["fn"].get<size_t>(),
            test4.size());
  // The seq1-4 pair's far, (1) and (1)-(3) frames; the (1) pair is Fig. 3's.
  for (const char* key : {"ours/ycbcr/far", "ours/ycbcr/full-seq1", "ours/ycbcr/full-seq1-3"}) {
    ASSERT_EQ(cells[key]["rounds"].size(), 1u) << key;
    EXPECT_EQ(cells[key]["rounds"][0]["split"], a + "/fold2000") << key;
  }

  // The stored test frames of the seq1 cell are the listed ones, with the lists' labels.
  const ProjectDatabase db = ProjectDatabase::Open(project_, ProjectDatabase::Access::kRead);
  std::map<long, int> stored;
  for (const PredictionRow& p : db.Predictions(out["experiment_id"].get<int64_t>(), a)) {
    if (p.cell == "ours/ycbcr/seq1") stored[static_cast<long>(p.sample)] = p.label;
  }
  std::map<long, int> expected;
  for (const Listed& e : test1) {
    if (e.row >= 0) expected[e.row] = e.label;
  }
  EXPECT_EQ(stored, expected);
  EXPECT_NE(stored.at(flipped.row), Labels(a)[static_cast<size_t>(flipped.row)]);
}

// Fig. 4 (docs/evaluation.md, Subsets): one model per round, trained on sequences 1-4, scores
// one balanced test set; its (1), (1)-(3) and far cells are that model's scores on their shares.
TEST_F(CliEvaluate, Fig4CellsAreTheFullModelOnItsSharesOfOneBalancedTestSet) {
  const std::string a = AttributeWithBothClasses();
  ASSERT_FALSE(a.empty());
  const CliRun run = Evaluate("--json --rounds 4 --attributes " + a + " --name fig4");
  ASSERT_EQ(run.status, 0) << run.err;
  const json out = json::parse(run.out);
  using Scores = std::map<uint32_t, double>;  // sample -> score
  std::map<std::pair<std::string, int>, Scores> scores;
  const ProjectDatabase db = ProjectDatabase::Open(project_, ProjectDatabase::Access::kRead);
  for (const PredictionRow& p : db.Predictions(out["experiment_id"].get<int64_t>(), a)) {
    scores[{p.cell, static_cast<int>(p.run)}][static_cast<uint32_t>(p.sample)] = p.score;
  }
  const json& cells = out["results"]["attributes"][a]["cells"];
  int compared = 0;
  for (const json& full : cells["ours/ycbcr/seq1-4"]["rounds"]) {
    if (full.contains("skipped")) continue;
    const int r = full["round"].get<int>();
    const Scores& all = scores[{"ours/ycbcr/seq1-4", r}];
    std::set<uint32_t> all_seq1, all_seq13;
    for (const auto& [sample, score] : all) {
      const int sequence = contents_.samples[sample].sequence;
      if (sequence == 1) all_seq1.insert(sample);
      if (sequence >= 1 && sequence <= 3) all_seq13.insert(sample);
    }
    const std::pair<const char*, const std::set<uint32_t>*> shares[] = {
        {"ours/ycbcr/full-seq1", &all_seq1}, {"ours/ycbcr/full-seq1-3", &all_seq13}};
    for (const auto& [key, expected] : shares) {
      const Scores& share = scores[{key, r}];
      std::set<uint32_t> samples;
      for (const auto& [sample, score] : share) {
        samples.insert(sample);
        EXPECT_EQ(score, all.at(sample)) << key << " round " << r;  // the same model
      }
      EXPECT_EQ(samples, *expected) << key << " round " << r;
    }
    const int64_t balanced = full["balanced_test_samples"].get<int64_t>();
    int64_t shares_balanced = 0;
    for (const char* key : {"ours/ycbcr/full-seq1", "ours/ycbcr/full-seq1-3"}) {
      for (const json& share : cells[key]["rounds"]) {
        if (share["round"] != r) continue;
        EXPECT_LE(share["balanced_test_samples"].get<int64_t>(), balanced) << key;
        EXPECT_GE(share["balanced_test_samples"].get<int64_t>(), shares_balanced) << key;
        shares_balanced = share["balanced_test_samples"].get<int64_t>();
      }
    }
    ++compared;
  }
  EXPECT_GT(compared, 0) << "no round trained the (1)-(4) model";
  // Fig. 3's sequence-1 cell is a model of its own, trained on sequence 1.
  EXPECT_EQ(cells["ours/ycbcr/seq1"]["rounds"].size(), 4u);
  EXPECT_FALSE(cells.contains("ours/ycbcr/seq1-3"));
  // The pooled accuracy is that of all rounds' balanced test frames together.
  for (const json& cell : cells) {
    double correct = 0.0, total = 0.0;
    for (const json& round : cell["rounds"]) {
      if (round.contains("skipped") || round["accuracy"].is_null()) continue;
      const auto n = static_cast<double>(round["balanced_test_samples"].get<int64_t>());
      correct += round["accuracy"].get<double>() * n;
      total += n;
    }
    const json& pooled = cell["summary"]["pooled_accuracy"];
    ASSERT_EQ(pooled.is_null(), total == 0.0) << cell;
    if (total > 0.0) {
      EXPECT_NEAR(pooled.get<double>(), correct / total, 1e-12);
    }
  }
}

TEST_F(CliEvaluate, BadSplitFoldersAreOneLineAndLeaveTheProject) {
  const std::string before = ReadFileBytes(project_);
  const std::string a = AttributeWithBothClasses();
  ASSERT_FALSE(a.empty());
  auto splits = [&](const fs::path& folder) {
    return Evaluate("--name bad --splits '" + folder.string() + "'");
  };
  ExpectInputError(splits(dir_ / "no_such_lists"), "no_such_lists: does not exist");
  WriteFileBytes(dir_ / "plain.txt", "x\n");
  ExpectInputError(splits(dir_ / "plain.txt"), "plain.txt: is not a folder");
  const fs::path lists = dir_ / "lists";
  fs::create_directories(lists);
  ExpectInputError(splits(lists), "holds no SRL split lists");

  const fs::path train = lists / "x_train.txt", test = lists / "x_test.txt";
  WriteList(train, a, "1", Rows(a, {0, 1}, 1));
  WriteFileBytes(test, "# Category: " + a + "\n/d/person_003_1_1_cloud.pcd 1\n/d/junk.pcd 0\n");
  ExpectInputError(splits(lists), "x_test.txt:3:");
  WriteList(test, a, "1", {{-1, "person_050_1_1_cloud.pcd", 0}});
  ExpectInputError(splits(lists), "x_test.txt: none of its 1 samples is in");
  // Persons 1 and 3 are one subject.
  WriteList(test, a, "1", Rows(a, {3}, 1));
  ExpectInputError(splits(lists), "on both sides");
  WriteList(test, "no_such_attribute", "1", Rows(a, {2}, 1));
  ExpectInputError(splits(lists), "differs");
  WriteList(test, a, "1", Rows(a, {2}, 1));
  ExpectInputError(Evaluate("--name bad --rounds 3 --splits '" + lists.string() + "'"), "--rounds");
  ExpectInputError(
      Evaluate("--name bad --attributes gender,jacket --splits '" + lists.string() + "'"),
      "has no split lists of category");
  EXPECT_EQ(ReadFileBytes(project_), before);
}

}  // namespace
}  // namespace tessera::testing
