// train-detector, detect and evaluate-detector: the person and hand detector (docs/detection.md).
#include <cstdio>
#include <memory>

#include "app/cli/commands.h"
#include "app/cli/job_options_cli.h"
#include "app/jobs/detect_job.h"
#include "app/jobs/evaluate_detector_job.h"
#include "app/jobs/train_detector_job.h"
#include "core/util/error.h"

namespace tessera::cli {
namespace {

using nlohmann::json;

detection::CoefficientForm ParseForm(const std::string& name) {
  if (name == "complex") return detection::CoefficientForm::kComplex;
  if (name == "magnitude") return detection::CoefficientForm::kMagnitude;
  throw InputError("--coefficients", "'" + name + "' is not complex or magnitude");
}

detection::FeatureKind ParseFeatures(const std::string& name) {
  try {
    return detection::ParseFeatureKind(name);
  } catch (const std::invalid_argument& e) {
    throw InputError("--features", e.what());
  }
}

json Vector(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

void RegisterTrainDetector(CLI::App& app, Context& context) {
  auto* cmd =
      app.add_subcommand("train-detector", "train the person detector on a project's ground truth");
  AddProjectOptions(*cmd, context);
  struct Args {
    TrainDetectorOptions options;
    std::string features = "frontal", coefficients = "complex";
  };
  auto args = std::make_shared<Args>();
  TrainDetectorOptions& o = args->options;
  cmd->add_option("--out", o.out, "the detector model file to write (.json)")->required();
  cmd->add_option("--recording", o.recordings,
                  "recording ids, repeated or comma-separated (default: all with ground truth)")
      ->delimiter(',')
      ->allow_extra_args(false);
  cmd->add_option("--features", args->features, "frontal (default), width or both");
  cmd->add_option("--coefficients", args->coefficients,
                  "Fourier coefficients as complex (real and imaginary parts, default) or "
                  "magnitude");
  cmd->add_option("--frame-step", o.frame_step, "train on every N-th frame (default 1)");
  cmd->add_option("--seed", o.svm.seed, "seed of the cross-validation folds (default 1)");
  cmd->add_option("--threads", o.threads, "threads (default: one per core)");
  cmd->add_flag("--force", o.force, "replace an existing model file");
  cmd->callback([&context, args] {
    TrainDetectorOptions options = args->options;
    options.project = context.ProjectPath();
    options.detector.features.kind = ParseFeatures(args->features);
    options.detector.features.form = ParseForm(args->coefficients);
    const TrainDetectorResult r = [&] {
      TerminalProgress progress(context);
      return RunTrainDetector(options, progress, context.stop.get_token());
    }();
    if (context.json) {
      PrintJson({{"out", options.out.string()},
                 {"features", args->features},
                 {"coefficients", args->coefficients},
                 {"training", json::parse(DetectorTrainingJson(r))},
                 {"candidate_seconds", r.candidate_seconds},
                 {"training_seconds", r.training_seconds}});
    } else if (!context.quiet) {
      std::printf(
          "%lld candidates (%lld persons) in %lld frames of %zu recordings; %lld on "
          "mannequins left out\n",
          static_cast<long long>(r.candidates), static_cast<long long>(r.positives),
          static_cast<long long>(r.frames), r.recordings.size(),
          static_cast<long long>(r.on_mannequins));
      std::printf(
          "SVM (%s features, %s coefficients): C %g, gamma %g by %d-fold "
          "cross-validation, %zu support vectors\n",
          args->features.c_str(), args->coefficients.c_str(), r.svm.c, r.svm.gamma,
          options.svm.folds, r.svm.svm.SupportVectors());
      std::printf("wrote %s (candidates %.1f s, training %.1f s)\n", options.out.c_str(),
                  r.candidate_seconds, r.training_seconds);
    }
  });
}

json DetectionJson(const FoundDetection& d) {
  json hands = json::array();
  for (const Hand& h : d.hands) {
    json hand = {{"side", h.side}, {"world", Vector(*h.world)}};
    if (h.pixel) hand["pixel"] = {h.pixel->x(), h.pixel->y()};
    if (h.confidence) hand["confidence"] = *h.confidence;
    hands.push_back(hand);
  }
  return {{"box", {d.box.x0, d.box.y0, d.box.x1, d.box.y1}},
          {"head_top", Vector(d.head_top)},
          {"centroid", Vector(d.centroid)},
          {"score", d.score},
          {"hands", hands}};
}

void PrintFiles(const std::vector<DetectedCloud>& clouds, bool as_json) {
  if (as_json) {
    json list = json::array();
    for (const DetectedCloud& c : clouds) {
      json detections = json::array();
      for (const FoundDetection& d : c.detections) detections.push_back(DetectionJson(d));
      list.push_back({{"source", c.source.string()}, {"detections", detections}});
    }
    PrintJson({{"clouds", list}});
    return;
  }
  for (const DetectedCloud& c : clouds) {
    std::printf("%s: %zu persons\n", c.source.c_str(), c.detections.size());
    for (const FoundDetection& d : c.detections) {
      std::printf("  head top %.2f %.2f %.2f  score %+.3f  box %d,%d-%d,%d  %zu hands\n",
                  d.head_top.x(), d.head_top.y(), d.head_top.z(), d.score, d.box.x0, d.box.y0,
                  d.box.x1, d.box.y1, d.hands.size());
    }
  }
}

void PrintDetect(const DetectResult& r, bool as_json) {
  if (as_json) {
    json list = json::array();
    for (const DetectedRecording& d : r.recordings) {
      json inherited = json::array();
      for (const auto& [track, person] : d.inherited)
        inherited.push_back({{"track", track}, {"person", person}});
      list.push_back(
          {{"recording", d.recording_id},
           {"frames", d.frames},
           {"detections", d.detections},
           {"tracks", d.tracks},
           {"hands", d.hands},
           {"replaced", {{"detections", d.replaced_detections}, {"tracks", d.replaced_tracks}}},
           {"inherited", inherited},
           {"dropped_persons", d.dropped_persons}});
    }
    json out = {
        {"recordings", list},
        {"frames", r.frames},
        {"seconds", r.seconds},
        {"frames_per_second", r.seconds > 0 ? static_cast<double>(r.frames) / r.seconds : 0.0}};
    if (!r.shard_file.empty()) out["shard_file"] = r.shard_file.string();
    PrintJson(out);
    return;
  }
  for (const std::string& line : DetectSummary(r)) std::printf("%s\n", line.c_str());
}

void RegisterDetect(CLI::App& app, Context& context) {
  auto* cmd = app.add_subcommand(
      "detect", "find persons, hands and tracks in a project's recordings, or in PCD files");
  AddProjectOptions(*cmd, context);
  auto args = std::make_shared<DescribedCommand<DetectOptions>>(*cmd, &DescribeDetectOptions);
  auto inputs = std::make_shared<std::vector<std::filesystem::path>>();
  cmd->add_option("INPUT", *inputs,
                  "organized PCD files or folders of them: detect there, without a project");
  cmd->callback([&context, args, inputs] {
    DetectOptions options = args->Parsed();
    if (!inputs->empty()) {
      if (!options.recordings.empty())
        throw InputError("--recording", "names project recordings; PCD inputs have none");
      const DetectFilesOptions files{options.model, options.detector, *inputs, options.threads};
      const std::vector<DetectedCloud> clouds = [&] {
        TerminalProgress progress(context);
        return RunDetectFiles(files, progress, context.stop.get_token());
      }();
      if (!context.quiet || context.json) PrintFiles(clouds, context.json);
      return;
    }
    options.project = context.ProjectPath();
    const DetectResult r = [&] {
      TerminalProgress progress(context);
      return RunDetect(options, progress, context.stop.get_token());
    }();
    if (!context.quiet || context.json) PrintDetect(r, context.json);
  });
}

}  // namespace

void RegisterDetection(CLI::App& app, Context& context) {
  RegisterTrainDetector(app, context);
  RegisterDetect(app, context);
  RegisterEvaluateDetector(app, context);
}

}  // namespace tessera::cli
