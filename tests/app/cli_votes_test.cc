// End-to-end tests of `tessera attributes`, `persons`, `vote` and `votes`: the real binary on real
// project files; bad input is one line on stderr and leaves the project byte for byte as it was.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "io/db/project_database.h"
#include "io/fixtures/fixture_recordings.h"
#include "tests/app/cli_runner.h"
#include "tests/support/test_support.h"

namespace tessera::testing {
namespace {

namespace fs = std::filesystem;

class CliVotes : public ::testing::Test {
 protected:
  void SetUp() override {
    project_ = dir_ / "lab.db";
    ASSERT_EQ(RunTessera("init '" + project_.string() + "'").status, 0);
  }
  // Imports the Tessera fixture: persons fixture_001 and fixture_002, one track each.
  void ImportFixture() {
    WriteTesseraFixture(dir_ / "tess", 3);
    const CliRun run = Tessera("import", "'" + (dir_ / "tess").string() + "'");
    ASSERT_EQ(run.status, 0) << run.err;
  }
  CliRun Tessera(const std::string& command, const std::string& args) {
    return RunTessera(command + " --project '" + project_.string() + "' " + args);
  }
  nlohmann::json Json(const std::string& command, const std::string& args = "") {
    const CliRun run = Tessera(command, "--json " + args);
    EXPECT_EQ(run.status, 0) << run.err;
    return nlohmann::json::parse(run.out);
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
  fs::path WriteCsv(const std::string& name, const std::string& body) {
    const fs::path path = dir_ / name;
    WriteFileBytes(path, "annotator,person,attribute,value\n" + body);
    return path;
  }
  std::string Quoted(const fs::path& path) { return "'" + path.string() + "'"; }

  TempDir dir_;
  fs::path project_;
};

TEST_F(CliVotes, VoteSetsChangesAndWithdrawsWithHistory) {
  ImportFixture();
  const std::string vote = "--annotator ann --person fixture_001 --attribute gender --value ";
  CliRun run = Tessera("vote", vote + "yes");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.out, "fixture_001 gender: ann voted yes\n");
  run = Tessera("vote", vote + "yes");
  EXPECT_EQ(run.out, "fixture_001 gender: ann voted yes already; unchanged\n");
  run = Tessera("vote", vote + "no");
  EXPECT_EQ(run.out, "fixture_001 gender: ann voted no (was yes)\n");
  run = Tessera("vote", vote + "none");
  EXPECT_EQ(run.out, "fixture_001 gender: ann withdrew the vote (was no)\n");
  run = Tessera("vote", vote + "none");
  EXPECT_EQ(run.out, "fixture_001 gender: ann had no vote; nothing to withdraw\n");
  const nlohmann::json json = Json("vote", vote + "unsure");
  EXPECT_EQ(json["set"], 1);
  EXPECT_EQ(json["was"], "none");
  EXPECT_EQ(json["value"], "unsure");

