// End-to-end tests of `tessera labels`, `conflicts` and `adjudicate`: the real binary on a project
// made from the tiny synthetic set (persons with ground truth, three annotators' votes); bad input
// is one line on stderr and leaves the project byte for byte as it was.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/app/cli_runner.h"
#include "tests/support/test_support.h"

namespace tessera::testing {
namespace {

namespace fs = std::filesystem;

std::string Quote(const fs::path& path) { return "'" + path.string() + "'"; }

class CliLabels : public ::testing::Test {
 protected:
  // One synthetic set and one imported project for the whole suite; each test works on a copy.
  static void SetUpTestSuite() {
    shared_ = std::make_unique<TempDir>();
    const fs::path synth = *shared_ / "synth";
    CliRun run = RunTessera("synth --config " + Quote(SourcePath("sample_data/tiny.json")) +
                            " --out " + Quote(synth));
    ASSERT_EQ(run.status, 0) << run.err;
    const fs::path project = *shared_ / "template.db";
    ASSERT_EQ(RunTessera("init " + Quote(project)).status, 0);
    std::string recordings;
    for (const auto& entry : fs::directory_iterator(synth / "recordings")) {
      recordings += " " + Quote(entry.path());
    }
    run = RunTessera("import --project " + Quote(project) + recordings);
    ASSERT_EQ(run.status, 0) << run.err;
    run = RunTessera("votes import --project " + Quote(project) + " " + Quote(synth / "votes.csv"));
    ASSERT_EQ(run.status, 0) << run.err;
    run = RunTessera("attributes add --project " + Quote(project) +
                     " wears_scarf --description 'a scarf round the neck'");
    ASSERT_EQ(run.status, 0) << run.err;
  }
  static void TearDownTestSuite() { shared_.reset(); }

  void SetUp() override {
    ASSERT_TRUE(shared_ && fs::exists(*shared_ / "template.db"))
        << "the suite's project is missing";
    project_ = dir_ / "lab.db";
    fs::copy_file(*shared_ / "template.db", project_);
  }
  CliRun Tessera(const std::string& command, const std::string& args) {
    return RunTessera(command + " --project " + Quote(project_) + " " + args);
  }
  nlohmann::json Json(const std::string& command, const std::string& args = "") {
    const CliRun run = Tessera(command, "--json " + args);
    EXPECT_EQ(run.status, 0) << run.err;
    return nlohmann::json::parse(run.out);
  }
  void Vote(const std::string& annotator, const std::string& person, const std::string& value) {
    const CliRun run = Tessera("vote", "--annotator " + annotator + " --person " + person +
                                           " --attribute wears_scarf --value " + value);
    ASSERT_EQ(run.status, 0) << run.err;
  }
  // wears_scarf, a lab's own attribute, has no synthetic votes or truth: these make a known queue.
  //   person_001 yes yes (agree), person_002 yes (too few), person_003 yes no unsure,
  //   person_004 yes no (tie).
  void CastRandomLabelVotes() {
    Vote("annotator_1", "tiny_person_001", "yes");
    Vote("annotator_2", "tiny_person_001", "yes");
    Vote("annotator_1", "tiny_person_002", "yes");
    Vote("annotator_1", "tiny_person_003", "yes");
    Vote("annotator_2", "tiny_person_003", "no");
    Vote("annotator_3", "tiny_person_003", "unsure");
    Vote("annotator_1", "tiny_person_004", "yes");
    Vote("annotator_2", "tiny_person_004", "no");
  }
  // Runs a command that must fail on bad input and checks the project did not change.
  CliRun ExpectUnchanged(const std::string& command, const std::string& args) {
    const std::string before = ReadFileBytes(project_);
    CliRun run = Tessera(command, args);
    EXPECT_EQ(ReadFileBytes(project_), before) << "the project file changed: " << command;
    EXPECT_FALSE(fs::exists(project_.string() + "-wal") &&
                 fs::file_size(project_.string() + "-wal") > 0)
        << "a write is pending in the WAL";
    return run;
  }
  // Votes per person and attribute in the synthetic votes.csv: yes, no, unsure counts.
  static std::map<std::pair<std::string, std::string>, std::array<int, 3>> CsvCounts() {
    std::ifstream in(*shared_ / "synth" / "votes.csv");
    std::string line;
    std::getline(in, line);  // header
    std::map<std::pair<std::string, std::string>, std::array<int, 3>> counts;
    while (std::getline(in, line)) {
      std::stringstream fields(line);
      std::string annotator, person, attribute, value;
      std::getline(fields, annotator, ',');
      std::getline(fields, person, ',');
      std::getline(fields, attribute, ',');
      std::getline(fields, value, ',');
      auto& c = counts[{person, attribute}];
      ++c[value == "yes" ? 0 : value == "no" ? 1 : 2];
    }
    return counts;
  }

