// Persons, subjects and tracks: assign, rename, merge, subject, on real project files.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include "core/util/error.h"
#include "io/db/project_database.h"
#include "io/db/sqlite_handle.h"
#include "tests/io/db/db_test_util.h"
#include "tests/support/test_support.h"

namespace tessera {
namespace {

using testing::TempDir;

const PersonStats* Find(const std::vector<PersonStats>& persons, const std::string& code) {
  for (const auto& p : persons) {
    if (p.person.code == code) return &p;
  }
  return nullptr;
}

class Persons : public ::testing::Test {
 protected:
  void SetUp() override {
    ProjectDatabase::Create(path_);
    auto db = Open();
    RecordingIndex index = testing::MakeIndex(dir_ / "rec", "lab", 3, {"p1", "p2"});
    index.reference_labels = {{"p1", "gender", 1}, {"p2", "gender", 1}, {"p2", "jacket", 0}};
    index.true_attributes = {{"p1", "long_hair", 0}, {"p2", "long_hair", 0}};
    db.AddRecording(index, {});
    db.AddRecording(testing::MakeIndex(dir_ / "rec2", "lab", 2, {"p3"}), {});
  }
  ProjectDatabase Open() { return ProjectDatabase::Open(path_, ProjectDatabase::Access::kWrite); }
  // Runs `change`, which must refuse with InputError naming `what`, and checks nothing changed.
  template <typename Change>
  void ExpectRefusedUnchanged(const Change& change, const std::string& what) {
    const std::string before = testing::ReadFileBytes(path_);
    {
      auto db = Open();
      try {
        change(db);
        ADD_FAILURE() << "no error; expected one naming " << what;
      } catch (const InputError& error) {
        EXPECT_NE(std::string(error.what()).find(what), std::string::npos) << error.what();
      }
    }
    EXPECT_EQ(testing::ReadFileBytes(path_), before);
  }

  TempDir dir_;
  std::filesystem::path path_ = dir_ / "project.db";
};

TEST_F(Persons, StatsCountTracksDetectionsAndVotes) {
  auto db = Open();
  db.AddAnnotator("ann");
  db.SetVote("p1", "gender", "ann", VoteValue::kYes);
  db.SetVote("p1", "jacket", "ann", VoteValue::kNo);
  const auto persons = db.PersonsWithStats();
  ASSERT_EQ(persons.size(), 3u);
  EXPECT_EQ(persons[0].person.code, "p1");
  EXPECT_EQ(persons[0].person.subject, "p1");
  EXPECT_EQ(persons[0].person.dataset, "lab");
  EXPECT_EQ(persons[0].tracks, 1);
  EXPECT_EQ(persons[0].detections, 3);
  EXPECT_EQ(persons[0].votes, 2);
  EXPECT_EQ(persons[2].detections, 2);
  EXPECT_EQ(persons[2].votes, 0);
}

TEST_F(Persons, TracksListsEachTrackWithItsPerson) {
  auto db = Open();
  const auto all = db.Tracks(std::nullopt);
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0].recording_id, 1);
  EXPECT_EQ(all[0].name, "p1");
  EXPECT_EQ(all[0].person_code, "p1");
  EXPECT_EQ(all[0].detections, 3);
  EXPECT_EQ(all[0].source, DetectionSource::kGroundTruth);
  const auto second = db.Tracks(2);
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(second[0].person_code, "p3");
  EXPECT_THROW(db.Tracks(9), InputError);
}

TEST_F(Persons, AssignCreatesAManualPersonAndMovesTheDetections) {
  auto db = Open();
  db.AssignTrack(1, "p2", "visitor_1");
  const auto persons = db.PersonsWithStats();
  const PersonStats* visitor = Find(persons, "visitor_1");
  ASSERT_NE(visitor, nullptr);
  EXPECT_EQ(visitor->person.subject, "visitor_1");
  EXPECT_EQ(visitor->person.dataset, "manual");
  EXPECT_EQ(visitor->person.first_recording_id, 1);
  EXPECT_EQ(visitor->tracks, 1);
  EXPECT_EQ(visitor->detections, 3);
  EXPECT_EQ(Find(persons, "p2")->detections, 0);  // p2 stays, with its labels, but no track
  const auto frames = db.Frames({});
  for (const DetectionRow& d : db.Detections(frames[0].id)) {
    if (d.track == "p2") {
      EXPECT_EQ(d.person_code, "visitor_1");
    }
  }
  // An existing person: the track joins it.
  db.AssignTrack(2, "p3", "p1");
  EXPECT_EQ(Find(db.PersonsWithStats(), "p1")->detections, 5);
  EXPECT_EQ(db.Tracks(2)[0].person_code, "p1");
}

