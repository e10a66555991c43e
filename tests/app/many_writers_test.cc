// Many writers on one project (docs/RELIABILITY.md, "Many writers"): four annotator processes
// cast 2,000 votes each, one `tessera vote` at a time (CastVote, as the CLI and the Studio do),
// while a fifth process computes the labels in a loop and the Studio is open in a sixth.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <QApplication>
#include <QStatusBar>
#include <algorithm>
#include <cstdio>
#include <exception>
#include <map>
#include <vector>

#include "app/jobs/import_job.h"
#include "app/jobs/labels_job.h"
#include "app/jobs/votes_job.h"
#include "core/labels/label_table.h"
#include "io/db/project_database.h"
#include "io/fixtures/fixture_recordings.h"
#include "tests/support/test_support.h"
#include "ui/annotate_view.h"
#include "ui/main_window.h"
#include "ui/review_view.h"

namespace tessera {
namespace {

constexpr int kWriters = 4;
constexpr int kVotesPerWriter = 2000;
const std::vector<std::string> kPersons = {"fixture_001", "fixture_002"};
const std::vector<std::string> kAttributes = {"gender", "long_hair", "long_sleeves",
                                              "long_trousers", "jacket"};
const int kPairs = 10;  // persons x attributes

// Vote i of a writer: pair i mod 10, value (i / 10) mod 3, so every vote changes the last one.
int ValueOf(int i) { return (i / kPairs) % 3; }
VoteValue AsVote(int value) {
  return value == 0 ? VoteValue::kNo : value == 1 ? VoteValue::kYes : VoteValue::kUnsure;
}
int AsCode(int value) { return value == 0 ? kVoteNo : value == 1 ? kVoteYes : kVoteUnsure; }
std::string Annotator(int writer) { return "annotator_" + std::to_string(writer); }

int CastAll(const std::filesystem::path& project, int writer) {
  try {
    for (int i = 0; i < kVotesPerWriter; ++i) {
      const auto pair = static_cast<size_t>(i % kPairs);
      CastVote(project, {Annotator(writer), kPersons[pair / 5], kAttributes[pair % 5],
                         AsVote(ValueOf(i)), 0});
    }
    return 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "writer %d: %s\n", writer, error.what());
    return 1;
  }
}

// Whether one writer's votes in a snapshot are those after its first k votes, for some k.
bool IsAPrefix(const std::map<int, int>& code_of_pair) {
  for (int k = 0; k <= kVotesPerWriter; ++k) {
    bool same = static_cast<int>(code_of_pair.size()) == std::min(k, kPairs);
    for (int pair = 0; same && pair < std::min(k, kPairs); ++pair) {
      const int last = k - 1 - ((k - 1 - pair) % kPairs);  // the last vote on `pair` before k
      const auto it = code_of_pair.find(pair);
      same = it != code_of_pair.end() && it->second == AsCode(ValueOf(last));
    }
    if (same) return true;
  }
  return false;
}

// Computes the labels until told to stop; checks that each computation read one snapshot.
int ReadLabels(const std::filesystem::path& project, int stop_fd) {
  try {
    int rounds = 0, torn = 0;
    size_t last_total = 0;
    for (;;) {
      const auto db = ProjectDatabase::Open(project, ProjectDatabase::Access::kRead);
      const LabelInputs inputs = LoadLabelInputs(db, kAttributes, 2);
      const auto labels = ComputeLabels(inputs);
      if (labels.size() != kAttributes.size()) return 4;
      std::map<std::string, std::map<int, int>> by_writer;
      for (const LabelVote& v : inputs.votes) {
        if (v.annotator == "studio") continue;  // votes as the annotator at the Studio pleases
        const int person = v.person == kPersons[0] ? 0 : 1;
        const auto attribute = std::find(kAttributes.begin(), kAttributes.end(), v.attribute);
        by_writer[v.annotator][person * 5 + static_cast<int>(attribute - kAttributes.begin())] =
            v.value;
      }
      for (const auto& [annotator, codes] : by_writer) torn += IsAPrefix(codes) ? 0 : 1;
      if (inputs.votes.size() < last_total) ++torn;  // votes are never withdrawn here
      last_total = inputs.votes.size();
      ++rounds;
      char stop = 0;
      if (read(stop_fd, &stop, 1) == 1) break;
    }
    std::printf("reader: %d label computations, %d not from one snapshot\n", rounds, torn);
    std::fflush(stdout);  // _exit does not flush
    return torn == 0 && rounds >= 10 ? 0 : 5;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "reader: %s\n", error.what());
    return 1;
  }
}

