#include "app/jobs/train_job.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "app/jobs/box_options.h"
#include "core/util/error.h"
#include "core/util/stopwatch.h"
#include "io/files/model_file.h"
#include "io/files/output_file.h"
#include "tessera/git_commit.h"
#include "tessera/version.h"

namespace tessera {
namespace {

nlohmann::json OptionsJson(const TrainJobOptions& o) {
  return {{"attribute", o.attribute},
          {"feature_set", o.feature_set},
          {"backend", o.learner.backend},
          {"boost", BoostKindName(o.learner.boost.kind)},
          {"weak", o.learner.boost.weak_count},
          {"weight_trim", o.learner.boost.weight_trim},
          {"bins", o.learner.boost.bins},
          {"filter_fraction", o.learner.filter_fraction},
          {"sequences", o.sequences},
          {"frame_step", o.frame_step},
          {"balance", o.balance},
          {"seed", o.seed}};
}

// The rows the model learns from: the chosen sequences, subsampled, labelled, balanced.
std::vector<uint32_t> ChooseRows(const TrainJobOptions& o, const TrainingData& data,
                                 const std::vector<int8_t>& labels, TrainJobResult& result) {
  const std::vector<EvalSample>& samples = data.eval_samples();
  std::vector<uint32_t> rows;
  for (uint32_t i : data.rows()) {
    const bool wanted = o.sequences.empty() || std::find(o.sequences.begin(), o.sequences.end(),
                                                         samples[i].sequence) != o.sequences.end();
    if (wanted) {
      rows.push_back(i);
    } else {
      ++result.outside_sequences;
    }
  }
  LabelledRows labelled = KeepLabelled(rows, labels);
  result.too_few_votes = labelled.too_few_votes;
  result.ties = labelled.ties;
  int64_t yes = 0;
  for (uint32_t r : labelled.rows) yes += labels[r] == 1 ? 1 : 0;
  const auto no = static_cast<int64_t>(labelled.rows.size()) - yes;
  if (yes == 0 || no == 0) {
    throw InputError(o.dataset, "attribute '" + o.attribute + "' has " + std::to_string(yes) +
                                    " yes and " + std::to_string(no) +
                                    " no samples to train on; both are needed");
  }
  rows = o.balance
             ? BalanceByUndersampling(labelled.rows, labels, ProtocolSeed(o.seed, {0x7261696eu}))
             : labelled.rows;
  for (uint32_t r : rows) ++(labels[r] == 1 ? result.positives : result.negatives);
  result.samples = static_cast<int64_t>(rows.size());
  return rows;
}

}  // namespace

void TrainJobOptions::Check() const {
  FeatureSetNamed(feature_set);
  learner.Check();
  data.box.Check();
  if (frame_step < 1) throw std::invalid_argument("--frame-step must be at least 1");
  for (int s : sequences) {
    if (s < 1 || s > 4) throw std::invalid_argument("--sequence takes SRL sequences 1 to 4");
  }
}

std::string ModelProvenance(const std::filesystem::path& dataset, const std::string& dataset_hash,
                            const std::string& options_json, const std::string& backend) {
  return nlohmann::json{
      {"dataset", std::filesystem::absolute(dataset).string()},
      {"dataset_hash", dataset_hash},
      {"options", nlohmann::json::parse(options_json)},
      {"backend", backend},
      {"tool_version", std::string(TESSERA_VERSION) + " (" + TESSERA_GIT_COMMIT + ")"},
      {"created_at", UtcTimeIso()}}
      .dump();
}

void DescribeTrainOptions(TrainJobOptions& o, JobOptions& out) {
  out.Path("--dataset", o.dataset, "the .h5 dataset file (tessera export)", OptionKind::kInputPath,
           true);
  out.Text("--attribute", o.attribute, "the attribute to learn", true);
  out.Path("--out", o.out, "the model file to write (.json)", OptionKind::kOutputPath, true);
  out.Text("--features", o.feature_set,
           "feature set of Fig. 3: baseline, extents, scaling, rgb, hsv, ycbcr, all");
  out.Integer("--weak", o.learner.boost.weak_count, "weak classifiers n_weak");
  out.Choice("--backend", o.learner.backend, {"own", "opencv"}, "own or opencv (cv::ml::Boost)");
  out.Add({"--boost",
           OptionKind::kChoice,
           "real or discrete AdaBoost",
           {"real", "discrete"},
           false,
           [&o] { return std::string(BoostKindName(o.learner.boost.kind)); },
           [&o](const std::string& text) {
             if (text == "real") {
               o.learner.boost.kind = BoostKind::kReal;
             } else if (text == "discrete") {
               o.learner.boost.kind = BoostKind::kDiscrete;
             } else {
               throw InputError("--boost", "'" + text + "' is not real or discrete");
             }
           }});
  out.Integers("--sequence", o.sequences, "train on these SRL sequences only (1-4)");
  out.Integer("--frame-step", o.frame_step, "keep every N-th frame of sequences 2-4, as the paper");
  out.Add({"--no-balance",
           OptionKind::kFlag,
           "train on all labelled samples, unbalanced",
           {},
           false,
           [&o] { return std::string(o.balance ? "false" : "true"); },
           [&o](const std::string& text) { o.balance = text != "true"; }});
  out.Integer("--seed", o.seed, "seed of the balancing");
  DescribeBoxOptions(o.data.box, out);
  out.Path("--cache", o.data.cache_dir,
           "feature cache folder (default $XDG_CACHE_HOME/tessera/features)");
  out.Threads(o.data.threads, o.learner.boost.threads, "threads (0: one per core)");
  out.Flag("--force", o.force, "replace an existing model file");
}

std::vector<std::string> TrainSummary(const TrainJobOptions& o, const TrainJobResult& r) {
  std::vector<std::string> lines;
  char line[1024];
  std::snprintf(line, sizeof line,
                "trained %s on %lld samples (%lld yes, %lld no) with the %s features, %s backend",
                o.attribute.c_str(), static_cast<long long>(r.samples),
                static_cast<long long>(r.positives), static_cast<long long>(r.negatives),
                o.feature_set.c_str(), o.learner.backend.c_str());
  lines.emplace_back(line);
  if (r.too_few_votes + r.ties + r.outside_sequences > 0) {
    std::snprintf(line, sizeof line,
                  "left out %lld samples with too few votes, %lld ties, %lld outside --sequence",
                  static_cast<long long>(r.too_few_votes), static_cast<long long>(r.ties),
                  static_cast<long long>(r.outside_sequences));
    lines.emplace_back(line);
  }
  std::snprintf(line, sizeof line, "voxel filter kept %zu of %zu voxels: %zu columns",
                r.voxels_kept, r.voxels_total, r.columns);
  lines.emplace_back(line);
  std::snprintf(line, sizeof line, "features %.1f s (%s %s), learner %.1f s", r.feature_seconds,
                r.cache_built ? "computed into" : "cached in", r.cache_file.c_str(),
                r.training_seconds);
  lines.emplace_back(line);
  std::set<int64_t> voxels;
  for (const ModelStump& s : r.model.stumps) voxels.insert(static_cast<int64_t>(s.voxel));
  std::snprintf(line, sizeof line, "wrote %s: %zu stumps on %zu voxels", o.out.c_str(),
                r.model.stumps.size(), voxels.size());
  lines.emplace_back(line);
  return lines;
}

JobRun MakeTrainJob() {
  return MakeJobRun("Train", TrainJobOptions{}, &DescribeTrainOptions,
                    [](const TrainJobOptions& o, ProgressSink& progress, std::stop_token stop) {
                      return TrainSummary(o, RunTrain(o, progress, stop));
                    });
}

TrainJobResult RunTrain(const TrainJobOptions& options, ProgressSink& progress,
                        const std::stop_token& stop) {
  try {
    options.Check();
  } catch (const std::invalid_argument& e) {
    throw InputError("options", e.what());
  }
  if (!options.force && std::filesystem::exists(options.out)) {
    throw InputError(options.out, "exists (use --force to replace it)");
  }
  CheckOutputPath(options.out);
  TrainingData::Options data_options = options.data;
  data_options.frame_step = options.frame_step;
  TrainingData data(options.dataset, data_options);
  const std::vector<int8_t>& labels = data.Labels(options.attribute);
  const FeatureSetInfo& features = FeatureSetNamed(options.feature_set);

  TrainJobResult result;
  const std::vector<uint32_t> rows = ChooseRows(options, data, labels, result);
  const auto start = std::chrono::steady_clock::now();
  const FeatureCache& matrix = data.Matrix(features.scaled, progress, stop);
  result.feature_seconds = SecondsSince(start);
  result.cache_built = matrix.was_built();
  result.cache_file = matrix.path();
  ThrowIfStopped(stop);

  progress.Report("training", 0, 1);
  const TrainedBoost trained =
      TrainOnRows(matrix, data.set(), features, rows, LabelsOf(rows, labels), options.learner);
  progress.Report("training", 1, 1);
  result.voxels_total = data.set().voxels.size();
  result.voxels_kept = trained.voxels_kept;
  result.columns = trained.columns;
  result.training_seconds = trained.seconds;

  PreprocessOptions preprocessing;
  preprocessing.scale = features.scaled;
  preprocessing.scale_height = options.data.scale_height;
  result.model = MakeAttributeModel(trained.model, data.set(), options.attribute, features.name,
                                    preprocessing);
  nlohmann::json provenance_options = OptionsJson(options);
  provenance_options["samples"] = result.samples;
  provenance_options["positives"] = result.positives;
  provenance_options["negatives"] = result.negatives;
  provenance_options["voxels_kept"] = result.voxels_kept;
  result.model.provenance_json = ModelProvenance(
      options.dataset, data.dataset_hash(), provenance_options.dump(), options.learner.backend);
  WriteModelFile(options.out, result.model);
  return result;
}

}  // namespace tessera
