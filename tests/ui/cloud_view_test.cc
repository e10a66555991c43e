// The Studio's 3D view (issue 14, docs/studio.md) under xvfb-run, where OpenGL works: real pixels
// of the points, the depth test, the lines, and the mouse and keys that move the camera; then the
// recording browser's and Annotate's 3D views over an imported fixture project.
#include "ui/cloud_view.h"

#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>

#include "app/jobs/import_job.h"
#include "io/fixtures/fixture_recordings.h"
#include "ui/main_window.h"

namespace {

using tessera::LineSet;
using tessera::PointCloud;

// A square patch of points facing the sensor (in the y-z plane at `x`), `half` metres each side of
// (x, 0, 0.9), 2 cm apart.
void AddPatch(PointCloud& cloud, std::vector<uint8_t>& rgb, float x, float half, QColor colour) {
  for (float y = -half; y <= half; y += 0.02f) {
    for (float z = 0.9f - half; z <= 0.9f + half; z += 0.02f) {
      cloud.xyz.insert(cloud.xyz.end(), {x, y, z});
      rgb.insert(rgb.end(),
                 {static_cast<uint8_t>(colour.red()), static_cast<uint8_t>(colour.green()),
                  static_cast<uint8_t>(colour.blue())});
    }
  }
  cloud.width = static_cast<int>(cloud.size());
  cloud.height = 1;
}

QColor Centre(tessera::ui::CloudView& view) {
  const QImage image = view.grabFramebuffer();
  return image.pixelColor(image.width() / 2, image.height() / 2);
}

bool Near(QColor a, QColor b) {
  return std::abs(a.red() - b.red()) < 8 && std::abs(a.green() - b.green()) < 8 &&
         std::abs(a.blue() - b.blue()) < 8;
}

int CountColour(const QImage& image, QColor colour) {
  int n = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) n += Near(image.pixelColor(x, y), colour) ? 1 : 0;
  return n;
}

void Drag(QWidget* widget, QPoint from, QPoint to, Qt::MouseButton button,
          Qt::KeyboardModifiers modifiers = Qt::NoModifier) {
  QMouseEvent press(QEvent::MouseButtonPress, from, widget->mapToGlobal(from), button, button,
                    modifiers);
  QCoreApplication::sendEvent(widget, &press);
  QMouseEvent move(QEvent::MouseMove, to, widget->mapToGlobal(to), Qt::NoButton, button, modifiers);
  QCoreApplication::sendEvent(widget, &move);
  QMouseEvent release(QEvent::MouseButtonRelease, to, widget->mapToGlobal(to), button, Qt::NoButton,
                      modifiers);
  QCoreApplication::sendEvent(widget, &release);
}

}  // namespace

class CloudViewTest : public QObject {
  Q_OBJECT

 private slots:
  // Red in front of a larger green patch, seen from the sensor: red in the middle, green around
  // it. Orbited half a turn, the green one is in front.
  void drawsPointsWithTheDepthTestAndOrbits() {
    tessera::ui::CloudView view;
    view.resize(400, 300);
    PointCloud cloud;
    std::vector<uint8_t> rgb;
    AddPatch(cloud, rgb, 3.0f, 0.2f, Qt::red);
    AddPatch(cloud, rgb, 3.4f, 0.6f, Qt::green);
    view.SetPoints(cloud, true);
    view.SetPointColours(rgb);
    view.SetPointSize(4);  // no gaps between points 2 cm apart at 4 m
    view.SetGridVisible(false);
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    QVERIFY(view.hasContext());
    QCOMPARE(view.pointCount(), cloud.size());
    tessera::OrbitCamera camera = view.camera();
    camera.target = {3.2f, 0.0f, 0.9f};
    camera.pitch_deg = 0.0f;
    view.SetCamera(camera);
    QVERIFY(Near(Centre(view), Qt::red));
    const QImage front = view.grabFramebuffer();
    QVERIFY(CountColour(front, Qt::green) > 1000);
    QVERIFY(Near(front.pixelColor(2, 2), QColor::fromRgbF(0.08f, 0.08f, 0.1f)));  // background

    // 450 pixels at 0.4° a pixel: half a turn, to the far side of the green patch.
    Drag(&view, {50, 150}, {500, 150}, Qt::LeftButton);
    QVERIFY(std::abs(std::abs(view.camera().yaw_deg) - 0.0f) < 1e-3f ||
            std::abs(std::abs(view.camera().yaw_deg) - 360.0f) < 1e-3f);
    QVERIFY(Near(Centre(view), Qt::green));
  }