// The Studio open on the project with an annotator at work, until told to stop: what its poll
// timer does (re-read every view the project's commits touch) with the Review page shown, then a
// vote from the Annotate page. Every message a view shows is an error, as is a poll that fails.
int RunStudio(const std::filesystem::path& project, int stop_fd) {
  setenv("QT_QPA_PLATFORM", "offscreen", 1);
  int argc = 1;
  char name[] = "studio";
  char* argv[] = {name, nullptr};
  const QApplication app(argc, argv);
  ui::MainWindow window("studio");
  if (!window.OpenProject(QString::fromStdString(project.string()))) return 6;
  window.show();
  int rounds = 0, votes = 0, errors = 0;
  const auto counter = [&](const char* where) {
    return [&errors, where](const QString& text) {
      std::fprintf(stderr, "studio: %s: %s\n", where, qPrintable(text));
      ++errors;
    };
  };
  const auto count = counter("poll");
  QObject::connect(window.annotateView(), &ui::AnnotateView::message, counter("annotate"));
  QObject::connect(window.reviewView(), &ui::ReviewView::message, counter("review"));
  const QString status = window.statusBar()->currentMessage();
  for (char stop = 0; read(stop_fd, &stop, 1) != 1; ++rounds) {
    window.ShowReview();
    window.PollProject();
    if (window.statusBar()->currentMessage() != status) count(window.statusBar()->currentMessage());
    window.ShowAnnotate();
    votes += window.annotateView()->Vote(VoteValue::kYes) ? 1 : 0;
    QCoreApplication::processEvents();
  }
  std::printf("studio: %d refreshes, %d votes, %d errors\n", rounds, votes, errors);
  std::fflush(stdout);
  return errors == 0 && rounds >= 10 ? 0 : 7;
}

TEST(ManyWriters, FourAnnotatorsAndALabelReaderLoseNothingAndSeeSnapshots) {
  testing::TempDir dir;
  const auto project = dir / "p.db";
  ProjectDatabase::Create(project);
  WriteTesseraFixture(dir / "tess", 2);
  NullProgress progress;
  ImportOptions import;
  import.project = project;
  import.paths = {dir / "tess"};
  RunImport(import, progress);
  std::fflush(nullptr);

  int stop[2];
  ASSERT_EQ(pipe(stop), 0);
  ASSERT_EQ(fcntl(stop[0], F_SETFL, O_NONBLOCK), 0);
  const pid_t reader = fork();
  ASSERT_GE(reader, 0);
  if (reader == 0) {
    close(stop[1]);
    _exit(ReadLabels(project, stop[0]));
  }
  const pid_t studio = fork();
  ASSERT_GE(studio, 0);
  if (studio == 0) {
    close(stop[1]);
    _exit(RunStudio(project, stop[0]));
  }
  close(stop[0]);
  std::vector<pid_t> writers;
  for (int w = 0; w < kWriters; ++w) {
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) _exit(CastAll(project, w));
    writers.push_back(child);
  }
  for (const pid_t child : writers) {
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "writer status " << status;
  }
  ASSERT_EQ(write(stop[1], "ss", 2), 2);  // one byte for each of the reader and the Studio
  close(stop[1]);
  for (const auto& [child, what] : {std::pair{reader, "reader"}, std::pair{studio, "studio"}}) {
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << what << " status " << status;
  }

  const auto db = ProjectDatabase::Open(project, ProjectDatabase::Access::kRead);
  std::vector<VoteRow> votes = db.Votes();
  std::erase_if(votes, [](const VoteRow& v) { return v.annotator == "studio"; });
  EXPECT_EQ(votes.size(), static_cast<size_t>(kWriters * kPairs));
  for (const VoteRow& v : votes) {
    const int pair =
        (v.person_code == kPersons[0] ? 0 : 5) +
        static_cast<int>(std::find(kAttributes.begin(), kAttributes.end(), v.attribute) -
                         kAttributes.begin());
    const int last = kVotesPerWriter - kPairs + pair;
    EXPECT_EQ(v.value, AsVote(ValueOf(last))) << v.annotator << " " << pair;
  }
  // Every vote is a change, so the history holds each one of them.
  size_t history = 0, studio_history = 0;
  for (const std::string& person : kPersons) {
    for (const VoteChange& change : db.VoteHistory(person)) {
      ++(change.annotator == "studio" ? studio_history : history);
    }
  }
  EXPECT_EQ(history, static_cast<size_t>(kWriters * kVotesPerWriter));
  EXPECT_GE(studio_history, 1u);
}

}  // namespace
}  // namespace tessera