  static std::unique_ptr<TempDir> shared_;
  TempDir dir_;
  fs::path project_;
};

std::unique_ptr<TempDir> CliLabels::shared_;

const nlohmann::json& Attribute(const nlohmann::json& labels, const std::string& name) {
  for (const auto& a : labels["attributes"]) {
    if (a["attribute"] == name) return a;
  }
  throw std::logic_error("no attribute " + name);
}

const nlohmann::json& PersonOf(const nlohmann::json& attribute, const std::string& code) {
  for (const auto& p : attribute["persons"]) {
    if (p["person"] == code) return p;
  }
  throw std::logic_error("no person " + code);
}

TEST_F(CliLabels, JsonHoldsEveryPersonWithVotesTruthAndAgreement) {
  const nlohmann::json labels = Json("labels");
  EXPECT_EQ(labels["min_votes"], 2);
  ASSERT_EQ(labels["attributes"].size(), 7u);  // the six defaults and wears_scarf
  const auto csv = CsvCounts();
  for (const auto& a : labels["attributes"]) {
    const std::string name = a["attribute"];
    ASSERT_EQ(a["persons"].size(), 4u) << name;
    const auto& counts = a["counts"];
    EXPECT_EQ(counts["yes"].get<int>() + counts["no"].get<int>() + counts["too_few"].get<int>() +
                  counts["tie"].get<int>(),
              4)
        << name;
    for (const auto& p : a["persons"]) {
      const auto it = csv.find({p["person"].get<std::string>(), name});
      const std::array<int, 3> expected = it == csv.end() ? std::array<int, 3>{} : it->second;
      EXPECT_EQ(p["votes"]["yes"], expected[0]) << name << " " << p["person"];
      EXPECT_EQ(p["votes"]["no"], expected[1]);
      EXPECT_EQ(p["votes"]["unsure"], expected[2]);
      EXPECT_EQ(p["basis"], name == "random_label" ? "control" : "votes");
      EXPECT_EQ(p["tie"], p["label"] == -2);
      if (name != "wears_scarf" && name != "random_label") {
        EXPECT_TRUE(p["truth"].is_number()) << name;
      }
    }
    EXPECT_TRUE(a["fleiss_kappa"].contains("value"));
    EXPECT_TRUE(a["fleiss_kappa"]["persons"].is_number());
    EXPECT_TRUE(a["krippendorff_alpha"].contains("votes"));
  }
  const auto& gender = Attribute(labels, "gender");
  const std::vector<std::string> annotators = {"annotator_1", "annotator_2", "annotator_3"};
  EXPECT_EQ(gender["fleiss_kappa"]["annotators"].get<std::vector<std::string>>(), annotators);
  ASSERT_EQ(gender["cohen_kappa"].size(), 3u);
  EXPECT_EQ(gender["cohen_kappa"][0]["a"], "annotator_1");
  EXPECT_EQ(gender["cohen_kappa"][0]["b"], "annotator_2");
  ASSERT_EQ(gender["annotation_error"].size(), 3u);
  EXPECT_EQ(gender["annotation_error"][0]["annotator"], "annotator_1");
  EXPECT_TRUE(Attribute(labels, "wears_scarf")["annotation_error"].empty());  // no truth
  EXPECT_TRUE(Attribute(labels, "wears_scarf")["fleiss_kappa"]["value"].is_null());

  const nlohmann::json only = Json("labels", "--attribute jacket --attribute gender --min-votes 3");
  EXPECT_EQ(only["min_votes"], 3);
  ASSERT_EQ(only["attributes"].size(), 2u);
  EXPECT_EQ(only["attributes"][0]["attribute"], "jacket");
}

TEST_F(CliLabels, TextListsConflictsFirstWithTheSummary) {
  CastRandomLabelVotes();
  const CliRun run = Tessera("labels", "--attribute gender,wears_scarf");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("gender: "), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("fleiss_kappa "), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("krippendorff_alpha "), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("cohen_kappa annotator_1/annotator_2 "), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("annotation error annotator_1 "), std::string::npos) << run.out;
  const std::string random = run.out.substr(run.out.find("wears_scarf: "));
  EXPECT_EQ(random.find("tiny_person_001"), std::string::npos) << "agreeing votes are not listed";
  EXPECT_NE(random.find("tiny_person_004      tie"), std::string::npos) << random;
  EXPECT_NE(random.find("3 in conflict listed, 1 others not"), std::string::npos) << random;