  const auto db = ProjectDatabase::Open(project_, ProjectDatabase::Access::kRead);
  const auto history = db.VoteHistory("fixture_001");
  ASSERT_EQ(history.size(), 4u);  // yes, yes -> no, no -> withdrawn, unsure
  EXPECT_FALSE(history[0].old_value);
  EXPECT_EQ(history[1].old_value, VoteValue::kYes);
  EXPECT_EQ(history[1].new_value, VoteValue::kNo);
  EXPECT_FALSE(history[2].new_value);
  EXPECT_EQ(history[3].new_value, VoteValue::kUnsure);
  for (const VoteChange& change : history) {
    EXPECT_EQ(change.annotator, "ann");
    ASSERT_EQ(change.changed_at.size(), 24u) << change.changed_at;  // 2024-05-01T12:00:00.000Z
    EXPECT_EQ(change.changed_at[10], 'T');
    EXPECT_EQ(change.changed_at.back(), 'Z');
  }
  EXPECT_LE(history[0].changed_at, history[3].changed_at);
}

TEST_F(CliVotes, VoteRefusesBadInputAndLeavesTheProject) {
  ImportFixture();
  ExpectInputError(ExpectUnchanged("vote",
                                   "--annotator new --person ghost --attribute gender "
                                   "--value yes"),
                   "lab.db: there is no person 'ghost' in the project");
  ExpectInputError(ExpectUnchanged("vote",
                                   "--annotator new --person fixture_001 --attribute "
                                   "colour --value yes"),
                   "there is no attribute 'colour'");
  ExpectInputError(ExpectUnchanged("vote",
                                   "--annotator new --person fixture_001 --attribute "
                                   "gender --value maybe"),
                   "--value: 'maybe' is not yes, no, unsure or none");
  ExpectInputError(ExpectUnchanged("vote", "--person fixture_001 --attribute gender --value yes"),
                   "--annotator");
  EXPECT_EQ(Json("info")["counts"]["annotators"], 0);
}

// The generator's votes.csv of a full tiny run, imported beside its recordings; exported and
// imported again it changes nothing.
TEST_F(CliVotes, ImportsTheGeneratorsVotesAndRoundTrips) {
  const fs::path out = dir_ / "synth";
  const CliRun synth = RunTessera("synth --config " + Quoted(SourcePath("sample_data/tiny.json")) +
                                  " --out " + Quoted(out));
  ASSERT_EQ(synth.status, 0) << synth.err;
  const CliRun import = Tessera("import", Quoted(out) + "/recordings/*");
  ASSERT_EQ(import.status, 0) << import.err;
  const int lines = Lines(ReadFileBytes(out / "votes.csv")) - 1;
  ASSERT_GT(lines, 20);

  const nlohmann::json counts = Json("votes import", Quoted(out / "votes.csv"));
  EXPECT_EQ(counts["lines"], lines);
  EXPECT_EQ(counts["set"], lines);
  EXPECT_EQ(counts["changed"], 0);
  EXPECT_TRUE(counts["skipped"].empty());
  EXPECT_EQ(Json("info")["counts"]["votes"], lines);
  EXPECT_EQ(Json("info")["counts"]["annotators"], 3);
  const nlohmann::json persons = Json("persons list");
  ASSERT_EQ(persons["persons"].size(), 4u);
  EXPECT_GT(persons["persons"][0]["votes"], 0);

  const CliRun exported = Tessera("votes export", Quoted(dir_ / "export.csv"));
  ASSERT_EQ(exported.status, 0) << exported.err;
  EXPECT_EQ(exported.out, "wrote " + std::to_string(lines) + " votes to " +
                              (dir_ / "export.csv").string() + "\n");
  // The same votes, in the project's order.
  auto sorted_lines = [](const std::string& text) {
    std::vector<std::string> result;
    size_t start = text.find('\n') + 1;
    for (size_t end; (end = text.find('\n', start)) != std::string::npos; start = end + 1) {
      result.push_back(text.substr(start, end - start));
    }
    std::sort(result.begin(), result.end());
    return result;
  };
  EXPECT_EQ(sorted_lines(ReadFileBytes(dir_ / "export.csv")),
            sorted_lines(ReadFileBytes(out / "votes.csv")));
  const CliRun again = Tessera("votes import", Quoted(dir_ / "export.csv"));
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(
      again.out.find(": 0 set, 0 changed, 0 withdrawn, " + std::to_string(lines) + " unchanged"),
      std::string::npos)
      << again.out;
}

TEST_F(CliVotes, ImportChangesAndWithdrawsAndCountsThem) {
  ImportFixture();
  ASSERT_EQ(Tessera("votes import", Quoted(WriteCsv("a.csv",
                                                    "ann,fixture_001,gender,yes\n"
                                                    "ann,fixture_002,gender,no\n")))
                .status,
            0);
  const CliRun run = Tessera("votes import", Quoted(WriteCsv("b.csv",
                                                             "ann,fixture_001,gender,no\n"
                                                             "ann,fixture_002,gender,none\n"
                                                             "bob,fixture_002,jacket,unsure\n"
                                                             "bob,fixture_002,gender,none\n")));
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.out, "4 votes read from " + (dir_ / "b.csv").string() +
                         ": 1 set, 1 changed, 1 withdrawn, 1 unchanged\n");
  EXPECT_TRUE(run.err.empty()) << run.err;
  const auto db = ProjectDatabase::Open(project_, ProjectDatabase::Access::kRead);
  EXPECT_EQ(db.VoteHistory("fixture_002").size(), 3u);  // set, withdrawn, bob's jacket
}

TEST_F(CliVotes, BadCsvLinesAreRefusedWithTheirNumberAndNothingIsImported) {
  ImportFixture();
  const fs::path bad = WriteCsv("bad.csv",
                                "ann,fixture_001,gender,yes\n"
                                "ann,fixture_001,long_hair\n"
                                "ann,fixture_002,gender,perhaps\n"
                                "ann,fixture_002,jacket,no\n");
  ExpectInputError(
      ExpectUnchanged("votes import", Quoted(bad)),
      "bad.csv: line 3: expected 4 fields (annotator,person,attribute,value), found 3");
  ExpectInputError(ExpectUnchanged("votes import", Quoted(WriteCsv("ghost.csv",
                                                                   "ann,fixture_001,gender,yes\n"
                                                                   "ann,fixture_001,jacket,no\n"
                                                                   "ann,ghost,gender,yes\n"))),
                   "ghost.csv: line 4: there is no person 'ghost' in the project");
  ExpectInputError(
      ExpectUnchanged("votes import", Quoted(WriteCsv("attr.csv", "ann,fixture_001,colour,yes\n"))),
      "attr.csv: line 2: there is no attribute 'colour' in the project");
  WriteFileBytes(dir_ / "header.csv", "annotator;person;attribute;value\n");
  ExpectInputError(ExpectUnchanged("votes import", Quoted(dir_ / "header.csv")),
                   "header.csv: line 1: the header must be 'annotator,person,attribute,value'");
  ExpectInputError(ExpectUnchanged("votes import", Quoted(dir_ / "none.csv")),
                   "none.csv: no such file");
  // Skipping bad lines does not skip unknown persons: the file names one that is not there.
  ExpectInputError(
      ExpectUnchanged("votes import", Quoted(dir_ / "ghost.csv") + " --skip-bad-lines"),
      "ghost.csv: line 4: there is no person 'ghost'");
  EXPECT_EQ(Json("info")["counts"]["votes"], 0);
  EXPECT_EQ(Json("info")["counts"]["annotators"], 0);

  // With --skip-bad-lines: a warning per skipped line on stderr, the rest imported.
  const CliRun run = Tessera("votes import", Quoted(bad) + " --skip-bad-lines");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.err,
            "tessera: warning: " + bad.string() +
                ": line 3: expected 4 fields (annotator,person,attribute,value), found 3 "
                "(skipped)\n"
                "tessera: warning: " +
                bad.string() +
                ": line 4: the value 'perhaps' is not yes, no, unsure or none (skipped)\n");
  EXPECT_NE(run.out.find("2 set"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("2 bad lines skipped"), std::string::npos) << run.out;
  EXPECT_EQ(Json("info")["counts"]["votes"], 2);
}

TEST_F(CliVotes, ExportRefusesAnExistingFileUnlessForced) {
  ImportFixture();
  ASSERT_EQ(
      Tessera("vote", "--annotator ann --person fixture_002 --attribute jacket --value no").status,
      0);
  WriteFileBytes(dir_ / "taken.csv", "keep me\n");
  ExpectInputError(Tessera("votes export", Quoted(dir_ / "taken.csv")),
                   "taken.csv: exists already (give --force to replace it)");
  EXPECT_EQ(ReadFileBytes(dir_ / "taken.csv"), "keep me\n");
  ExpectInputError(Tessera("votes export", Quoted(dir_ / "nowhere" / "v.csv")), "does not exist");
  const CliRun forced = Tessera("votes export", Quoted(dir_ / "taken.csv") + " --force");
  ASSERT_EQ(forced.status, 0) << forced.err;
  EXPECT_EQ(ReadFileBytes(dir_ / "taken.csv"),
            "annotator,person,attribute,value\nann,fixture_002,jacket,no\n");
}

TEST_F(CliVotes, AttributesListAndAdd) {
  nlohmann::json list = Json("attributes list");
  ASSERT_EQ(list["attributes"].size(), 6u);
  EXPECT_EQ(list["attributes"][0]["name"], "gender");
  EXPECT_EQ(list["attributes"][5]["name"], "random_label");
  const CliRun add = Tessera("attributes add", "wears_glasses --description 'glasses on the face'");
  ASSERT_EQ(add.status, 0) << add.err;
  EXPECT_EQ(add.out, "added attribute wears_glasses\n");
  list = Json("attributes list");
  ASSERT_EQ(list["attributes"].size(), 7u);
  EXPECT_EQ(list["attributes"][6]["description"], "glasses on the face");
  const CliRun text = Tessera("attributes list", "");
  EXPECT_NE(text.out.find("wears_glasses    glasses on the face"), std::string::npos) << text.out;

  ExpectInputError(ExpectUnchanged("attributes add", "wears_glasses --description again"),
                   "there is an attribute 'wears_glasses' already");
  ExpectInputError(ExpectUnchanged("attributes add", "Has-Hat --description x"),
                   "attribute name 'Has-Hat' must be");
  ExpectInputError(ExpectUnchanged("attributes add", "hat"), "--description");
  ExpectInputError(RunTessera("attributes --project '" + project_.string() + "'"), "");
}

TEST_F(CliVotes, PersonsListTracksAssignRenameMergeSubject) {
  ImportFixture();
  nlohmann::json persons = Json("persons list");
  ASSERT_EQ(persons["persons"].size(), 2u);
  EXPECT_EQ(persons["persons"][0]["code"], "fixture_001");
  EXPECT_EQ(persons["persons"][0]["subject"], "fixture_001");
  EXPECT_EQ(persons["persons"][0]["dataset"], "tessera_fixture");
  EXPECT_EQ(persons["persons"][0]["tracks"], 1);
  EXPECT_EQ(persons["persons"][0]["detections"], 3);
  const nlohmann::json tracks = Json("persons tracks", "--recording 1");
  ASSERT_EQ(tracks["tracks"].size(), 2u);
  const std::string track = tracks["tracks"][1]["track"];
  EXPECT_EQ(tracks["tracks"][1]["person"], "fixture_002");
  EXPECT_EQ(tracks["tracks"][1]["source"], "ground_truth");
  const CliRun table = Tessera("persons list", "");
  EXPECT_NE(table.out.find("fixture_002"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("2 persons"), std::string::npos) << table.out;

  // Assign fixture_002's track to a new person by hand.
  CliRun run = Tessera("persons assign", "--recording 1 --track " + track + " --person guest_1");
  ASSERT_EQ(run.status, 0) << run.err;
  persons = Json("persons list");
  ASSERT_EQ(persons["persons"].size(), 3u);
  EXPECT_EQ(persons["persons"][2]["code"], "guest_1");
  EXPECT_EQ(persons["persons"][2]["dataset"], "manual");
  EXPECT_EQ(persons["persons"][2]["detections"], 3);
  EXPECT_EQ(persons["persons"][1]["detections"], 0);
  ExpectInputError(ExpectUnchanged("persons assign", "--recording 9 --track x --person y"),
                   "there is no recording 9");
  ExpectInputError(ExpectUnchanged("persons assign", "--recording 1 --track nope --person y"),
                   "recording 1 has no track 'nope'");
  ExpectInputError(ExpectUnchanged("persons tracks", "--recording 5"), "no recording 5");

  // Rename, refusing a taken code.
  run = Tessera("persons rename", "guest_1 fixture_003");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.out, "renamed guest_1 to fixture_003\n");
  ExpectInputError(ExpectUnchanged("persons rename", "fixture_003 fixture_001"),
                   "there is a person 'fixture_001' already");
  ExpectInputError(ExpectUnchanged("persons rename", "ghost x"), "no person 'ghost'");

  // Merge: fixture_002 (labels, no track now) into fixture_003 (the track, no labels).
  run = Tessera("vote", "--annotator ann --person fixture_002 --attribute jacket --value yes");
  ASSERT_EQ(run.status, 0) << run.err;
  run = Tessera("persons merge", "fixture_003 fixture_002");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.out, "merged fixture_002 into fixture_003\n");
  persons = Json("persons list");
  ASSERT_EQ(persons["persons"].size(), 2u);
  EXPECT_EQ(persons["persons"][1]["code"], "fixture_003");
  EXPECT_EQ(persons["persons"][1]["votes"], 1);
  EXPECT_EQ(persons["persons"][1]["detections"], 3);
  // The fixture's true attributes differ (gender 1 and 0): refused, nothing changed.
  ExpectInputError(ExpectUnchanged("persons merge", "fixture_001 fixture_003"),
                   "the true attribute gender is 1 for 'fixture_001' but 0 for 'fixture_003'");
  ExpectInputError(ExpectUnchanged("persons merge", "fixture_001 fixture_001"), "itself");

  // Subject: fixture_003 is the same human as fixture_001, in other clothes.
  run = Tessera("persons subject", "fixture_003 fixture_001");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(Json("info")["counts"]["subjects"], 1);
  ExpectInputError(ExpectUnchanged("persons subject", "ghost s1"), "no person 'ghost'");
  ExpectInputError(ExpectUnchanged("persons subject", "fixture_001 ''"), "cannot be empty");
}

TEST(CliVotesHelp, HelpListsTheNewCommandsWithExamples) {
  const CliRun run = RunTessera("help");
  ASSERT_EQ(run.status, 0);
  for (const char* name : {"attributes list", "attributes add", "persons list", "persons tracks",
                           "persons assign", "persons rename", "persons merge", "persons subject",
                           "vote", "votes import", "votes export"}) {
    EXPECT_NE(run.out.find(std::string("  ") + name + " "), std::string::npos) << name;
    EXPECT_NE(run.out.find(std::string("e.g. tessera ") + name + " "), std::string::npos) << name;
  }
}

}  // namespace
}  // namespace tessera::testing
