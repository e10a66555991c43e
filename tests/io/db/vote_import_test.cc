// Votes in bulk (ApplyVoteEdits), the attribute list, and two writers voting at once.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <atomic>
#include <exception>
#include <map>
#include <thread>

#include "core/util/error.h"
#include "io/db/project_database.h"
#include "io/db/sqlite_handle.h"
#include "tests/io/db/db_test_util.h"
#include "tests/support/test_support.h"

namespace tessera {
namespace {

using testing::TempDir;

VoteEdit Edit(const std::string& annotator, const std::string& person, const std::string& attribute,
              std::optional<VoteValue> value, long line = 0) {
  return {annotator, person, attribute, value, line};
}

class VoteImport : public ::testing::Test {
 protected:
  void SetUp() override {
    ProjectDatabase::Create(path_);
    Open().AddRecording(testing::MakeIndex(dir_ / "rec", "lab", 1, {"p1", "p2"}), {});
  }
  ProjectDatabase Open() { return ProjectDatabase::Open(path_, ProjectDatabase::Access::kWrite); }

  TempDir dir_;
  std::filesystem::path path_ = dir_ / "project.db";
};

TEST_F(VoteImport, CountsSetChangedWithdrawnUnchanged) {
  auto db = Open();
  const VoteEditCounts first = db.ApplyVoteEdits({
      Edit("ann", "p1", "gender", VoteValue::kYes), Edit("ann", "p2", "gender", VoteValue::kNo),
      Edit("bob", "p1", "jacket", VoteValue::kUnsure),
      Edit("bob", "p2", "jacket", std::nullopt),  // nothing to withdraw
  });
  EXPECT_EQ(first.set, 3);
  EXPECT_EQ(first.changed, 0);
  EXPECT_EQ(first.withdrawn, 0);
  EXPECT_EQ(first.unchanged, 1);
  EXPECT_EQ(db.Summary().annotators, 2);  // created on the way

  const VoteEditCounts second = db.ApplyVoteEdits({
      Edit("ann", "p1", "gender", VoteValue::kYes),
      Edit("ann", "p2", "gender", VoteValue::kYes),
      Edit("bob", "p1", "jacket", std::nullopt),
  });
  EXPECT_EQ(second.set, 0);
  EXPECT_EQ(second.changed, 1);
  EXPECT_EQ(second.withdrawn, 1);
  EXPECT_EQ(second.unchanged, 1);

  const auto votes = db.Votes();
  ASSERT_EQ(votes.size(), 2u);
  EXPECT_EQ(votes[0].person_code, "p1");
  EXPECT_EQ(votes[0].attribute, "gender");
  EXPECT_EQ(votes[0].annotator, "ann");
  EXPECT_EQ(votes[0].value, VoteValue::kYes);
  EXPECT_EQ(votes[0].updated_at.size(), std::string("2024-01-01T00:00:00.000Z").size());
  EXPECT_EQ(votes[1].person_code, "p2");
  EXPECT_EQ(votes[1].value, VoteValue::kYes);

  const auto history = db.VoteHistory("p1");
  ASSERT_EQ(history.size(), 3u);  // gender set, jacket set, jacket withdrawn
  EXPECT_EQ(history[2].attribute, "jacket");
  EXPECT_EQ(history[2].old_value, VoteValue::kUnsure);
  EXPECT_FALSE(history[2].new_value);
  EXPECT_FALSE(history[2].changed_at.empty());
  const auto p2 = db.VoteHistory("p2");
  ASSERT_EQ(p2.size(), 2u);
  EXPECT_EQ(p2[1].old_value, VoteValue::kNo);
  EXPECT_EQ(p2[1].new_value, VoteValue::kYes);
  EXPECT_LE(p2[0].changed_at, p2[1].changed_at);
}

TEST_F(VoteImport, AnUnknownPersonOrAttributeRefusesTheWholeBatch) {
  const std::string before = testing::ReadFileBytes(path_);
  {
    auto db = Open();
    try {
      db.ApplyVoteEdits({Edit("new_annotator", "p1", "gender", VoteValue::kYes, 2),
                         Edit("new_annotator", "ghost", "gender", VoteValue::kYes, 3)});
      ADD_FAILURE() << "an unknown person was accepted";
    } catch (const InputError& error) {
      EXPECT_EQ(std::string(error.what()), "line 3: there is no person 'ghost' in the project");
      EXPECT_EQ(error.where(), path_.string());
    }
    try {
      db.ApplyVoteEdits({Edit("ann", "p1", "colour", VoteValue::kYes)});
      ADD_FAILURE() << "an unknown attribute was accepted";
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find("there is no attribute 'colour'"),
                std::string::npos);
    }
    EXPECT_THROW(db.ApplyVoteEdits({Edit("", "p1", "gender", VoteValue::kYes)}), InputError);
    // Withdrawing what a new annotator never voted changes nothing and creates nobody.
    EXPECT_EQ(db.ApplyVoteEdits({Edit("nobody", "p1", "gender", std::nullopt)}).unchanged, 1);
    EXPECT_EQ(db.Summary().votes, 0);
    EXPECT_EQ(db.Summary().annotators, 0);  // the new annotator was rolled back too
  }
  EXPECT_EQ(testing::ReadFileBytes(path_), before);
}

TEST_F(VoteImport, AddAttributeChecksTheName) {
  auto db = Open();
  const size_t defaults = db.Attributes().size();
  EXPECT_EQ(defaults, 6u);
  const int64_t id = db.AddAttribute("wears_glasses2", "glasses on the face");
  EXPECT_EQ(db.Attributes().back().id, id);
  EXPECT_EQ(db.Attributes().back().name, "wears_glasses2");
  EXPECT_EQ(db.Attributes().back().description, "glasses on the face");
  for (const std::string& bad :
       std::vector<std::string>{"", "Gender", "2nd", "_x", "has-hat", "a b", "caf\xc3\xa9",
                                std::string(64, 'a'), "gender", "wears_glasses2"}) {
    EXPECT_THROW(db.AddAttribute(bad, ""), InputError) << bad;
  }
  EXPECT_NO_THROW(db.AddAttribute(std::string(63, 'a'), ""));
  EXPECT_EQ(db.Attributes().size(), defaults + 2);
  EXPECT_EQ(db.ApplyVoteEdits({Edit("ann", "p1", "wears_glasses2", VoteValue::kYes)}).set, 1);
}

// Two threads, each with its own handle, cast many votes on one project at once, one by one and
// in batches. Every vote and every change must be in the project afterwards.
TEST_F(VoteImport, TwoWritersAtOnceLoseNoVoteAndNoHistory) {
  constexpr int kRounds = 60;
  constexpr int kBatch = 10;
  const std::vector<std::string> attributes = {"gender", "long_hair", "long_sleeves",
                                               "long_trousers", "jacket"};
  std::atomic<int> ready{0};
  std::atomic<int> failures{0};
  const auto writer = [&](int who) {
    try {
      auto db = Open();
      const std::string annotator = "writer_" + std::to_string(who);
      db.AddAnnotator(annotator);
      ++ready;
      while (ready.load() < 2) std::this_thread::yield();
      for (int round = 0; round < kRounds; ++round) {
        // A batch that flips every attribute of p1 ...
        std::vector<VoteEdit> batch;
        for (int i = 0; i < kBatch; ++i) {
          const auto value = (round + i) % 2 == 0 ? VoteValue::kYes : VoteValue::kNo;
          batch.push_back(Edit(annotator, "p1", attributes[static_cast<size_t>(i) % 5], value));
        }
        db.ApplyVoteEdits(batch);
        // ... and one vote at a time on p2.
        db.SetVote("p2", attributes[static_cast<size_t>(round) % 5], annotator,
                   round % 3 == 0 ? VoteValue::kUnsure : VoteValue::kYes);
      }
    } catch (const std::exception& error) {
      ADD_FAILURE() << "writer " << who << ": " << error.what();
      ++failures;
    }
  };
  std::thread one(writer, 0);
  std::thread two(writer, 1);
  one.join();
  two.join();
  ASSERT_EQ(failures.load(), 0);

  // What one writer leaves, computed the same way without a database.
  std::map<std::pair<std::string, std::string>, std::optional<VoteValue>> last;
  size_t changes = 0;
  const auto apply = [&](const std::string& person, const std::string& attribute, VoteValue v) {
    auto& slot = last[{person, attribute}];
    if (slot != v) ++changes;
    slot = v;
  };
  for (int round = 0; round < kRounds; ++round) {
    for (int i = 0; i < kBatch; ++i) {
      apply("p1", attributes[static_cast<size_t>(i) % 5],
            (round + i) % 2 == 0 ? VoteValue::kYes : VoteValue::kNo);
    }
    apply("p2", attributes[static_cast<size_t>(round) % 5],
          round % 3 == 0 ? VoteValue::kUnsure : VoteValue::kYes);
  }
  auto db = ProjectDatabase::Open(path_, ProjectDatabase::Access::kRead);
  const auto votes = db.Votes();
  EXPECT_EQ(votes.size(), 2 * last.size());
  for (const VoteRow& vote : votes) {
    EXPECT_EQ(last.at({vote.person_code, vote.attribute}), vote.value)
        << vote.person_code << " " << vote.attribute << " " << vote.annotator;
  }
  EXPECT_EQ(db.VoteHistory("p1").size() + db.VoteHistory("p2").size(), 2 * changes);
  for (const std::string annotator : {"writer_0", "writer_1"}) {
    EXPECT_EQ(testing::CountRows(db.handle(),
                                 "SELECT count(*) FROM vote_history h JOIN annotators a ON "
                                 "a.id = h.annotator_id WHERE a.name = '" +
                                     annotator + "'"),
              static_cast<int64_t>(changes));
  }
  // The two writers must really have taken turns, or the test proves nothing.
  sqlite::Statement order(db.handle(), "SELECT annotator_id FROM vote_history ORDER BY id");
  int turns = 0;
  int64_t previous = 0;
  while (order.Step()) {
    if (order.Int(0) != previous) ++turns;
    previous = order.Int(0);
  }
  EXPECT_GE(turns, 2);  // at least one hand-over; the start barrier makes it near certain
  RecordProperty("writer_turns", turns);
}

}  // namespace
}  // namespace tessera