TEST_F(Persons, AssignRefusesUnknownRecordingOrTrack) {
  ExpectRefusedUnchanged([](ProjectDatabase& db) { db.AssignTrack(7, "p1", "x"); },
                         "no recording 7");
  ExpectRefusedUnchanged([](ProjectDatabase& db) { db.AssignTrack(1, "nope", "x"); },
                         "no track 'nope'");
  ExpectRefusedUnchanged([](ProjectDatabase& db) { db.AssignTrack(1, "p1", ""); }, "empty");
  ExpectRefusedUnchanged([](ProjectDatabase& db) { db.AssignTrack(1, "p1", "a b"); }, "blanks");
}

TEST_F(Persons, RenameKeepsEverythingAndRefusesATakenCode) {
  {
    auto db = Open();
    db.AddAnnotator("ann");
    db.SetVote("p1", "gender", "ann", VoteValue::kYes);
    db.RenamePerson("p1", "person_001");
    const auto persons = db.PersonsWithStats();
    const PersonStats* renamed = Find(persons, "person_001");
    ASSERT_NE(renamed, nullptr);
    EXPECT_EQ(Find(persons, "p1"), nullptr);
    EXPECT_EQ(renamed->person.subject, "p1");  // subjects are not renamed with the person
    EXPECT_EQ(renamed->votes, 1);
    EXPECT_EQ(renamed->detections, 3);
    EXPECT_EQ(db.VoteHistory("person_001").size(), 1u);
    EXPECT_EQ(db.Tracks(1)[0].person_code, "person_001");
  }
  ExpectRefusedUnchanged([](ProjectDatabase& d) { d.RenamePerson("person_001", "p2"); },
                         "there is a person 'p2' already");
  ExpectRefusedUnchanged([](ProjectDatabase& d) { d.RenamePerson("ghost", "p9"); },
                         "no person 'ghost'");
}

TEST_F(Persons, MergeMovesEverythingAndCollapsesIdenticalRows) {
  auto db = Open();
  db.AddAnnotator("ann");
  db.AddAnnotator("bob");
  db.SetVote("p1", "gender", "ann", VoteValue::kYes);
  db.SetVote("p2", "gender", "ann", VoteValue::kYes);  // identical: collapses
  db.SetVote("p2", "jacket", "bob", VoteValue::kNo);   // moves
  sqlite::Exec(db.handle(), R"sql(
    INSERT INTO experiments (name, created_at) VALUES ('e', '2024-01-01T00:00:00Z');
    INSERT INTO predictions (experiment_id, cell, sample, attribute_id, person_id, label,
                             predicted)
      SELECT 1, 'ours/ycbcr/seq1', 0, 1, id, 1, 1 FROM persons WHERE code = 'p2';
    INSERT INTO adjudications (person_id, attribute_id, value, note, decided_at)
      SELECT id, 2, 1, 'long', '2024-01-01T00:00:00Z' FROM persons WHERE code = 'p2';)sql");
  const size_t history_before = db.VoteHistory("p1").size();

  db.MergePersons("p1", "p2");
  const auto persons = db.PersonsWithStats();
  ASSERT_EQ(persons.size(), 2u);
  EXPECT_EQ(Find(persons, "p2"), nullptr);
  const PersonStats& p1 = *Find(persons, "p1");
  EXPECT_EQ(p1.tracks, 2);
  EXPECT_EQ(p1.detections, 6);
  EXPECT_EQ(p1.votes, 2);
  const auto votes = db.Votes();
  ASSERT_EQ(votes.size(), 2u);
  EXPECT_EQ(votes[1].person_code, "p1");
  EXPECT_EQ(votes[1].attribute, "jacket");
  EXPECT_EQ(votes[1].annotator, "bob");
  EXPECT_EQ(votes[1].value, VoteValue::kNo);
  // The move is in the history: the vote cast for the kept person.
  const auto history = db.VoteHistory("p1");
  ASSERT_EQ(history.size(), history_before + 1);
  EXPECT_EQ(history.back().attribute, "jacket");
  EXPECT_FALSE(history.back().old_value);
  // Labels: identical gender reference labels collapse, the jacket one moves.
  EXPECT_EQ(testing::CountRows(db.handle(), "SELECT count(*) FROM reference_labels"), 2);
  EXPECT_EQ(
      testing::CountRows(db.handle(), "SELECT count(*) FROM reference_labels WHERE person_id = 1"),
      2);
  EXPECT_EQ(testing::CountRows(db.handle(), "SELECT count(*) FROM ground_truth_attributes"), 1);
  EXPECT_EQ(
      testing::CountRows(db.handle(), "SELECT count(*) FROM adjudications WHERE person_id = 1"), 1);
  EXPECT_EQ(testing::CountRows(db.handle(), "SELECT person_id FROM predictions"), 1);
  // p2 was its own subject: the subject went with it.
  EXPECT_EQ(db.Summary().subjects, 2);
}

