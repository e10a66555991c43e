#pragma once

#include <cstdint>
#include <filesystem>
#include <stop_token>
#include <string>
#include <vector>

#include "core/classifier/classifier.h"
#include "core/util/progress.h"

namespace tessera {

// `tessera classify`: person crops (PCD files, folders of them such as an SRL layout, or the
// samples of a dataset file) scored by one or more model files.
struct ClassifyOptions {
  std::vector<std::filesystem::path> models;
  std::vector<std::filesystem::path> inputs;
  int repeat = 1;   // classify every cloud this many times, recomputing everything
  int threads = 1;  // classification threads (the timing is of this many)
  // Also each tree's feature value, for models with the SRL reference's semantics: where the
  // clouds lie against the thresholds the real training set was split at (docs/accuracy.md).
  bool trees = false;
  void Check() const;
};

struct ClassifiedCloud {
  std::string source;      // file path, or "<dataset>#<row>"
  std::string person;      // dataset samples: the person code
  std::vector<int> truth;  // per model: the dataset's label code for its attribute, or -3
  std::vector<Classification> results;           // per model
  std::vector<std::vector<double>> tree_values;  // per model, with `trees`; NaN = missing
};

struct ClassifyResult {
  std::vector<std::string> attributes;  // per model
  std::vector<ClassifiedCloud> clouds;
  int64_t classifications = 0;     // clouds × models × repeat
  double seconds = 0.0;            // classification only (loading excluded)
  double clouds_per_second = 0.0;  // clouds × repeat / seconds (each through every model)
};

// Loads every model and input first (InputError naming a bad one), then classifies.
ClassifyResult RunClassify(const ClassifyOptions& options, ProgressSink& progress,
                           const std::stop_token& stop = {});

// The Studio's live classification (docs/studio.md, Live classification): model files loaded
// once, then each person crop of the frames shown scored by every model, with the core's
// Classifier, as `tessera classify` scores a PCD file.
class LiveClassifier {
 public:
  // Loads the model files; InputError naming the first that cannot be read.
  explicit LiveClassifier(const std::vector<std::filesystem::path>& models);
  const std::vector<std::string>& attributes() const { return attributes_; }
  const std::vector<std::filesystem::path>& files() const { return files_; }
  // One result per model, in the order the files were given. `crop` is in the crop frame.
  std::vector<Classification> Classify(const PointCloud& crop);

 private:
  std::vector<std::filesystem::path> files_;
  std::vector<std::string> attributes_;
  std::vector<Classifier> classifiers_;
};

// `tessera convert-model`: a model file of any kind Tessera reads (an SRL reference YAML included,
// docs/srl_models.md) written as a Tessera model file, atomically.
struct ConvertedModel {
  std::string attribute;
  bool reference = false;  // the SRL reference's semantics
  size_t volumes = 0;      // voxels or volumes
  size_t weak = 0;         // stumps or trees
};
ConvertedModel ConvertModel(const std::filesystem::path& in, const std::filesystem::path& out);

}  // namespace tessera
