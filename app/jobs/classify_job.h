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
  void Check() const;
};

struct ClassifiedCloud {
  std::string source;      // file path, or "<dataset>#<row>"
  std::string person;      // dataset samples: the person code
  std::vector<int> truth;  // per model: the dataset's label code for its attribute, or -3
  std::vector<Classification> results;  // per model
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

}  // namespace tessera