TEST_F(Persons, MergeRefusesDisagreementsAndChangesNothing) {
  {
    auto db = Open();
    db.AddAnnotator("ann");
    db.SetVote("p1", "gender", "ann", VoteValue::kYes);
    db.SetVote("p2", "gender", "ann", VoteValue::kNo);
  }
  ExpectRefusedUnchanged([](ProjectDatabase& db) { db.MergePersons("p1", "p2"); },
                         "annotator 'ann' voted gender yes for 'p1' but no for 'p2'");
  {
    auto db = Open();
    db.WithdrawVote("p2", "gender", "ann");
  }
  {
    auto db = Open();
    sqlite::Exec(db.handle(), R"sql(
      INSERT INTO ground_truth_attributes (person_id, attribute_id, value) VALUES (3, 2, 1))sql");
  }
  ExpectRefusedUnchanged([](ProjectDatabase& db) { db.MergePersons("p3", "p2"); },
                         "the true attribute long_hair is 1 for 'p3' but 0 for 'p2'");
  {
    auto db = Open();
    sqlite::Exec(db.handle(), R"sql(
      INSERT INTO reference_labels (person_id, attribute_id, value, source)
        VALUES (1, 5, 1, 'lab'))sql");
  }
  ExpectRefusedUnchanged([](ProjectDatabase& db) { db.MergePersons("p1", "p2"); },
                         "the reference label jacket of lab is 1 for 'p1' but 0 for 'p2'");
  ExpectRefusedUnchanged([](ProjectDatabase& db) { db.MergePersons("p1", "p1"); }, "itself");
  ExpectRefusedUnchanged([](ProjectDatabase& db) { db.MergePersons("p1", "ghost"); },
                         "no person 'ghost'");
}

TEST_F(Persons, MergeRefusesDifferentAdjudications) {
  {
    auto db = Open();
    sqlite::Exec(db.handle(), R"sql(
      INSERT INTO adjudications (person_id, attribute_id, value, decided_at)
        VALUES (1, 3, 1, '2024-01-01T00:00:00Z'), (2, 3, 0, '2024-01-01T00:00:00Z'))sql");
  }
  ExpectRefusedUnchanged([](ProjectDatabase& db) { db.MergePersons("p1", "p2"); },
                         "the adjudication of long_sleeves is 1 for 'p1' but 0 for 'p2'");
}

TEST_F(Persons, SetSubjectCreatesAndRemovesSubjects) {
  {
    auto db = Open();
    EXPECT_EQ(db.Summary().subjects, 3);
    db.SetSubject("p2", "p1");  // p2 is p1 in other clothes
    EXPECT_EQ(db.Summary().subjects, 2);
    db.SetSubject("p3", "human_7");
    db.SetSubject("p2", "human_7");
    const auto persons = db.Persons();
    EXPECT_EQ(persons[0].subject, "p1");
    EXPECT_EQ(persons[1].subject, "human_7");
    EXPECT_EQ(persons[2].subject, "human_7");
    EXPECT_EQ(db.Summary().subjects, 2);  // p3's own subject is gone
    EXPECT_EQ(testing::CountRows(
                  db.handle(),
                  "SELECT count(*) FROM subjects WHERE code = 'human_7' AND dataset = 'lab'"),
              1);
  }
  ExpectRefusedUnchanged([](ProjectDatabase& d) { d.SetSubject("ghost", "s"); },
                         "no person 'ghost'");
  ExpectRefusedUnchanged([](ProjectDatabase& d) { d.SetSubject("p1", ""); }, "empty");
}

}  // namespace
}  // namespace tessera
