#pragma once

#include <cstdint>
#include <filesystem>
#include <stop_token>
#include <string>
#include <vector>

#include "app/jobs/job_options.h"
#include "app/jobs/training.h"
#include "core/evaluation/protocol.h"
#include "core/util/progress.h"

namespace tessera {

// `tessera evaluate`: the first paper's protocol (Sec. V) on a dataset file, stored as an
// experiment in the project (docs/evaluation.md).

// One column of the report: a method (ours = tessellation boosting, hog = the HOG baseline), the
// feature set for ours, and the subset.
struct EvalCell {
  std::string method;    // "ours" | "hog"
  std::string features;  // feature set name for ours, "" for hog
  Subset subset = Subset::kSequence1;
  std::string Key() const;  // "ours/ycbcr/seq1", "hog/seq1-4"
};

// demo: ours with Y'CbCr and HOG on the four subsets. paper: Fig. 3 (every feature set and HOG on
// sequence 1) and Fig. 4 (HOG, baseline and Y'CbCr on the four subsets). Throws
// std::invalid_argument for another name.
std::vector<EvalCell> GridCells(const std::string& grid);

struct EvaluateOptions {
  std::filesystem::path project;
  std::filesystem::path dataset;
  std::vector<std::string> attributes;  // empty: every attribute of the dataset file
  std::string grid = "demo";
  ProtocolOptions protocol;
  LearnerOptions learner;
  TrainingData::Options data;
  std::string name;  // experiment name; empty: "evaluate-<UTC date and time>"
  // The official SRL split lists (docs/evaluation.md, Official split lists): each pair of lists
  // is one round of its category on its subset, in place of random sub-sampling. Empty: none.
  std::filesystem::path splits;
  // --shard K/N with --shard-dir: only the items of shard K (app/jobs/evaluate_shards.h).
  std::string shard;
  std::filesystem::path shard_dir;
  void Check() const;  // throws std::invalid_argument, or InputError naming the option
};

// The evaluation's options as the CLI and the Studio's dialog offer them (job_options.h), bound
// to `options`; the project comes from the caller.
void DescribeEvaluateOptions(EvaluateOptions& options, JobOptions& out);

struct EvaluateResult {
  int64_t experiment_id = 0;
  std::string name;
  std::string results_json;  // what the experiment stores (docs/evaluation.md)
  int64_t predictions = 0;
  double seconds = 0.0;
  std::vector<std::string> warnings;  // also in the results JSON: unmatched list entries, ...
};

// Reads the dataset (and the split lists) and checks the project before any work; stores the
// experiment with all its predictions in one transaction at the end (an interrupted run stores
// nothing).
EvaluateResult RunEvaluate(const EvaluateOptions& options, ProgressSink& progress,
                           const std::stop_token& stop = {});

// What an evaluation did, as the CLI prints it and the Studio shows it: the experiment, then each
// attribute's cells with their accuracy (mean ± std over the rounds, per person).
std::vector<std::string> EvaluateSummary(const EvaluateResult& result);

// The evaluation as a Studio dialog runs it (job_options.h), over a new EvaluateOptions of
// `project`.
JobRun MakeEvaluateJob(const std::filesystem::path& project);

}  // namespace tessera
