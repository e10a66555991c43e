#pragma once

// `tessera evaluate --shard K/N --shard-dir DIR` and `tessera merge evaluate`: the evaluation's
// items (a model to train and score: attribute, round, and the cells sharing that model) taken
// every N-th from K, without the project, and joined into the experiment one run would have
// stored (docs/scaling.md, Evaluate).

#include <filesystem>
#include <stop_token>
#include <string>

#include "app/jobs/evaluate_job.h"
#include "app/jobs/job_options.h"
#include "core/util/progress.h"
#include "io/files/shard_files.h"

namespace tessera {

struct EvaluateShardResult {
  std::filesystem::path file;
  size_t items = 0;        // of this shard
  size_t total_items = 0;  // of the whole run
  double seconds = 0.0;
};

// The items of `options.shard` into options.shard_dir/evaluate-<run>.shard-K-of-N.json, written
// under a temporary name and renamed when complete. Reads no project.
EvaluateShardResult RunEvaluateShard(const EvaluateOptions& options, ProgressSink& progress,
                                     const std::stop_token& stop = {});

struct MergeEvaluateOptions {
  std::filesystem::path shard_dir;
  std::filesystem::path project;
  std::string name;  // experiment name; empty: "evaluate-<UTC date and time>"
};
void DescribeMergeEvaluateOptions(MergeEvaluateOptions& options, JobOptions& out);

// Checks every shard (one run, none missing, the same options, the dataset unchanged) before it
// stores the experiment, in one transaction; InputError naming what is wrong otherwise.
EvaluateResult RunMergeEvaluate(const MergeEvaluateOptions& options, ProgressSink& progress);

}  // namespace tessera
