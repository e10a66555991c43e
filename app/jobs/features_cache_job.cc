#include "app/jobs/features_cache_job.h"

#include <chrono>

#include "app/jobs/box_options.h"
#include "core/features/feature_sets.h"
#include "core/util/error.h"
#include "core/util/stopwatch.h"

namespace tessera {

void FeaturesCacheJobOptions::Check() const {
  if (dataset.empty()) throw InputError("--dataset", "no dataset file given");
  try {
    FeatureSetNamed(feature_set);
  } catch (const std::invalid_argument& e) {
    throw InputError("--features", e.what());
  }
  CheckShardOptions(shard, shard_dir);
  if (data.frame_step < 1) throw InputError("--frame-step", "must be 1 or more");
  if (data.threads < 0) throw InputError("--threads", "must be 0 (one per core) or more");
}

void DescribeFeaturesCacheOptions(FeaturesCacheJobOptions& o, JobOptions& out) {
  out.Path("--dataset", o.dataset, "the .h5 dataset file (tessera export)", OptionKind::kInputPath,
           true);
  out.Text("--features", o.feature_set,
           "feature set of Fig. 3 (its z scaling decides the matrix): baseline, extents, "
           "scaling, rgb, hsv, ycbcr, all");
  out.Integer("--frame-step", o.data.frame_step,
              "keep every N-th frame of sequences 2-4, as train and evaluate do");
  DescribeBoxOptions(o.data.box, out);
  out.Path("--cache", o.data.cache_dir,
           "feature cache folder (default $XDG_CACHE_HOME/tessera/features)");
  out.Integer("--threads", o.data.threads, "threads (0: one per core)");
  out.Text("--shard", o.shard, "compute only shard K of N (0-based K), e.g. 2/8");
  out.Path("--shard-dir", o.shard_dir, "where shards are written (shared by all of them)",
           OptionKind::kOutputPath);
}

FeaturesCacheJobResult RunFeaturesCache(const FeaturesCacheJobOptions& options,
                                        ProgressSink& progress, const std::stop_token& stop) {
  options.Check();
  const auto start = std::chrono::steady_clock::now();
  const bool scaled = FeatureSetNamed(options.feature_set).scaled;
  TrainingData data(options.dataset, options.data);
  FeaturesCacheJobResult result;
  result.rows = data.rows().size();
  if (options.shard.empty()) {
    const FeatureCache& matrix = data.Matrix(scaled, progress, stop);
    result.file = matrix.path();
    result.built = matrix.was_built();
  } else {
    result.file = data.MatrixShard(scaled, ParseShard("--shard", options.shard), options.shard_dir,
                                   progress, stop);
  }
  result.seconds = SecondsSince(start);
  return result;
}

void DescribeMergeFeaturesCacheOptions(MergeFeaturesCacheOptions& o, JobOptions& out) {
  out.Path("--shard-dir", o.shard_dir, "the folder the shards were written into",
           OptionKind::kInputPath, true);
  out.Path("--cache", o.cache_dir,
           "feature cache folder (default $XDG_CACHE_HOME/tessera/features)",
           OptionKind::kOutputPath);
}

std::filesystem::path RunMergeFeaturesCache(const MergeFeaturesCacheOptions& options) {
  return FeatureCache::MergeShards(
      options.shard_dir, options.cache_dir.empty() ? DefaultFeatureCacheDir() : options.cache_dir);
}

}  // namespace tessera
