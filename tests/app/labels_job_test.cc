#include "app/jobs/labels_job.h"

#include <gtest/gtest.h>

#include "app/jobs/import_job.h"
#include "core/labels/label_rule.h"
#include "core/util/error.h"
#include "io/db/project_database.h"
#include "io/db/sqlite_handle.h"
#include "io/fixtures/fixture_recordings.h"
#include "tests/support/test_support.h"

namespace tessera {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

// The Tessera fixture (persons fixture_001 and fixture_002) with votes of ann and bob.
class LabelsJobTest : public ::testing::Test {
 protected:
  void SetUp() override {
    project_ = dir_ / "p.db";
    ProjectDatabase::Create(project_);
    WriteTesseraFixture(dir_ / "tess", 2);
    ImportOptions import;
    import.project = project_;
    import.paths = {dir_ / "tess"};
    NullProgress progress;
    RunImport(import, progress);
    auto db = ProjectDatabase::Open(project_, ProjectDatabase::Access::kWrite);
    db.AddAnnotator("ann");
    db.AddAnnotator("bob");
    db.SetVote("fixture_001", "gender", "ann", VoteValue::kYes);
    db.SetVote("fixture_001", "gender", "bob", VoteValue::kYes);
    db.SetVote("fixture_002", "gender", "ann", VoteValue::kYes);
    db.SetVote("fixture_002", "gender", "bob", VoteValue::kNo);
    db.SetVote("fixture_002", "jacket", "bob", VoteValue::kUnsure);
  }
  // Reference labels come with imported recordings (SRL); set them directly here.
  void Sql(const std::string& sql) {
    auto db = ProjectDatabase::Open(project_, ProjectDatabase::Access::kWrite);
    sqlite::Exec(db.handle(), sql);
  }
  TempDir dir_;
  fs::path project_;
};

TEST_F(LabelsJobTest, InputsFollowTheProject) {
  const auto db = ProjectDatabase::Open(project_, ProjectDatabase::Access::kRead);
  const LabelInputs all = LoadLabelInputs(db, {});
  std::vector<std::string> attributes;
  for (const auto& a : db.Attributes()) attributes.push_back(a.name);
  EXPECT_EQ(all.attributes, attributes);
  const std::vector<std::string> persons = {"fixture_001", "fixture_002"};
  EXPECT_EQ(all.persons, persons);
  EXPECT_EQ(all.votes.size(), 5u);
  EXPECT_EQ(all.min_votes, 2);

  const LabelInputs gender = LoadLabelInputs(db, {"gender", "gender"}, 3);
  ASSERT_EQ(gender.attributes, std::vector<std::string>{"gender"});
  EXPECT_EQ(gender.min_votes, 3);
  ASSERT_EQ(gender.votes.size(), 4u);  // the jacket vote is left out
  EXPECT_EQ(gender.votes[3].person, "fixture_002");
  EXPECT_EQ(gender.votes[3].annotator, "bob");
  EXPECT_EQ(gender.votes[3].value, kVoteNo);

  try {
    LoadLabelInputs(db, {"gender", "hat"});
    ADD_FAILURE() << "an unknown attribute was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "--attribute");
    EXPECT_NE(std::string(e.what()).find("'hat'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LoadLabelInputs(db, {}, 0), InputError);
}

TEST_F(LabelsJobTest, LabelsCombineVotesDecisionsAndTruth) {
  {
    auto db = ProjectDatabase::Open(project_, ProjectDatabase::Access::kWrite);
    db.Adjudicate("fixture_002", "gender", 0, "judge", "");
  }
  Sql(R"sql(
    INSERT INTO reference_labels (person_id, attribute_id, value, source)
      SELECT p.id, t.id, 0, 'srl' FROM persons p, attributes t
      WHERE p.code = 'fixture_001' AND t.name = 'gender';)sql");
  const auto db = ProjectDatabase::Open(project_, ProjectDatabase::Access::kRead);
  const auto labels = ComputeProjectLabels(db, {"gender", "jacket"});
  ASSERT_EQ(labels.size(), 2u);
  const AttributeLabels& gender = labels[0];
  ASSERT_EQ(gender.persons.size(), 2u);
  const PersonLabel& p1 = gender.persons[0];
  EXPECT_EQ(p1.label, kLabelNo);  // the reference label stands against two yes votes
  EXPECT_EQ(p1.vote_label, kLabelYes);
  EXPECT_EQ(p1.basis, LabelBasis::kReference);
  EXPECT_EQ(p1.decided_by, "srl");
  EXPECT_EQ(p1.truth, 1);
  const PersonLabel& p2 = gender.persons[1];
  EXPECT_EQ(p2.label, kLabelNo);
  EXPECT_EQ(p2.vote_label, kLabelTie);
  EXPECT_EQ(p2.basis, LabelBasis::kAdjudication);
  EXPECT_EQ(p2.decided_by, "judge");
  // The votes on decided persons still count: ann yes yes, bob yes no; Po = 1/2, Pe = 1/2.
  ASSERT_EQ(gender.agreement.cohen_kappa.size(), 1u);
  EXPECT_EQ(gender.agreement.cohen_kappa[0].persons, 2);
  EXPECT_NEAR(*gender.agreement.cohen_kappa[0].kappa, 0.0, 1e-12);
  EXPECT_EQ(gender.agreement.fleiss_persons, 2);
  ASSERT_EQ(gender.errors.size(), 2u);
  // Against the fixture's true genders (fixture_001 yes, fixture_002 no).
  EXPECT_EQ(p2.truth, 0);
  EXPECT_EQ(gender.errors[0].annotator, "ann");
  EXPECT_EQ(gender.errors[0].rated, 2);
  EXPECT_EQ(gender.errors[0].wrong, 1);
  EXPECT_EQ(gender.errors[1].annotator, "bob");
  EXPECT_EQ(gender.errors[1].wrong, 0);
  // The judge is an annotator of the project but cast no vote.
  const std::vector<std::string> raters = {"ann", "bob"};
  EXPECT_EQ(gender.agreement.annotators, raters);
  // The tie is adjudicated; jacket has an unsure vote only, too few to decide.
  const auto queue = ConflictQueue(labels);
  ASSERT_EQ(queue.size(), 1u);
  EXPECT_EQ(queue[0].attribute, "jacket");
  EXPECT_EQ(queue[0].person, "fixture_002");
  EXPECT_EQ(labels[1].persons[1].counts.unsure, 1);
  EXPECT_TRUE(labels[1].errors.empty());
}

}  // namespace
}  // namespace tessera
