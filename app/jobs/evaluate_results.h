#pragma once

// Private to the evaluate job: what the rounds of each cell give, and the results JSON the
// experiment stores (docs/evaluation.md, What an experiment stores).

#include <cmath>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/jobs/evaluate_job.h"
#include "app/jobs/evaluate_splits.h"

namespace tessera {

// Why a round (or a whole cell) has no result.
inline constexpr const char* kSkipOneClassInTraining = "one_class_in_training";
inline constexpr const char* kSkipNoTestSamples = "no_test_samples";
inline constexpr const char* kSkipHogNotApplicable = "hog_not_applicable";
inline constexpr const char* kSkipNoSplitLists = "no_split_lists";

// What one round of one cell gives.
struct CellRound {
  int round = 0;
  std::string split;               // --splits: the key of the round's pair of lists
  std::string skipped;             // why the round has no result; empty when it has one
  double accuracy = std::nan("");  // on the balanced test set (the paper's figure)
  BinaryCounts balanced, frames, persons;
  int64_t train_samples = 0;
  double train_accuracy = std::nan("");
  // The voxels (indexes into the experiment's tessellation set) the round's boosting model
  // splits on, with its stumps in each: what the Studio draws over a failure (docs/evaluation.md).
  std::map<int64_t, int64_t> voxels;
};

// Everything an attribute's cells give over the rounds.
struct AttributeRun {
  std::string attribute;
  const std::vector<int8_t>* labels = nullptr;                  // the dataset's sample labels
  std::map<std::string, std::vector<CellRound>> rounds;         // cell key -> every round
  std::map<std::string, std::map<std::string, int64_t>> usage;  // cell key -> feature -> stumps
  std::map<std::string, nlohmann::json> distance_bins;          // cell key -> bins
  std::map<std::string, int64_t> models;                        // cell key -> models trained
  LabelledRows left_out;
};

// Adds the test frames of one round to 0.5 m distance bins (the accuracy-against-distance chart).
void AddDistances(nlohmann::json& bins, const std::vector<EvalSample>& samples,
                  const std::vector<uint32_t>& rows, const std::vector<double>& scores,
                  const std::vector<int8_t>& labels);

// What the whole run stores. `split_rounds` is empty unless the run used --splits.
struct ResultsInput {
  const EvaluateOptions& options;
  const std::vector<EvalCell>& cells;
  const std::vector<AttributeRun>& runs;
  const TrainingData& data;
  bool hog_available = false;
  const std::vector<SplitRound>& split_rounds;
  const std::vector<std::string>& warnings;
};
nlohmann::json ResultsJson(const ResultsInput& in);

}  // namespace tessera
