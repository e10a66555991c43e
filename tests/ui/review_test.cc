// The curator's Review view (issue 14, docs/studio.md) on the real main window over an imported
// fixture project with votes in conflict and a detector run: agreement, keyboard adjudication,
// and reviewing, assigning, merging, splitting and renaming tracks, checked against the project.
#include <QAbstractItemModelTester>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>

#include "app/jobs/import_job.h"
#include "app/jobs/labels_job.h"
#include "app/jobs/votes_job.h"
#include "io/fixtures/fixture_recordings.h"
#include "ui/main_window.h"

using tessera::DetectionReview;
using tessera::ProjectDatabase;

class ReviewTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName("TesseraTest");
    QCoreApplication::setApplicationName("review_test");
  }

  // Two fixture persons in 6 frames; ann_a and ann_b disagree on both persons' gender; a detector
  // run with detector_001 on frames 0-2, detector_002 on frames 3-5 and detector_003 on all.
  void init() {
    dir_ = std::make_unique<QTemporaryDir>();
    project_ = dir_->filePath("lab.db").toStdString();
    ProjectDatabase::Create(project_);
    const std::filesystem::path recording = dir_->filePath("tess").toStdString();
    tessera::WriteTesseraFixture(recording, 6);
    tessera::ImportOptions import;
    import.project = project_;
    import.paths = {recording};
    tessera::NullProgress progress;
    tessera::RunImport(import, progress);
    for (const char* person : {"fixture_001", "fixture_002"}) {
      tessera::CastVote(project_, {"ann_a", person, "gender", tessera::VoteValue::kYes});
      tessera::CastVote(project_, {"ann_b", person, "gender", tessera::VoteValue::kNo});
      tessera::CastVote(project_, {"ann_a", person, "long_hair", tessera::VoteValue::kYes});
      tessera::CastVote(project_, {"ann_b", person, "long_hair", tessera::VoteValue::kYes});
    }
    auto db = ProjectDatabase::Open(project_, ProjectDatabase::Access::kWrite);
    recording_ = db.Recordings().front().id;
    tessera::DetectorRun run;
    run.recording_id = recording_;
    run.detector = "own";
    run.model_file = "d.json";
    run.tracks = 3;
    tessera::FrameFilter filter;
    filter.recording_id = recording_;
    long index = 0;
    for (const auto& f : db.Frames(filter)) {
      for (const int track : {index < 3 ? 0 : 1, 2}) {
        tessera::DetectorDetectionRow d;
        d.frame_id = f.id;
        d.track = track;
        d.observation.centroid_world = Eigen::Vector3d(3.0, track, 0.9);
        d.observation.head_top_world = Eigen::Vector3d(3.0, track, 1.7);
        d.observation.box = tessera::PixelBox{10, 20, 30, 90};
        d.score = 0.5 + track;
        run.detections.push_back(d);
      }
      ++index;
    }
    db.StoreDetectorRun(run, false);
  }

  void agreementAndConflictsAreTheLabelsJobs() {
    tessera::ui::MainWindow window("cur");
    QVERIFY(window.OpenProject(QString::fromStdString(project_.string())));
    window.show();
    QVERIFY(QTest::qWaitForWindowActive(&window));
    QTest::keyClick(&window, Qt::Key_4, Qt::ControlModifier);
    tessera::ui::ReviewView* review = window.reviewView();
    QVERIFY(review->isVisible());
    QAbstractItemModelTester agreement(
        const_cast<tessera::ui::AgreementModel*>(&review->agreementModel()));
    QAbstractItemModelTester conflicts(
        const_cast<tessera::ui::ConflictModel*>(&review->conflictModel()));

    const auto db = ProjectDatabase::Open(project_, ProjectDatabase::Access::kRead);
    const auto labels = tessera::ComputeProjectLabels(db, {});
    QCOMPARE(review->agreementModel().rowCount(), static_cast<int>(labels.size()));
    const auto queue = tessera::ConflictQueue(labels);
    QCOMPARE(review->conflictModel().rowCount(), static_cast<int>(queue.size()));
    int gender = -1;
    for (int r = 0; r < review->agreementModel().rowCount(); ++r)
      if (review->agreementModel().index(r, 0).data().toString() == "gender") gender = r;
    QVERIFY(gender >= 0);
    using A = tessera::ui::AgreementModel;
    QCOMPARE(review->agreementModel().index(gender, A::kAnnotators).data().toInt(), 2);
    QVERIFY(review->agreementModel()
                .index(gender, A::kCohen)
                .data()
                .toString()
                .contains("ann_a–ann_b"));
    QCOMPARE(review->agreementModel().index(gender, A::kConflicts).data().toInt(), 2);
    // The fixture persons carry true attributes, so each annotator's error is shown.
    QVERIFY(review->agreementModel().index(gender, A::kError).data().toString().contains("ann_b"));

    // The queue's first row is the highest entropy: both gender conflicts (1 bit each).
    QCOMPARE(QApplication::focusWidget(), review->conflictTable());
    const tessera::Conflict first = review->conflictModel().conflicts().front();
    QCOMPARE(first.attribute, std::string("gender"));
    QTest::keyClick(review->conflictTable(), Qt::Key_Y);
    QVERIFY(review->lastError().isEmpty());
    const auto decided =
        ProjectDatabase::Open(project_, ProjectDatabase::Access::kRead).Adjudications();
    QCOMPARE(decided.size(), size_t{1});
    QCOMPARE(decided.front().person_code, first.person);
    QCOMPARE(decided.front().value, 1);
    QCOMPARE(decided.front().source, std::string("cur"));
    QCOMPARE(review->conflictModel().rowCount(), static_cast<int>(queue.size()) - 1);
    QTest::keyClick(review->conflictTable(), Qt::Key_N);  // the next one took the row
    QCOMPARE(ProjectDatabase::Open(project_, ProjectDatabase::Access::kRead).Adjudications().size(),
             size_t{2});
    QCOMPARE(review->conflictModel().rowCount(), static_cast<int>(queue.size()) - 2);
  }

  void withoutAReviewerNothingIsDecided() {
    tessera::ui::MainWindow window;
    QVERIFY(window.OpenProject(QString::fromStdString(project_.string())));
    window.ShowReview();
    QVERIFY(!window.reviewView()->Adjudicate(1));
    QVERIFY(window.reviewView()->lastError().contains("--annotator"));
    QVERIFY(
        ProjectDatabase::Open(project_, ProjectDatabase::Access::kRead).Adjudications().empty());
  }

  void reviewsAndEditsTracks() {
    tessera::ui::MainWindow window("cur");
    QVERIFY(window.OpenProject(QString::fromStdString(project_.string())));
    window.show();
    QVERIFY(QTest::qWaitForWindowActive(&window));
    window.ShowReview();
    tessera::ui::ReviewView* review = window.reviewView();
    review->tabs()->setCurrentIndex(2);
    QAbstractItemModelTester tracks(const_cast<tessera::ui::TrackModel*>(&review->trackModel()));
    QAbstractItemModelTester detections(
        const_cast<tessera::ui::DetectionModel*>(&review->detectionModel()));
    const int row = review->trackModel().RowOf("detector_003");
    QVERIFY(row >= 0);
    review->trackTable()->setCurrentIndex(review->trackModel().index(row, 0));
    QCOMPARE(review->currentTrack(), QString("detector_003"));
    QCOMPARE(review->detectionModel().rowCount(), 6);

    // R on the detection list rejects the chosen detection; A on the track list accepts them all.
    review->detectionTable()->setFocus();
    review->detectionTable()->selectRow(1);
    QTest::keyClick(review->detectionTable(), Qt::Key_R);
    const auto rejected = ReviewsOf("detector_003");
    QCOMPARE(rejected[1], std::optional<DetectionReview>(DetectionReview::kRejected));
    QVERIFY(!rejected[0].has_value());
    review->trackTable()->setFocus();
    QTest::keyClick(review->trackTable(), Qt::Key_A);
    for (const auto& r : ReviewsOf("detector_003"))
      QCOMPARE(r, std::optional<DetectionReview>(DetectionReview::kAccepted));
    using T = tessera::ui::TrackModel;
    QCOMPARE(review->trackModel()
                 .index(review->trackModel().RowOf("detector_003"), T::kAccepted)
                 .data()
                 .toInt(),
             6);

    // S splits at the chosen detection's frame (frame 4); the later part has no person.
    QVERIFY(review->AssignTrack("alice"));
    review->detectionTable()->setFocus();
    review->detectionTable()->selectRow(4);
    QTest::keyClick(review->detectionTable(), Qt::Key_S);
    QVERIFY(review->lastError().isEmpty());
    const auto after = TracksByName();
    QCOMPARE(after.at("detector_003").detections, int64_t{4});
    QCOMPARE(after.at("detector_003").person_code, std::string("alice"));
    QCOMPARE(after.at("detector_003.4").detections, int64_t{2});
    QCOMPARE(after.at("detector_003.4").person_code, std::string());

    // Merging two tracks seen in one frame is refused with the CLI's line, and nothing changes.
    review->trackTable()->setCurrentIndex(
        review->trackModel().index(review->trackModel().RowOf("detector_001"), 0));
    QVERIFY(!review->MergeIntoTrack("detector_003"));
    QVERIFY(review->lastError().contains("both are seen in frame 0"));
    QVERIFY(review->MergeIntoTrack("detector_002"));
    QCOMPARE(TracksByName().at("detector_001").detections, int64_t{6});
    QCOMPARE(TracksByName().count("detector_002"), size_t{0});
    QVERIFY(review->RenameTrack("walker"));
    QCOMPARE(review->currentTrack(), QString("walker"));
    QCOMPARE(TracksByName().at("walker").detections, int64_t{6});
  }

 private:
  std::map<std::string, tessera::TrackRow> TracksByName() const {
    std::map<std::string, tessera::TrackRow> out;
    for (auto& t :
         ProjectDatabase::Open(project_, ProjectDatabase::Access::kRead).Tracks(recording_))
      out[t.name] = t;
    return out;
  }
  std::vector<std::optional<DetectionReview>> ReviewsOf(const std::string& track) const {
    std::vector<std::optional<DetectionReview>> out;
    const auto db = ProjectDatabase::Open(project_, ProjectDatabase::Access::kRead);
    for (const auto& [frame, d] : db.RecordingDetections(recording_, std::nullopt))
      if (d.track == track) out.push_back(d.review);
    return out;
  }

  std::unique_ptr<QTemporaryDir> dir_;
  std::filesystem::path project_;
  int64_t recording_ = 0;
};

QTEST_MAIN(ReviewTest)
#include "review_test.moc"