  void mouseAndKeysMoveTheCamera() {
    tessera::ui::CloudView view;
    view.resize(400, 300);
    PointCloud cloud;
    std::vector<uint8_t> rgb;
    AddPatch(cloud, rgb, 3.0f, 0.2f, Qt::red);
    view.SetPoints(cloud, true);
    view.SetPointColours(rgb);
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    const tessera::OrbitCamera fitted = view.camera();

    QWheelEvent wheel(QPointF(200, 150), view.mapToGlobal(QPointF(200, 150)), {}, {0, 240},
                      Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
    QCoreApplication::sendEvent(&view, &wheel);
    QVERIFY(std::abs(view.camera().distance_m - fitted.distance_m * 0.81f) < 1e-4f);
    QTest::keyClick(&view, Qt::Key_Minus);
    QVERIFY(std::abs(view.camera().distance_m - fitted.distance_m * 0.9f) < 1e-3f);

    Drag(&view, {200, 150}, {250, 150}, Qt::RightButton);  // pan: the target moves, not the angle
    QCOMPARE(view.camera().yaw_deg, fitted.yaw_deg);
    QVERIFY((view.camera().target - fitted.target).norm() > 0.05f);
    const Eigen::Vector3f panned = view.camera().target;
    Drag(&view, {200, 150}, {200, 100}, Qt::LeftButton, Qt::ShiftModifier);  // pan as well
    QVERIFY(view.camera().target.z() < panned.z());                          // dragged up
    Drag(&view, {200, 150}, {200, 100}, Qt::LeftButton);                     // orbit down
    QVERIFY(view.camera().pitch_deg < fitted.pitch_deg);

    QSignalSpy sizes(&view, &tessera::ui::CloudView::pointSizeChanged);
    QTest::keyClick(&view, Qt::Key_BracketRight);
    QCOMPARE(view.pointSize(), 3);
    QCOMPARE(sizes.count(), 1);
    for (int i = 0; i < 10; ++i) QTest::keyClick(&view, Qt::Key_BracketLeft);
    QCOMPARE(view.pointSize(), 1);
    QTest::keyClick(&view, Qt::Key_G);
    QVERIFY(!view.gridVisible());
    QTest::keyClick(&view, Qt::Key_Home);
    QCOMPARE(view.camera().target, fitted.target);
    QCOMPARE(view.camera().distance_m, fitted.distance_m);
  }

  // The grid is drawn under the points, B's box over them (it shows through).
  void drawsTheGridAndTheSelectionsBox() {
    tessera::ui::CloudView view;
    view.resize(400, 300);
    PointCloud cloud;
    std::vector<uint8_t> rgb;
    AddPatch(cloud, rgb, 3.0f, 0.3f, Qt::red);
    view.SetPoints(cloud, true);
    view.SetPointColours(rgb);
    view.SetGrid(tessera::FloorGrid(0, 6, -3, 3));
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    const QColor grid(85, 85, 85);
    QVERIFY(CountColour(view.grabFramebuffer(), grid) > 200);
    view.SetGridVisible(false);
    QCOMPARE(CountColour(view.grabFramebuffer(), grid), 0);
    const QColor yellow(255, 255, 0);
    QCOMPARE(CountColour(view.grabFramebuffer(), yellow), 0);
    view.SetSelection(
        tessera::ParentVolumeEdges({3.0f, 0.0f}, 0.0f, 1.8f, 0.6f, 0.6f, cv::Scalar(255, 255, 0)));
    QCOMPARE(view.selectionSegments(), 12u);
    const QImage boxed = view.grabFramebuffer();
    QVERIFY(CountColour(boxed, yellow) > 300);
    // The box's near vertical edges cross the red patch's rows: drawn over it, not hidden.
    int over_red_rows = 0;
    for (int y = 0; y < boxed.height(); ++y) {
      bool red = false, yellow_here = false;
      for (int x = 0; x < boxed.width(); ++x) {
        red |= Near(boxed.pixelColor(x, y), Qt::red);
        yellow_here |= Near(boxed.pixelColor(x, y), yellow);
      }
      over_red_rows += red && yellow_here ? 1 : 0;
    }
    QVERIFY(over_red_rows > 20);
  }

  // The browser's 3D view over a fixture recording: the frame's cloud, its person in their track's
  // colour, B around them, and the keys of the timeline working with the view in focus.
  void theBrowserShowsTheFramesCloud() {
    QTemporaryDir dir;
    const std::filesystem::path project = dir.filePath("lab.db").toStdString();
    tessera::ProjectDatabase::Create(project);
    const std::filesystem::path recording = dir.filePath("tess").toStdString();
    tessera::WriteTesseraFixture(recording, 3);
    tessera::ImportOptions import;
    import.project = project;
    import.paths = {recording};
    tessera::NullProgress progress;
    tessera::RunImport(import, progress);

    tessera::ui::MainWindow window;
    QVERIFY(window.OpenProject(QString::fromStdString(project.string())));
    window.resize(1400, 700);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    window.ShowBrowser();
    tessera::ui::CloudPanel* panel = window.browser()->cloud();
    QVERIFY(panel->showsCloud());
    tessera::ui::CloudView* view = panel->view();
    QTRY_VERIFY(view->hasContext());  // made at the view's first paint
    QVERIFY(view->pointCount() > 10000);

    panel->SetColouring(tessera::CloudColouring::kPerson);
    QTRY_VERIFY(view->grabFramebuffer().width() > 0);
    const auto db =
        tessera::ProjectDatabase::Open(project, tessera::ProjectDatabase::Access::kRead);
    const auto rows = db.Frames({});
    const auto detections = db.Detections(rows.front().id);
    QVERIFY(!detections.empty());
    const cv::Scalar c =
        tessera::TrackColour(detections.front().track.empty() ? detections.front().person_code
                                                              : detections.front().track);
    const QColor track(static_cast<int>(c[0]), static_cast<int>(c[1]), static_cast<int>(c[2]));
    QVERIFY(CountColour(view->grabFramebuffer(), track) > 100);

    QCOMPARE(panel->persons()->count(), static_cast<int>(detections.size()) + 1);
    panel->SelectPerson(0);
    QCOMPARE(view->selectionSegments(), 12u);
    view->setFocus();
    QTest::keyClick(view, Qt::Key_Right);  // the timeline's key, with the 3D view in focus
    QCOMPARE(window.browser()->position(), 1);
    QCOMPARE(view->selectionSegments(), 12u);  // B follows the person's track
    QTest::keyClick(view, Qt::Key_C);          // person → RGB
    QCOMPARE(panel->colouring(), tessera::CloudColouring::kRgb);
  }
};

QTEST_MAIN(CloudViewTest)
#include "cloud_view_test.moc"
