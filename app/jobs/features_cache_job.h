#pragma once

#include <filesystem>
#include <stop_token>
#include <string>
#include <vector>

#include "app/jobs/job_options.h"
#include "app/jobs/training.h"
#include "core/util/progress.h"

namespace tessera {

// `tessera features-cache`: the feature matrix a training or an evaluation of this feature set
// reads (the same rows: every frame of sequence 1, every --frame-step-th of sequences 2-4),
// computed into the cache ahead of them, whole or as shard K of N (docs/feature_cache.md, Shards).
struct FeaturesCacheJobOptions {
  std::filesystem::path dataset;
  std::string feature_set = "ycbcr";  // only whether the z scaling runs matters
  TrainingData::Options data;
  std::string shard;  // "K/N"; empty: the whole file into the cache
  std::filesystem::path shard_dir;
  void Check() const;  // throws InputError
};

struct FeaturesCacheJobResult {
  std::filesystem::path file;
  size_t rows = 0;     // of the whole matrix
  bool built = false;  // computed now rather than found (whole files only)
  double seconds = 0.0;
};

void DescribeFeaturesCacheOptions(FeaturesCacheJobOptions& options, JobOptions& out);
FeaturesCacheJobResult RunFeaturesCache(const FeaturesCacheJobOptions& options,
                                        ProgressSink& progress, const std::stop_token& stop = {});

// `tessera merge features-cache`: the shards of one run joined into the cache file.
struct MergeFeaturesCacheOptions {
  std::filesystem::path shard_dir;
  std::filesystem::path cache_dir;  // empty: DefaultFeatureCacheDir()
};
void DescribeMergeFeaturesCacheOptions(MergeFeaturesCacheOptions& options, JobOptions& out);
std::filesystem::path RunMergeFeaturesCache(const MergeFeaturesCacheOptions& options);

}  // namespace tessera
