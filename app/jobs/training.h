#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <stop_token>
#include <string>
#include <vector>

#include "core/boost/boost.h"
#include "core/evaluation/protocol.h"
#include "core/features/feature_sets.h"
#include "core/tessellation/tessellation.h"
#include "core/util/progress.h"
#include "io/dataset/dataset_file.h"
#include "io/features/feature_cache.h"

namespace tessera {

// What training and evaluation share: a dataset file, its tessellations and its cached feature
// matrices (one unscaled, one with the III-D scaling; each built on first use).
class TrainingData {
 public:
  struct Options {
    TessellationOptions box;
    double scale_height = 1.8;
    std::filesystem::path cache_dir;  // empty: DefaultFeatureCacheDir()
    int threads = 0;
    // The protocol's subsampling of sequences 2-4: the matrices hold only the rows it keeps.
    int frame_step = 5;
  };
  // Throws InputError naming the file when it is not a readable dataset.
  TrainingData(std::filesystem::path dataset, Options options);

  const std::filesystem::path& dataset_path() const { return dataset_path_; }
  const DatasetReader& dataset() const { return dataset_; }
  const TessellationSet& set() const { return set_; }
  const Options& options() const { return options_; }
  // The feature matrix with or without the z scaling, computed when not cached yet; it holds the
  // rows of `rows()`.
  const FeatureCache& Matrix(bool scaled, ProgressSink& progress, const std::stop_token& stop);
  // Shard `shard` of that matrix's file, written into `shard_dir` (FeatureCache::BuildShard).
  std::filesystem::path MatrixShard(bool scaled, Shard shard,
                                    const std::filesystem::path& shard_dir, ProgressSink& progress,
                                    const std::stop_token& stop);
  // Content hash, computed once; `memo_dir` (a shard folder) keeps it for other processes
  // (FileContentHash).
  const std::string& dataset_hash(const std::filesystem::path& memo_dir = {});

  // The protocol's view of the samples (person, subject, sequence, frame, distance).
  const std::vector<EvalSample>& eval_samples() const { return eval_samples_; }
  // The rows the frame subsampling keeps (SubsampleFrames with options().frame_step).
  const std::vector<uint32_t>& rows() const { return rows_; }
  // Replaces those rows (ascending, each below the sample count) before the first Matrix call:
  // official split lists are subsampled already and name the rows themselves.
  void SelectRows(std::vector<uint32_t> rows);
  int subject_count() const { return subject_count_; }
  // Sample label codes of an attribute; InputError naming the file when it has no such attribute.
  const std::vector<int8_t>& Labels(const std::string& attribute) const;

 private:
  std::filesystem::path dataset_path_;
  Options options_;
  DatasetReader dataset_;
  TessellationSet set_;
  PreprocessOptions Preprocessing(bool scaled) const;

  std::optional<FeatureCache> matrices_[2];
  std::string hash_;
  std::vector<EvalSample> eval_samples_;
  std::vector<uint32_t> rows_;
  int subject_count_ = 0;
};

// The current UTC time, ISO 8601 (2026-12-13T20:50:02Z): model provenance, experiment names.
std::string UtcTimeIso();

// ${XDG_CACHE_HOME:-$HOME/.cache}/tessera/features, or ./.tessera-cache when neither is set.
std::filesystem::path DefaultFeatureCacheDir();

struct LearnerOptions {
  BoostOptions boost;
  std::string backend = "own";   // "own" | "opencv"
  double filter_fraction = 0.3;  // III-D voxel filter
  void Check() const;            // throws std::invalid_argument
};

struct TrainedBoost {
  BoostModel model;
  size_t voxels_kept = 0;  // after the voxel filter on the training rows
  size_t columns = 0;      // the learner's columns: voxels kept × the set's features
  double seconds = 0.0;    // learner only
};

// The feature set's columns of the voxels the filter keeps on `rows` (training rows only).
std::vector<uint32_t> TrainingColumns(const FeatureRows& matrix, const TessellationSet& set,
                                      const FeatureSetInfo& features,
                                      const std::vector<uint32_t>& rows, double filter_fraction,
                                      size_t* voxels_kept = nullptr);

// Trains one model on `rows` (labels 0/1, one per row) of the matrix.
TrainedBoost TrainOnRows(const FeatureRows& matrix, const TessellationSet& set,
                         const FeatureSetInfo& features, const std::vector<uint32_t>& rows,
                         const std::vector<uint8_t>& labels, const LearnerOptions& options);

// Scores of rows of the matrix (the same values the classifier gives on the raw clouds).
std::vector<double> ScoreRows(const BoostModel& model, const FeatureRows& matrix,
                              const std::vector<uint32_t>& rows);

// Rows with a label 0/1 among `rows`, and counts of those left out (-1 too few votes, -2 tie).
struct LabelledRows {
  std::vector<uint32_t> rows;
  int64_t too_few_votes = 0;
  int64_t ties = 0;
};
LabelledRows KeepLabelled(const std::vector<uint32_t>& rows, const std::vector<int8_t>& labels);
std::vector<uint8_t> LabelsOf(const std::vector<uint32_t>& rows, const std::vector<int8_t>& labels);

}  // namespace tessera
