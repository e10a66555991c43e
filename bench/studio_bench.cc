// Issue 14's speed targets for the Studio with the real widgets: opening a project (and the
// SRL-sized one) to its first paint, a frame step in the recording browser (decode, back-project,
// draw RGB, depth and the 3D view, paint), the next person in Annotate with the gallery and the
// crop's 3D view shown, and a redraw of the 3D view of a 640x480 frame as the camera orbits. The
// project is sample_data/detect.json with seed 3 (20 Kinect v1 640x480 recordings of 30 frames, 12
// persons), generated and imported once per machine. The 3D view needs OpenGL, so run it under an X
// server:
//   xvfb-run -a -s "-screen 0 1600x1000x24" build/release/bench/tessera_studio_bench
// Without a display it runs on the offscreen platform, where the 3D view is left out.
#include <benchmark/benchmark.h>

#include <QApplication>
#include <QWindow>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "app/jobs/annotation.h"
#include "bench/bench_project.h"
#include "io/pcd/pcd_file.h"
#include "ui/main_window.h"

namespace fs = std::filesystem;
using namespace tessera;

namespace {

QString Project() {
  static const fs::path project = bench::GeneratedProject(
      fs::temp_directory_path() / "tessera-studio-bench", "detect.json", 3, [](const fs::path&) {});
  return QString::fromStdString(project.string());
}

// A project of the SRL dataset's size (137 persons of 118 subjects, 4 sequences each, 42,196 crop
// frames, 3 annotators' votes on the 5 attributes), written straight into the database: what
// opening it costs is the database's and the first person's, not the rendering of 42,000 synthetic
// crops. Every frame names one crop file of a standing person (8,000 points), so the gallery and
// the 3D view read a real PCD. Made once per machine.
QString SrlSizedProject() {
  static const fs::path project = [] {
    const fs::path root = fs::temp_directory_path() / "tessera-studio-srl-bench";
    const fs::path file = root / "project.db";
    if (fs::exists(root / "complete")) return file;
    fs::remove_all(root);
    fs::create_directories(root);
    PointCloud crop;
    for (int i = 0; i < 8000; ++i) {
      const double a = 0.37 * i, z = 1.75 * (i % 400) / 400.0;
      crop.xyz.insert(crop.xyz.end(),
                      {static_cast<float>(0.18 * std::cos(a)),
                       static_cast<float>(0.22 * std::sin(a)), static_cast<float>(z)});
      crop.rgb.insert(crop.rgb.end(), {static_cast<uint8_t>(60 + i % 150), 90, 140});
    }
    crop.width = static_cast<int>(crop.size());
    crop.height = 1;
    WritePcd(root / "crop.pcd", crop, PcdEncoding::kBinary);
    ProjectDatabase::Create(file);
    auto db = ProjectDatabase::Open(file, ProjectDatabase::Access::kWrite);
    for (int p = 0; p < 137; ++p) {
      char code[32], subject[32];
      std::snprintf(code, sizeof code, "srl_person_%03d", p + 1);
      std::snprintf(subject, sizeof subject, "srl_subject_%03d", p % 118 + 1);
      for (int sequence = 1; sequence <= 4; ++sequence) {
        RecordingIndex index;
        index.format = RecordingFormat::kSrl;
        index.root = root;
        index.name = std::string(code) + "_seq" + std::to_string(sequence);
        index.dataset = "srl_bench";
        index.sensor = "kinect_v2";
        index.sequence_kind = "srl_" + std::to_string(sequence);
        index.frames_are_crops = true;
        index.persons = {{code, subject}};
        for (long f = 0; f < 77; ++f) {
          FrameEntry entry;
          entry.index = f;
          entry.timestamp = 0.2 * static_cast<double>(f);
          entry.sequence = sequence;
          entry.cloud = "crop.pcd";
          PersonObservation seen;
          seen.person_code = code;
          seen.distance = 1.5 + 0.02 * static_cast<double>(f);
          entry.persons.push_back(seen);
          index.frames.push_back(entry);
        }
        db.AddRecording(index, {});
      }
    }
    std::vector<VoteEdit> votes;
    uint32_t state = 7;
    for (const PersonRow& person : db.Persons())
      for (const AttributeRow& attribute : VotedAttributes(db))
        for (const char* annotator : {"annotator_1", "annotator_2", "annotator_3"}) {
          state = state * 1664525u + 1013904223u;  // a fixed pseudo-random sequence of answers
          const VoteValue value = (state >> 24) % 10 == 0  ? VoteValue::kUnsure
                                  : (state >> 16) % 2 == 0 ? VoteValue::kYes
                                                           : VoteValue::kNo;
          votes.push_back({annotator, person.code, attribute.name, value});
        }
    db.ApplyVoteEdits(votes);
    std::ofstream(root / "complete") << "done\n";
    return file;
  }();
  return QString::fromStdString(project.string());
}

// The SRL-sized project opened by an annotator: Annotate with the queue of 137 persons, their
// labels, the first person's gallery and 3D crop, painted once.
void BM_OpenSrlSizedToFirstPaint(benchmark::State& state) {
  const QString project = SrlSizedProject();
  for (auto _ : state) {
    ui::MainWindow window("bench");
    window.OpenProject(project);
    window.show();
    benchmark::DoNotOptimize(window.grab().width());
  }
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
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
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
BENCHMARK(BM_OpenSrlSizedToFirstPaint)->Unit(benchmark::kMillisecond)->MinTime(2);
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
