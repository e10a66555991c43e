#include <gtest/gtest.h>

#include "core/util/error.h"
#include "io/db/project_database.h"
#include "io/db/sqlite_handle.h"
#include "tests/io/db/db_test_util.h"
#include "tests/support/test_support.h"

namespace tessera {
namespace {

using testing::TempDir;

class Labels : public ::testing::Test {
 protected:
  void SetUp() override {
    ProjectDatabase::Create(path_);
    auto db = ProjectDatabase::Open(path_, ProjectDatabase::Access::kWrite);
    RecordingIndex index = testing::MakeIndex(dir_ / "rec", "lab", 1, {"p1", "p2", "p3"});
    index.reference_source = "srl_groundtruth";
    index.reference_labels = {{"p1", "gender", 1}, {"p2", "long_hair", 0}};
    index.true_attributes = {{"p3", "jacket", 1}, {"p1", "gender", 0}};
    db.AddRecording(index, {});
  }

  int64_t Count(const ProjectDatabase& db, const std::string& table) {
    sqlite::Statement count(db.handle(), "SELECT count(*) FROM " + table);
    count.Step();
    return count.Int(0);
  }

  TempDir dir_;
  std::filesystem::path path_ = dir_ / "project.db";
};

TEST_F(Labels, AdjudicateDecidesChangesAndWithdraws) {
  auto db = ProjectDatabase::Open(path_, ProjectDatabase::Access::kWrite);
  EXPECT_TRUE(db.Adjudicate("p2", "gender", 1, "judge", "clearly male"));
  EXPECT_TRUE(db.Adjudicate("p1", "jacket", 0, "judge", ""));
  auto decisions = db.Adjudications();
  ASSERT_EQ(decisions.size(), 2u);
  EXPECT_EQ(decisions[0].person_code, "p1");  // ordered by person code
  EXPECT_EQ(decisions[0].attribute, "jacket");
  EXPECT_EQ(decisions[0].value, 0);
  EXPECT_EQ(decisions[1].person_code, "p2");
  EXPECT_EQ(decisions[1].value, 1);
  EXPECT_EQ(decisions[1].source, "judge");
  EXPECT_EQ(decisions[1].note, "clearly male");
  EXPECT_FALSE(decisions[1].decided_at.empty());

  // A second decision replaces the first (one per person and attribute).
  EXPECT_TRUE(db.Adjudicate("p2", "gender", 0, "chief", "on a second look"));
  decisions = db.Adjudications();
  ASSERT_EQ(decisions.size(), 2u);
  EXPECT_EQ(decisions[1].value, 0);
  EXPECT_EQ(decisions[1].source, "chief");
  EXPECT_EQ(decisions[1].note, "on a second look");

  EXPECT_TRUE(db.Adjudicate("p2", "gender", std::nullopt, "chief", ""));
  EXPECT_FALSE(db.Adjudicate("p2", "gender", std::nullopt, "chief", ""));
  ASSERT_EQ(db.Adjudications().size(), 1u);
}

TEST_F(Labels, AdjudicatorIsAnAnnotatorButTheDecisionIsNoVote) {
  auto db = ProjectDatabase::Open(path_, ProjectDatabase::Access::kWrite);
  db.AddAnnotator("ann");
  db.Adjudicate("p1", "gender", 1, "judge", "");
  db.Adjudicate("p2", "gender", 1, "judge", "");
  db.Adjudicate("p3", "gender", 1, "ann", "");
  EXPECT_EQ(db.Summary().annotators, 2);  // judge created once, ann reused
  EXPECT_EQ(db.Summary().votes, 0);
  EXPECT_EQ(Count(db, "vote_history"), 0);
}

TEST_F(Labels, BadAdjudicationsChangeNothing) {
  auto db = ProjectDatabase::Open(path_, ProjectDatabase::Access::kWrite);
  EXPECT_THROW(db.Adjudicate("nobody", "gender", 1, "judge", ""), InputError);
  EXPECT_THROW(db.Adjudicate("p1", "no_such", 1, "judge", ""), InputError);
  EXPECT_THROW(db.Adjudicate("p1", "gender", 2, "judge", ""), InputError);
  EXPECT_THROW(db.Adjudicate("p1", "gender", 1, "", ""), InputError);
  try {
    db.Adjudicate("nobody", "gender", 1, "judge", "");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nobody"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(db.Adjudications().empty());
  EXPECT_EQ(db.Summary().annotators, 0);  // the adjudicator of a refused decision is not kept
}

TEST_F(Labels, ReferenceLabelsAndGroundTruthAreRead) {
  const auto db = ProjectDatabase::Open(path_, ProjectDatabase::Access::kRead);
  const auto reference = db.ReferenceLabels();
  ASSERT_EQ(reference.size(), 2u);
  EXPECT_EQ(reference[0].person_code, "p1");
  EXPECT_EQ(reference[0].attribute, "gender");
  EXPECT_EQ(reference[0].value, 1);
  EXPECT_EQ(reference[0].source, "srl_groundtruth");
  EXPECT_EQ(reference[1].person_code, "p2");
  EXPECT_EQ(reference[1].attribute, "long_hair");
  EXPECT_EQ(reference[1].value, 0);

  const auto truth = db.GroundTruthAttributes();
  ASSERT_EQ(truth.size(), 2u);
  EXPECT_EQ(truth[0].person_code, "p1");
  EXPECT_EQ(truth[0].attribute, "gender");
  EXPECT_EQ(truth[0].value, 0);
  EXPECT_EQ(truth[1].person_code, "p3");
  EXPECT_EQ(truth[1].attribute, "jacket");
  EXPECT_EQ(truth[1].value, 1);
  EXPECT_TRUE(truth[1].source.empty());
}

}  // namespace
}  // namespace tessera
