#pragma once

#include <cstdint>
#include <filesystem>
#include <stop_token>
#include <string>
#include <vector>

#include "app/jobs/job_options.h"
#include "app/jobs/training.h"
#include "core/classifier/attribute_model.h"
#include "core/util/progress.h"

namespace tessera {

// `tessera train`: one attribute classifier on a dataset file, written as a model file.
struct TrainJobOptions {
  std::filesystem::path dataset;
  std::string attribute;
  std::filesystem::path out;
  std::string feature_set = "ycbcr";  // Fig. 3 names (core/features/feature_sets.h)
  LearnerOptions learner;
  TrainingData::Options data;
  std::vector<int> sequences;  // SRL sequences to train on; empty = every sample
  int frame_step = 5;          // sequences 2-4 subsampled as in the evaluation protocol
  bool balance = true;         // undersample the majority class (the paper's protocol)
  uint64_t seed = 1;
  bool force = false;  // replace an existing model file
  void Check() const;  // throws std::invalid_argument
};

struct TrainJobResult {
  AttributeModel model;
  int64_t samples = 0;  // trained on
  int64_t positives = 0, negatives = 0;
  int64_t too_few_votes = 0, ties = 0;  // left out
  int64_t outside_sequences = 0;        // left out by --sequence
  size_t voxels_total = 0, voxels_kept = 0, columns = 0;
  double feature_seconds = 0.0, training_seconds = 0.0;
  bool cache_built = false;
  std::filesystem::path cache_file;
};

// The training's options as the CLI and the Studio's dialog offer them (job_options.h).
void DescribeTrainOptions(TrainJobOptions& options, JobOptions& out);

// What a training did, as the CLI prints it and the Studio shows it.
std::vector<std::string> TrainSummary(const TrainJobOptions& options, const TrainJobResult& result);

// The training as a Studio dialog runs it (job_options.h).
JobRun MakeTrainJob();

// Validates everything (dataset, attribute, output path) before any work; throws InputError.
TrainJobResult RunTrain(const TrainJobOptions& options, ProgressSink& progress,
                        const std::stop_token& stop = {});

// The provenance object of a model (dataset and its hash, options, tool version, UTC date).
std::string ModelProvenance(const std::filesystem::path& dataset, const std::string& dataset_hash,
                            const std::string& options_json, const std::string& backend);

}  // namespace tessera
