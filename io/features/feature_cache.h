#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <stop_token>
#include <string>
#include <vector>

#include "core/boost/boost.h"
#include "core/features/feature_matrix.h"
#include "core/tessellation/tessellation.h"
#include "core/util/progress.h"
#include "io/dataset/dataset_file.h"
#include "io/files/content_hash.h"
#include "io/files/shard_files.h"

namespace tessera {


// The full feature matrix of a dataset file (every sample × every column of FeatureColumn,
// before any filtering), cached on disk and memory-mapped so rounds, attributes and feature sets
// reuse it. Keyed by the dataset's content hash, the tessellation options and the preprocessing;
// a file of another key, a truncated one or one of an older layout is rebuilt, never trusted.
// Layout: docs/feature_cache.md.
class FeatureCache final : public FeatureRows {
 public:
  struct Options {
    std::filesystem::path cache_dir;  // created when missing
    int threads = 0;                  // 0 = one per core; the file is the same whatever the number
    // Dataset rows to compute, ascending (empty: all). An evaluation needs only the frames its
    // subsampling keeps, which makes an SRL-sized set fit on disk; the selection is in the key.
    std::vector<uint32_t> samples;
  };

  // Opens the cache file for this key, computing it first when it is missing or stale (written
  // under a temporary name and renamed when complete). Throws InputError naming the file.
  static FeatureCache OpenOrBuild(const std::filesystem::path& dataset_path,
                                  const DatasetReader& dataset, const TessellationSet& set,
                                  const PreprocessOptions& preprocessing, const Options& options,
                                  ProgressSink& progress, const std::stop_token& stop = {});
  // Computes one shard of the file OpenOrBuild would build, rows [K·S/N, (K+1)·S/N) of its S
  // rows (docs/feature_cache.md, Shards), into `shard_dir` (created when
  // missing), named features-<key hash>.shard-K-of-N.f32cache, written under a temporary name and
  // renamed when complete; a complete shard already there is kept. Returns its path.
  static std::filesystem::path BuildShard(const std::filesystem::path& dataset_path,
                                          const DatasetReader& dataset, const TessellationSet& set,
                                          const PreprocessOptions& preprocessing,
                                          const Options& options, Shard shard,
                                          const std::filesystem::path& shard_dir,
                                          ProgressSink& progress, const std::stop_token& stop = {});
  // Joins the N shards of one run in `shard_dir` into the very file OpenOrBuild would have built,
  // in `cache_dir`. Refuses with an InputError, writing nothing, when a shard is missing,
  // incomplete or of another run (other options or dataset). Returns the file's path.
  static std::filesystem::path MergeShards(const std::filesystem::path& shard_dir,
                                           const std::filesystem::path& cache_dir);
  FeatureCache(FeatureCache&&) noexcept;
  FeatureCache& operator=(FeatureCache&&) noexcept;
  ~FeatureCache() override;

  size_t rows() const override;     // samples of the dataset (rows are dataset rows)
  size_t columns() const override;  // FeatureColumnCount(set)
  void Gather(size_t row, std::span<const uint32_t> columns, std::span<float> out) const override;
  // Memory-mapped; std::out_of_range for a row outside the selection.
  std::span<const float> Row(size_t row) const;
  bool Holds(size_t row) const;  // whether the row was selected
  const std::filesystem::path& path() const;
  bool was_built() const;  // computed by this call rather than found

 private:
  FeatureCache();
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tessera
