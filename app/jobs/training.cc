#include "app/jobs/training.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <map>
#include <stdexcept>

#include "core/features/feature_matrix.h"
#include "core/util/error.h"
#include "core/util/stopwatch.h"

namespace tessera {
namespace {

std::vector<EvalSample> EvalSamplesOf(const DatasetContents& contents, int* subject_count) {
  std::map<std::string, int> person_index;
  std::map<std::string, int> subject_index;
  std::vector<int> subject_of_person;
  for (const DatasetPerson& p : contents.persons) {
    person_index.emplace(p.code, static_cast<int>(person_index.size()));
    const auto [it, added] = subject_index.emplace(p.subject.empty() ? p.code : p.subject,
                                                   static_cast<int>(subject_index.size()));
    subject_of_person.push_back(it->second);
  }
  *subject_count = static_cast<int>(subject_index.size());
  std::vector<EvalSample> samples;
  samples.reserve(contents.samples.size());
  for (const DatasetSample& s : contents.samples) {
    EvalSample e;
    e.person = person_index.at(s.person);
    e.subject = subject_of_person[static_cast<size_t>(e.person)];
    e.sequence = s.sequence;
    e.frame = s.frame;
    e.distance = s.distance;
    samples.push_back(e);
  }
  return samples;
}

}  // namespace

std::string UtcTimeIso() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  return std::string(text, std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc));
}

std::filesystem::path DefaultFeatureCacheDir() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) {
    return std::filesystem::path(xdg) / "tessera" / "features";
  }
  if (const char* home = std::getenv("HOME"); home && *home) {
    return std::filesystem::path(home) / ".cache" / "tessera" / "features";
  }
  return ".tessera-cache";
}

TrainingData::TrainingData(std::filesystem::path dataset, Options options)
    : dataset_path_(std::move(dataset)),
      options_(std::move(options)),
      dataset_(DatasetReader::Open(dataset_path_)),
      set_(GenerateTessellations(options_.box)) {
  if (options_.cache_dir.empty()) options_.cache_dir = DefaultFeatureCacheDir();
  eval_samples_ = EvalSamplesOf(dataset_.contents(), &subject_count_);
  rows_ = SubsampleFrames(eval_samples_, options_.frame_step);
}

void TrainingData::SelectRows(std::vector<uint32_t> rows) {
  if (matrices_[0] || matrices_[1]) {
    throw std::logic_error("TrainingData::SelectRows after a matrix was opened");
  }
  if (!std::is_sorted(rows.begin(), rows.end()) ||
      std::adjacent_find(rows.begin(), rows.end()) != rows.end() ||
      (!rows.empty() && rows.back() >= eval_samples_.size())) {
    throw std::invalid_argument("TrainingData::SelectRows: rows must ascend within the dataset");
  }
  rows_ = std::move(rows);
}

const FeatureCache& TrainingData::Matrix(bool scaled, ProgressSink& progress,
                                         const std::stop_token& stop) {
  std::optional<FeatureCache>& slot = matrices_[scaled ? 1 : 0];
  if (!slot) {
    slot.emplace(FeatureCache::OpenOrBuild(dataset_path_, dataset_, set_, Preprocessing(scaled),
                                           {options_.cache_dir, options_.threads, rows_}, progress,
                                           stop));
  }
  return *slot;
}

std::filesystem::path TrainingData::MatrixShard(bool scaled, Shard shard,
                                                const std::filesystem::path& shard_dir,
                                                ProgressSink& progress,
                                                const std::stop_token& stop) {
  return FeatureCache::BuildShard(dataset_path_, dataset_, set_, Preprocessing(scaled),
                                  {options_.cache_dir, options_.threads, rows_}, shard, shard_dir,
                                  progress, stop);
}

PreprocessOptions TrainingData::Preprocessing(bool scaled) const {
  PreprocessOptions preprocessing;
  preprocessing.scale = scaled;
  preprocessing.scale_height = options_.scale_height;
  return preprocessing;
}

const std::string& TrainingData::dataset_hash(const std::filesystem::path& memo_dir) {
  if (hash_.empty()) hash_ = FileContentHash(dataset_path_, memo_dir);
  return hash_;
}

const std::vector<int8_t>& TrainingData::Labels(const std::string& attribute) const {
  const std::vector<std::string>& names = dataset_.contents().header.attributes;
  for (size_t a = 0; a < names.size(); ++a) {
    if (names[a] == attribute) return dataset_.contents().sample_labels[a];
  }
  std::string known;
  for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
  throw InputError(dataset_path_, "has no attribute '" + attribute + "' (it has " + known + ")");
}

