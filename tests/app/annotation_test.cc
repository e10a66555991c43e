// The Annotate view's data (app/jobs/annotation.h, docs/studio.md): the voted attributes, the
// person queue and its filters, one person's votes, the gallery.
#include "app/jobs/annotation.h"

#include <gtest/gtest.h>

#include "app/jobs/import_job.h"
#include "app/jobs/votes_job.h"
#include "core/util/error.h"
#include "io/fixtures/fixture_recordings.h"
#include "tests/support/test_support.h"

namespace tessera {
namespace {

class AnnotationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    project_ = dir_ / "p.db";
    ProjectDatabase::Create(project_);
    WriteTesseraFixture(dir_ / "tess", 4);
    ImportOptions import;
    import.project = project_;
    import.paths = {dir_ / "tess"};
    NullProgress progress;
    RunImport(import, progress);
  }
  void Vote(const std::string& who, const std::string& person, const std::string& attribute,
            std::optional<VoteValue> value) {
    CastVote(project_, {who, person, attribute, value});
  }
  ProjectDatabase Db() const {
    return ProjectDatabase::Open(project_, ProjectDatabase::Access::kRead);
  }
  testing::TempDir dir_;
  std::filesystem::path project_;
};

TEST_F(AnnotationTest, TheControlAttributeIsNotVotedOn) {
  const auto db = Db();
  const std::vector<AttributeRow> voted = VotedAttributes(db);
  ASSERT_EQ(voted.size() + 1, db.Attributes().size());
  for (size_t i = 0; i < voted.size(); ++i) EXPECT_EQ(voted[i].name, db.Attributes()[i].name);
  for (const AttributeRow& a : voted) EXPECT_NE(a.name, "random_label");
}

TEST_F(AnnotationTest, TheQueueFiltersByMyVotesAndConflicts) {
  const auto persons = Db().Persons();
  ASSERT_GE(persons.size(), 2u);
  const std::string first = persons[0].code, second = persons[1].code;
  for (const AttributeRow& a : VotedAttributes(Db())) Vote("alice", first, a.name, VoteValue::kYes);
  Vote("bob", second, "gender", VoteValue::kYes);
  Vote("carol", second, "gender", VoteValue::kNo);

  QueueOptions options;
  options.annotator = "alice";
  const auto all = AnnotationQueue(Db(), options);
  ASSERT_EQ(all.size(), persons.size());
  EXPECT_EQ(all[0].person, first);
  EXPECT_EQ(all[0].my_votes, static_cast<int>(VotedAttributes(Db()).size()));

  options.filter = QueueFilter::kNotVotedByMe;
  const auto open = AnnotationQueue(Db(), options);
  EXPECT_EQ(open.size(), persons.size() - 1);
  for (const QueueEntry& e : open) EXPECT_NE(e.person, first);

  options.filter = QueueFilter::kInConflict;
  const auto conflicts = AnnotationQueue(Db(), options);
  ASSERT_EQ(conflicts.size(), 1u);
  EXPECT_EQ(conflicts[0].person, second);
  EXPECT_EQ(conflicts[0].conflicts, 1);
}

TEST_F(AnnotationTest, APersonsVotesAreMineAndEverybodys) {
  const std::string person = Db().Persons()[0].code;
  Vote("alice", person, "gender", VoteValue::kNo);
  Vote("bob", person, "gender", VoteValue::kNo);
  Vote("bob", person, "jacket", VoteValue::kUnsure);
  const auto votes = PersonVotes(Db(), person, "alice");
  ASSERT_EQ(votes.size(), VotedAttributes(Db()).size());
  const auto& gender = votes[0];
  ASSERT_EQ(gender.attribute.name, "gender");
  EXPECT_EQ(gender.mine, VoteValue::kNo);
  EXPECT_EQ(gender.all.no, 2);
  EXPECT_EQ(gender.label, 0);
  EXPECT_FALSE(gender.conflict);
  for (const AttributeVotes& a : votes) {
    if (a.attribute.name != "jacket") continue;
    EXPECT_FALSE(a.mine.has_value());
    EXPECT_EQ(a.all.unsure, 1);
  }
  EXPECT_THROW(PersonVotes(Db(), "nobody", "alice"), InputError);
}

TEST_F(AnnotationTest, TheGalleryCutsThePersonOutOfItsFrames) {
  const auto db = Db();
  const std::string person = db.Persons()[0].code;
  const auto crops = PersonGallery(db, person, 3);
  ASSERT_FALSE(crops.empty());
  EXPECT_LE(crops.size(), 3u);
  const RecordingRow recording = db.Recording(crops[0].recording_id);
  for (const PersonCrop& c : crops) {
    EXPECT_EQ(c.image.type(), CV_8UC3);
    EXPECT_LT(c.image.cols, recording.intrinsics->width);  // the box, not the frame
    EXPECT_GT(c.image.rows, 0);
  }
  EXPECT_TRUE(PersonGallery(db, person, 0).empty());
}

}  // namespace
}  // namespace tessera
