#include "app/jobs/votes_job.h"

#include <gtest/gtest.h>

#include "app/jobs/import_job.h"
#include "core/util/error.h"
#include "io/db/project_database.h"
#include "io/fixtures/fixture_recordings.h"
#include "tests/support/test_support.h"

namespace tessera {
namespace {

namespace fs = std::filesystem;
using testing::ReadFileBytes;
using testing::TempDir;

class VotesJobTest : public ::testing::Test {
 protected:
  void SetUp() override {
    project_ = dir_ / "p.db";
    ProjectDatabase::Create(project_);
    WriteTesseraFixture(dir_ / "tess", 2);
    ImportOptions import;
    import.project = project_;
    import.paths = {dir_ / "tess"};
    RunImport(import, progress_);
  }
  VotesImportOptions Options(const std::string& body) {
    testing::WriteFileBytes(dir_ / "votes.csv", "annotator,person,attribute,value\n" + body);
    return {project_, dir_ / "votes.csv", false};
  }
  TempDir dir_;
  fs::path project_;
  NullProgress progress_;
};

TEST_F(VotesJobTest, ImportsCountsAndExports) {
  const VotesImportResult result =
      ImportVotes(Options("ann,fixture_001,gender,yes\nbob,fixture_002,jacket,none\n"), progress_);
  EXPECT_EQ(result.lines, 2);
  EXPECT_EQ(result.counts.set, 1);
  EXPECT_EQ(result.counts.unchanged, 1);
  EXPECT_EQ(ExportVotes(project_, dir_ / "out.csv"), 1);
  EXPECT_EQ(ReadFileBytes(dir_ / "out.csv"),
            "annotator,person,attribute,value\nann,fixture_001,gender,yes\n");
  EXPECT_THROW(ExportVotes(project_, dir_ / "out.csv"), InputError);
  EXPECT_EQ(ExportVotes(project_, dir_ / "out.csv", true), 1);
}

TEST_F(VotesJobTest, AnUnknownPersonNamesTheCsvLine) {
  const std::string before = ReadFileBytes(project_);
  try {
    ImportVotes(Options("ann,fixture_001,gender,yes\nann,nobody,gender,yes\n"), progress_);
    ADD_FAILURE() << "an unknown person was imported";
  } catch (const InputError& error) {
    EXPECT_EQ(error.where(), (dir_ / "votes.csv").string());
    EXPECT_STREQ(error.what(), "line 3: there is no person 'nobody' in the project");
  }
  EXPECT_EQ(ReadFileBytes(project_), before);
}

TEST_F(VotesJobTest, AStopRequestWritesNothing) {
  const std::string before = ReadFileBytes(project_);
  std::stop_source stop;
  stop.request_stop();
  EXPECT_THROW(ImportVotes(Options("ann,fixture_001,gender,yes\n"), progress_, stop.get_token()),
               Cancelled);
  EXPECT_EQ(ReadFileBytes(project_), before);
}

TEST_F(VotesJobTest, CastVoteReportsTheOldValue) {
  const VoteEdit yes{"ann", "fixture_001", "gender", VoteValue::kYes, 0};
  CastVoteResult result = CastVote(project_, yes);
  EXPECT_EQ(result.counts.set, 1);
  EXPECT_FALSE(result.old_value);
  const VoteEdit no{"ann", "fixture_001", "gender", VoteValue::kNo, 0};
  result = CastVote(project_, no);
  EXPECT_EQ(result.counts.changed, 1);
  EXPECT_EQ(result.old_value, VoteValue::kYes);
  EXPECT_THROW(CastVote(project_, {"ann", "ghost", "gender", VoteValue::kNo, 0}), InputError);
}

}  // namespace
}  // namespace tessera
