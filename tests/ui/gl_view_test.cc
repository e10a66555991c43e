// The platform the Studio's 3D view needs (issue 14's spike, docs/studio.md): a QOpenGLWidget
// renders under xvfb-run on this machine (Qt 6.4, Mesa llvmpipe), top-level and inside a
// QMainWindow, through repaints, a resize, hiding and showing. Run by CTest under xvfb-run: the
// offscreen platform has no OpenGL.
#include <QMainWindow>
#include <QOpenGLFunctions>
#include <QOpenGLWidget>
#include <QtTest>

namespace {

class RedView : public QOpenGLWidget, protected QOpenGLFunctions {
 public:
  int painted = 0;

 protected:
  void initializeGL() override { initializeOpenGLFunctions(); }
  void paintGL() override {
    ++painted;
    glClearColor(1.0f, 0.0f, 0.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
  }
};

}  // namespace

class GlViewTest : public QObject {
  Q_OBJECT

 private slots:
  void rendersTopLevel() {
    RedView view;
    view.resize(200, 100);
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    QVERIFY(view.context() != nullptr && view.context()->isValid());
    QCOMPARE(QColor(view.grabFramebuffer().pixel(10, 10)), QColor(255, 0, 0));
  }

  void rendersInsideAMainWindowThroughRepaintsAndAResize() {
    QMainWindow window;
    auto* view = new RedView;
    window.setCentralWidget(view);
    window.resize(300, 200);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    for (int k = 0; k < 30; ++k) {
      view->update();
      QTest::qWait(10);
    }
    window.resize(500, 400);
    QTest::qWait(100);
    QVERIFY(view->painted > 1);
    QCOMPARE(QColor(window.grab().toImage().pixel(250, 200)), QColor(255, 0, 0));
  }

  void survivesHidingAndShowingAgain() {
    QMainWindow window;
    auto* view = new RedView;
    view->hide();
    window.setCentralWidget(view);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    view->show();
    QTest::qWait(100);
    window.close();
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QCOMPARE(QColor(view->grabFramebuffer().pixel(5, 5)), QColor(255, 0, 0));
  }
};

QTEST_MAIN(GlViewTest)
#include "gl_view_test.moc"
