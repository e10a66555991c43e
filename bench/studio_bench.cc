// Issue 14's speed targets for the Studio, on the offscreen platform with the real widgets:
// opening a project to its first paint, a frame step in the recording browser (decode, draw RGB
// and depth, paint), and the next person in Annotate with the gallery shown. The project is
// sample_data/detect.json with seed 3 (20 Kinect v1 640x480 recordings of 30 frames, 12 persons),
// generated and imported once per machine. Run: build/release/bench/tessera_studio_bench
#include <benchmark/benchmark.h>

#include <QApplication>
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

int main(int argc, char** argv) {
  qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  QCoreApplication::setOrganizationName("TesseraBench");
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
