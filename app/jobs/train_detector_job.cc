#include "app/jobs/train_detector_job.h"

#include <chrono>
#include <nlohmann/json.hpp>

#include "app/jobs/training.h"
#include "core/util/error.h"
#include "core/util/stopwatch.h"
#include "io/files/detector_model_file.h"
#include "io/files/output_file.h"
#include "tessera/git_commit.h"
#include "tessera/version.h"

namespace tessera {

void TrainDetectorOptions::Check() const {
  if (frame_step < 1) throw std::invalid_argument("--frame-step must be at least 1");
  if (threads < 0) throw std::invalid_argument("--threads must be 0 (one per core) or more");
  if (!(head_radius > 0.0)) throw std::invalid_argument("the head radius must be positive");
  if (svm.folds < 2) throw std::invalid_argument("cross-validation needs at least 2 folds");
}

std::string DetectorTrainingJson(const TrainDetectorResult& r) {
  nlohmann::json grid = nlohmann::json::array();
  for (const detection::SvmGridPoint& p : r.svm.grid)
    grid.push_back({{"c", p.c},
                    {"gamma", p.gamma},
                    {"f1", p.f1},
                    {"precision", p.precision},
                    {"recall", p.recall}});
  return nlohmann::json{{"recordings", r.recordings},
                        {"frames", r.frames},
                        {"candidates", r.candidates},
                        {"positives", r.positives},
                        {"left_out_on_mannequins", r.on_mannequins},
                        {"svm_training_samples", r.svm.positives + r.svm.negatives},
                        {"c", r.svm.c},
                        {"gamma", r.svm.gamma},
                        {"support_vectors", r.svm.svm.SupportVectors()},
                        {"cross_validation", grid}}
      .dump();
}

TrainDetectorResult RunTrainDetector(const TrainDetectorOptions& options, ProgressSink& progress,
                                     const std::stop_token& stop) {
  try {
    options.Check();
  } catch (const std::invalid_argument& e) {
    throw InputError("options", e.what());
  }
  if (!options.force && std::filesystem::exists(options.out))
    throw InputError(options.out, "exists (use --force to replace it)");
  CheckOutputPath(options.out);
  const auto db = ProjectDatabase::Open(options.project, ProjectDatabase::Access::kRead);
  const std::vector<RecordingRow> recordings =
      DetectorRecordings(db, options.recordings, /*need_truth=*/true);
  TrainDetectorResult result;
  for (const RecordingRow& r : recordings) result.recordings.push_back(r.id);
  const auto start = std::chrono::steady_clock::now();
  const std::vector<FrameSelection> frames = SelectFrames(db, recordings, options.frame_step);
  const LabelledCandidates data =
      CollectCandidates(frames, TruthOfFrames(db, frames), options.detector, options.head_radius,
                        options.threads, progress, stop);
  result.candidate_seconds = SecondsSince(start);
  result.frames = data.frames;
  result.candidates = static_cast<int64_t>(data.labels.size());
  result.positives = data.positives();
  result.on_mannequins = data.on_mannequins;
  if (result.positives == 0 || result.positives == result.candidates)
    throw InputError(options.project, "the training frames gave " +
                                          std::to_string(result.positives) + " person and " +
                                          std::to_string(result.candidates - result.positives) +
                                          " other candidates: both are needed");
  progress.Report("training the SVM", 0, 0);
  const auto train_start = std::chrono::steady_clock::now();
  detection::SvmTrainingOptions svm = options.svm;
  svm.threads = options.threads;
  result.svm = TrainDetectorSvm(data, options.detector.features, svm, stop);
  result.training_seconds = SecondsSince(train_start);
  result.model.options = options.detector;
  result.model.svm = result.svm.svm;
  result.model.training_json = DetectorTrainingJson(result);
  result.model.provenance_json = nlohmann::json{
      {"project", std::filesystem::absolute(options.project).string()},
      {"tool_version", std::string(TESSERA_VERSION) + " (" + TESSERA_GIT_COMMIT + ")"},
      {"created_at", UtcTimeIso()}}.dump();
  WriteDetectorModelFile(options.out, result.model);
  return result;
}

}  // namespace tessera