  const CliRun all = Tessera("labels", "--attribute wears_scarf --all");
  ASSERT_EQ(all.status, 0) << all.err;
  const auto at = [&](const std::string& code) { return all.out.find(code + " "); };
  ASSERT_NE(at("tiny_person_001"), std::string::npos) << all.out;
  EXPECT_LT(at("tiny_person_004"), at("tiny_person_001")) << all.out;  // conflicts first
  EXPECT_LT(at("tiny_person_002"), at("tiny_person_001")) << all.out;
  EXPECT_EQ(all.out.find(" truth"), std::string::npos) << "wears_scarf has no truth";
  EXPECT_NE(Tessera("labels", "--attribute gender --all").out.find(" truth"), std::string::npos);
}

TEST_F(CliLabels, ConflictQueueByEntropyAndAdjudication) {
  CastRandomLabelVotes();
  nlohmann::json queue = Json("conflicts", "--attribute wears_scarf");
  ASSERT_EQ(queue["conflicts"].size(), 3u) << queue.dump();
  EXPECT_EQ(queue["total"], 3);
  EXPECT_EQ(queue["conflicts"][0]["person"], "tiny_person_003");  // log2(3) bits
  EXPECT_EQ(queue["conflicts"][1]["person"], "tiny_person_004");  // tie, 1 bit
  EXPECT_EQ(queue["conflicts"][1]["label"], -2);
  EXPECT_EQ(queue["conflicts"][2]["person"], "tiny_person_002");  // too few, 0 bits
  EXPECT_EQ(queue["conflicts"][2]["label"], -1);
  EXPECT_EQ(Json("conflicts", "--attribute wears_scarf --limit 1")["conflicts"].size(), 1u);
  const CliRun text = Tessera("conflicts", "--attribute wears_scarf");
  EXPECT_NE(text.out.find("3 conflicts"), std::string::npos) << text.out;

  CliRun run = Tessera("adjudicate",
                       "--person tiny_person_003 --attribute wears_scarf --value no "
                       "--adjudicator judge --note 'looked again'");
  ASSERT_EQ(run.status, 0) << run.err;
  queue = Json("conflicts", "--attribute wears_scarf");
  ASSERT_EQ(queue["conflicts"].size(), 2u);
  EXPECT_EQ(queue["conflicts"][0]["person"], "tiny_person_004");
  const auto labels = Json("labels", "--attribute wears_scarf");
  const auto& p3 = PersonOf(labels["attributes"][0], "tiny_person_003");
  EXPECT_EQ(p3["label"], 0);
  EXPECT_EQ(p3["basis"], "adjudication");
  EXPECT_EQ(p3["decided_by"], "judge");
  EXPECT_EQ(p3["votes"]["unsure"], 1);  // the adjudication is no vote
  EXPECT_EQ(p3["conflict"], true);

  run =
      Tessera("adjudicate",
              "--person tiny_person_003 --attribute wears_scarf --value none --adjudicator judge");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("withdrawn"), std::string::npos) << run.out;
  EXPECT_EQ(Json("conflicts", "--attribute wears_scarf")["total"], 3);
}

TEST_F(CliLabels, BadInputIsOneLineAndChangesNothing) {
  ExpectInputError(ExpectUnchanged("adjudicate",
                                   "--person nobody --attribute gender --value yes "
                                   "--adjudicator judge"),
                   "nobody");
  ExpectInputError(ExpectUnchanged("adjudicate",
                                   "--person tiny_person_001 --attribute hat --value yes "
                                   "--adjudicator judge"),
                   "hat");
  ExpectInputError(ExpectUnchanged("adjudicate",
                                   "--person tiny_person_001 --attribute gender --value maybe "
                                   "--adjudicator judge"),
                   "--value");
  ExpectInputError(ExpectUnchanged("adjudicate", "--person tiny_person_001 --attribute gender"),
                   "--value");
  ExpectInputError(ExpectUnchanged("labels", "--attribute hat"), "'hat'");
  ExpectInputError(ExpectUnchanged("labels", "--min-votes 0"), "--min-votes");
  ExpectInputError(ExpectUnchanged("conflicts", "--attribute hat"), "'hat'");
  ExpectInputError(ExpectUnchanged("conflicts", "--limit -1"), "--limit");
}

TEST(CliLabelsHelp, HelpListsTheLabelCommands) {
  const CliRun run = RunTessera("help");
  ASSERT_EQ(run.status, 0);
  for (const char* name : {"labels", "conflicts", "adjudicate"}) {
    EXPECT_NE(run.out.find(std::string("e.g. tessera ") + name), std::string::npos) << name;
  }
}

}  // namespace
}  // namespace tessera::testing
