#include "app/jobs/train_job.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/util/error.h"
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
  result.feature_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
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
