// The recording browser (issue 14, docs/studio.md) over an imported fixture recording: frames
// on the timeline, Left / Right steps, Space plays and pauses, the pictures are the frame's.
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>

#include "app/jobs/import_job.h"
#include "app/jobs/render_frame_job.h"
#include "app/jobs/train_job.h"
#include "io/fixtures/fixture_recordings.h"
#include "ui/main_window.h"

class BrowserTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName("TesseraTest");
    QCoreApplication::setApplicationName("browser_test");
    project_ = dir_.filePath("lab.db").toStdString();
    tessera::ProjectDatabase::Create(project_);
    const std::filesystem::path recording = dir_.filePath("tess").toStdString();
    tessera::WriteTesseraFixture(recording, 5);
    tessera::ImportOptions import;
    import.project = project_;
    import.paths = {recording};
    tessera::NullProgress progress;
    tessera::RunImport(import, progress);
  }

  void stepsPlaysAndShowsTheFrame() {
    tessera::ui::MainWindow window;
    QVERIFY(window.OpenProject(QString::fromStdString(project_.string())));
    window.show();
    QVERIFY(QTest::qWaitForWindowActive(&window));
    QTest::keyClick(&window, Qt::Key_3, Qt::ControlModifier);
    auto* browser = window.browser();
    QVERIFY(browser->isVisible());
    QCOMPARE(browser->recordings()->count(), 1);
    QCOMPARE(browser->frameCount(), 5);
    QCOMPARE(browser->position(), 0);
    QVERIFY(browser->lastError().isEmpty());
    const auto db =
        tessera::ProjectDatabase::Open(project_, tessera::ProjectDatabase::Access::kRead);
    const auto recording = db.Recordings().front();
    QCOMPARE(browser->rgbImage().width(), recording.intrinsics->width);
    QCOMPARE(browser->depthImage().height(), recording.intrinsics->height);
    const QImage first = browser->rgbImage();
    // The 3D view's cloud is there; offscreen, without OpenGL, a line says why it is not drawn.
    QVERIFY(browser->cloud()->cloud().has_value());
    QVERIFY(browser->cloud()->cloud()->points.size() > 10000);
    QVERIFY(!browser->cloud()->showsCloud());

    QWidget* focus = QApplication::focusWidget();
    QVERIFY(focus != nullptr);
    QTest::keyClick(focus, Qt::Key_Right);
    QCOMPARE(browser->position(), 1);
    QVERIFY(browser->rgbImage() != first);  // the person moved
    QTest::keyClick(focus, Qt::Key_Left);
    QTest::keyClick(focus, Qt::Key_Left);  // stays on the first frame
    QCOMPARE(browser->position(), 0);
    QCOMPARE(browser->rgbImage(), first);

    QTest::keyClick(focus, Qt::Key_Space);
    QVERIFY(browser->playing());
    QTRY_COMPARE_WITH_TIMEOUT(browser->position(), 4, 5000);  // played to the end
    QTRY_VERIFY(!browser->playing());
    QTest::keyClick(focus, Qt::Key_Space);  // from the start again
    QVERIFY(browser->playing());
    QTest::keyClick(focus, Qt::Key_Space);
    QVERIFY(!browser->playing());
  }

  // The boxes are drawn in their track's colour (the left edge: the label covers the top).
  void theFrameCarriesItsDetections() {
    const auto db =
        tessera::ProjectDatabase::Open(project_, tessera::ProjectDatabase::Access::kRead);
    const auto recording = db.Recordings().front();
    tessera::FrameFilter filter;
    filter.recording_id = recording.id;
    const auto frame = db.Frames(filter).front();
    const tessera::FramePictures pictures = tessera::DrawFrame(db, recording, frame);
    QVERIFY(!pictures.detections.empty());
    const auto& box = *pictures.detections.front().observation.box;
    const cv::Vec3b edge = pictures.rgb.at<cv::Vec3b>(box.y0 + box.Height() / 2, box.x0);
    const cv::Scalar colour = tessera::TrackColour(pictures.detections.front().track.empty()
                                                       ? pictures.detections.front().person_code
                                                       : pictures.detections.front().track);
    QCOMPARE(static_cast<double>(edge[0]), colour[0]);
    QCOMPARE(static_cast<double>(edge[1]), colour[1]);
    QCOMPARE(static_cast<double>(edge[2]), colour[2]);
    // The fixture's detections are ground truth: none of the detector's.
    QVERIFY(tessera::DrawFrame(db, recording, frame, {tessera::DetectionSource::kDetector})
                .detections.empty());
    QCOMPARE(tessera::DrawFrame(db, recording, frame, {tessera::DetectionSource::kGroundTruth})
                 .detections.size(),
             pictures.detections.size());
  }

  // Live classification: a model trained on the tiny fixture's dataset scores each person of the
  // frame shown, as the core's Classifier scores the person's cut-out.
  void classifiesEachPersonAsTheFrameIsShown() {
    const std::filesystem::path tiny = TESSERA_TINY_PROJECT_DIR;
    if (!std::filesystem::exists(tiny / "complete")) QFAIL("the tiny_project fixture did not run");
    tessera::TrainJobOptions train;
    train.dataset = tiny / "tiny.h5";
    train.attribute = "long_sleeves";
    train.out = dir_.filePath("long_sleeves.json").toStdString();
    train.learner.boost.weak_count = 20;
    train.data.cache_dir = dir_.filePath("cache").toStdString();
    tessera::NullProgress progress;
    tessera::RunTrain(train, progress);

    tessera::ui::MainWindow window;
    QVERIFY(window.OpenProject(QString::fromStdString(project_.string())));
    window.ShowBrowser();
    auto* browser = window.browser();
    QVERIFY(!browser->scores()->isVisibleTo(browser));
    QVERIFY(browser->LoadModels({QString::fromStdString(train.out.string())}));
    QVERIFY(browser->scores()->isVisibleTo(browser));
    const auto db =
        tessera::ProjectDatabase::Open(project_, tessera::ProjectDatabase::Access::kRead);
    const auto detections = db.Detections(db.FrameAt(1, 0).id);
    QCOMPARE(browser->liveScores().size(), detections.size());
    QCOMPARE(browser->scores()->count(), static_cast<int>(detections.size()));
    tessera::LiveClassifier direct({train.out});
    for (size_t k = 0; k < detections.size(); ++k) {
      const auto crop = tessera::PersonCropCloud(db, 1, 0, detections[k].person_code);
      QVERIFY(crop.has_value());
      const auto expected = direct.Classify(crop->points);
      QCOMPARE(browser->liveScores()[k].size(), size_t{1});
      QVERIFY(std::abs(browser->liveScores()[k][0].score - expected[0].score) < 1e-9);
      QVERIFY(browser->scores()->item(static_cast<int>(k))->text().contains("long_sleeves"));
    }
    browser->Step(1);  // the next frame is scored as it is shown
    QCOMPARE(browser->liveScores().size(), db.Detections(db.FrameAt(1, 1).id).size());
    QVERIFY(!browser->LoadModels({dir_.filePath("nope.json")}));
    QVERIFY(browser->lastError().contains("nope.json"));
    QVERIFY(browser->LoadModels({}));  // stops it
    QVERIFY(!browser->scores()->isVisibleTo(browser));
    QVERIFY(browser->liveScores().empty());
  }

  void theSourceChoiceFiltersTheBoxes() {
    tessera::ui::MainWindow window;
    QVERIFY(window.OpenProject(QString::fromStdString(project_.string())));
    window.ShowBrowser();
    auto* browser = window.browser();
    const QImage all = browser->rgbImage();
    browser->sources()->setCurrentIndex(2);  // only the detector's: none here
    QVERIFY(browser->rgbImage() != all);
    browser->sources()->setCurrentIndex(1);  // only ground truth: all of the fixture's
    QCOMPARE(browser->rgbImage(), all);
  }

 private:
  QTemporaryDir dir_;
  std::filesystem::path project_;
};

QTEST_MAIN(BrowserTest)
#include "browser_test.moc"