void LearnerOptions::Check() const {
  boost.Check();
  if (backend != "own" && backend != "opencv") {
    throw std::invalid_argument("unknown backend '" + backend + "' (own or opencv)");
  }
  if (!(filter_fraction > 0.0 && filter_fraction <= 1.0)) {
    throw std::invalid_argument("the voxel filter fraction must be in (0, 1]");
  }
}

std::vector<uint32_t> TrainingColumns(const FeatureRows& matrix, const TessellationSet& set,
                                      const FeatureSetInfo& features,
                                      const std::vector<uint32_t>& rows, double filter_fraction,
                                      size_t* voxels_kept) {
  // f1 (the point count) is missing exactly when a voxel has fewer than kMinVoxelPoints points.
  std::vector<uint32_t> count_columns(set.voxels.size());
  for (size_t v = 0; v < set.voxels.size(); ++v) {
    count_columns[v] = static_cast<uint32_t>(FeatureColumn(v, 0));
  }
  std::vector<int64_t> sparse(set.voxels.size(), 0);
  std::vector<float> counts(set.voxels.size());
  for (uint32_t row : rows) {
    matrix.Gather(row, count_columns, counts);
    for (size_t v = 0; v < counts.size(); ++v) sparse[v] += counts[v] == counts[v] ? 0 : 1;
  }
  const std::vector<bool> keep =
      InformativeVoxels(sparse, static_cast<int64_t>(rows.size()), filter_fraction);
  std::vector<uint32_t> columns;
  size_t kept = 0;
  for (size_t v = 0; v < keep.size(); ++v) {
    if (!keep[v]) continue;
    ++kept;
    for (int f : features.features) columns.push_back(static_cast<uint32_t>(FeatureColumn(v, f)));
  }
  if (voxels_kept) *voxels_kept = kept;
  return columns;
}

TrainedBoost TrainOnRows(const FeatureRows& matrix, const TessellationSet& set,
                         const FeatureSetInfo& features, const std::vector<uint32_t>& rows,
                         const std::vector<uint8_t>& labels, const LearnerOptions& options) {
  options.Check();
  TrainedBoost out;
  TrainingSet data;
  data.matrix = &matrix;
  data.rows = rows;
  data.labels = labels;
  data.columns =
      TrainingColumns(matrix, set, features, rows, options.filter_fraction, &out.voxels_kept);
  out.columns = data.columns.size();
  if (data.columns.empty()) {
    throw std::invalid_argument("the voxel filter left no voxel: the training clouds are empty");
  }
  const auto start = std::chrono::steady_clock::now();
  out.model = options.backend == "opencv" ? TrainOpenCvBoost(data, options.boost)
                                          : TrainBoost(data, options.boost);
  out.seconds = SecondsSince(start);
  return out;
}

std::vector<double> ScoreRows(const BoostModel& model, const FeatureRows& matrix,
                              const std::vector<uint32_t>& rows) {
  std::vector<uint32_t> columns;
  for (const Stump& s : model.stumps) columns.push_back(s.column);
  std::vector<float> values(columns.size());
  std::vector<double> scores;
  scores.reserve(rows.size());
  for (uint32_t row : rows) {
    matrix.Gather(row, columns, values);
    double score = 0.0;
    for (size_t k = 0; k < columns.size(); ++k) {
      score += model.stumps[k].Output(static_cast<double>(values[k]));
    }
    scores.push_back(score);
  }
  return scores;
}

LabelledRows KeepLabelled(const std::vector<uint32_t>& rows, const std::vector<int8_t>& labels) {
  LabelledRows out;
  for (uint32_t row : rows) {
    const int8_t label = labels[row];
    if (label == 0 || label == 1) {
      out.rows.push_back(row);
    } else if (label == -2) {
      ++out.ties;
    } else {
      ++out.too_few_votes;
    }
  }
  return out;
}

std::vector<uint8_t> LabelsOf(const std::vector<uint32_t>& rows,
                              const std::vector<int8_t>& labels) {
  std::vector<uint8_t> out;
  out.reserve(rows.size());
  for (uint32_t row : rows) out.push_back(static_cast<uint8_t>(labels[row]));
  return out;
}

}  // namespace tessera
