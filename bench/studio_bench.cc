// Issue 14's speed targets for the Studio with the real widgets: opening a project to its first
// paint, a frame step in the recording browser (decode, back-project, draw RGB, depth and the 3D
// view, paint), the next person in Annotate with the gallery and the crop's 3D view shown, and a
// redraw of the 3D view of a 640x480 frame as the camera orbits. The project is
// sample_data/detect.json with seed 3 (20 Kinect v1 640x480 recordings of 30 frames, 12 persons),
// generated and imported once per machine. The 3D view needs OpenGL, so run it under an X server:
//   xvfb-run -a -s "-screen 0 1600x1000x24" build/release/bench/tessera_studio_bench
// Without a display it runs on the offscreen platform, where the 3D view is left out.
#include <benchmark/benchmark.h>

#include <QApplication>
#include <QWindow>
#include <filesystem>

#include "bench/bench_project.h"
#include "ui/main_window.h"

namespace fs = std::filesystem;
using namespace tessera;

namespace {

QString Project() {
  static const fs::path project = bench::GeneratedProject(
      fs::temp_directory_path() / "tessera-studio-bench", "detect.json", 3, [](const fs::path&) {});
  return QString::fromStdString(project.string());
}

// Open, show, and paint the whole window once (grab() paints into an image).
void BM_OpenToFirstPaint(benchmark::State& state) {
  const QString project = Project();
  for (auto _ : state) {
    ui::MainWindow window("bench");
    window.OpenProject(project);
    window.show();
    benchmark::DoNotOptimize(window.grab().width());
  }
}

void BM_BrowserFrameStep(benchmark::State& state) {
  ui::MainWindow window;
  window.OpenProject(Project());
  window.show();
  window.ShowBrowser();
  ui::RecordingBrowser* browser = window.browser();
  for (auto _ : state) {
    if (browser->position() + 1 >= browser->frameCount()) browser->ShowFrame(0);
    browser->Step(1);
    browser->repaint();  // the two views' paint, as the screen would get it
  }
}

// Shows the window and waits until the X server has exposed it: before that nothing is drawn.
void ShowExposed(QWidget& window) {
  window.show();
  for (int i = 0; i < 500 && !(window.windowHandle() && window.windowHandle()->isExposed()); ++i) {
    QCoreApplication::processEvents(QEventLoop::AllEvents, 10);
  }
}

// One frame of the orbit: the camera turns and the view is drawn again (the cloud is on the GPU
// already, as between two frame steps). grabFramebuffer() renders synchronously and reads the
// picture back, so the figure is an upper bound of what a redraw on screen costs.
void BM_CloudRedraw(benchmark::State& state) {
  ui::MainWindow window;
  window.OpenProject(Project());
  window.resize(1600, 900);
  window.ShowBrowser();
  ShowExposed(window);
  ui::CloudView* view = window.browser()->cloud()->view();
  if (view == nullptr) {
    state.SkipWithError("no OpenGL on this platform: run under xvfb-run");
    return;
  }
  benchmark::DoNotOptimize(view->grabFramebuffer().width());
  for (auto _ : state) {
    OrbitCamera camera = view->camera();
    camera.Orbit(2.5f, 0.0f);
    view->SetCamera(camera);
    benchmark::DoNotOptimize(view->grabFramebuffer().width());
  }
  state.counters["points"] = static_cast<double>(view->pointCount());
  state.counters["pixels"] = static_cast<double>(view->width() * view->height());
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                             benchmark::Counter::kIsRate);
}

void BM_AnnotateNextPerson(benchmark::State& state) {
  ui::MainWindow window("bench");
  window.OpenProject(Project());
  window.show();
  ui::AnnotateView* view = window.annotateView();
  const int persons = view->queueModel().rowCount();
  int at = 0;
  for (auto _ : state) {
    if (++at >= persons) {
      view->Start();
      at = 0;
    } else {
      view->NextPerson();
    }
    view->repaint();
  }
  state.counters["persons"] = persons;
}

}  // namespace

BENCHMARK(BM_OpenToFirstPaint)->Unit(benchmark::kMillisecond)->MinTime(2);
BENCHMARK(BM_BrowserFrameStep)->Unit(benchmark::kMillisecond)->MinTime(2);
BENCHMARK(BM_AnnotateNextPerson)->Unit(benchmark::kMillisecond)->MinTime(2);
BENCHMARK(BM_CloudRedraw)->Unit(benchmark::kMillisecond)->MinTime(2);

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("DISPLAY")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  QCoreApplication::setOrganizationName("TesseraBench");
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
