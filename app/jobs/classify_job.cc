#include "app/jobs/classify_job.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "core/util/error.h"
#include "core/util/stopwatch.h"
#include "core/util/worker_pool.h"
#include "io/dataset/dataset_file.h"
#include "io/files/model_file.h"
#include "io/pcd/pcd_file.h"

namespace tessera {
namespace {

constexpr int kNoTruth = -3;

struct LoadedCloud {
  ClassifiedCloud meta;
  PointCloud cloud;
};

// Records are filled member by member, never braced around a call that can throw: GCC 12 destroys
// a nested aggregate member twice when a later initializer throws, which turned every unreadable
// PCD behind a path of 16 characters or more into a double free (docs/RELIABILITY.md, Aggregates
// and exceptions).
LoadedCloud ReadPcdInput(const std::filesystem::path& file) {
  LoadedCloud loaded;
  loaded.cloud = ReadPcd(file);
  loaded.meta.source = file.string();
  return loaded;
}

void AddPcdFolder(const std::filesystem::path& folder, std::vector<LoadedCloud>& out) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(folder)) {
    if (entry.is_regular_file() && entry.path().extension() == ".pcd") files.push_back(entry);
  }
  if (files.empty()) throw InputError(folder, "holds no .pcd file");
  std::sort(files.begin(), files.end());
  for (const auto& file : files) out.push_back(ReadPcdInput(file));
}

void AddDataset(const std::filesystem::path& file, const std::vector<std::string>& attributes,
                std::vector<LoadedCloud>& out) {
  const DatasetReader reader = DatasetReader::Open(file);
  const DatasetContents& c = reader.contents();
  std::vector<int> attribute_index;
  for (const std::string& a : attributes) {
    const auto it = std::find(c.header.attributes.begin(), c.header.attributes.end(), a);
    attribute_index.push_back(
        it == c.header.attributes.end() ? -1 : static_cast<int>(it - c.header.attributes.begin()));
  }
  constexpr size_t kBlock = 256;
  for (size_t first = 0; first < reader.size(); first += kBlock) {
    const size_t count = std::min(kBlock, reader.size() - first);
    std::vector<PointCloud> clouds = reader.Clouds(first, count);
    for (size_t k = 0; k < count; ++k) {
      const size_t row = first + k;
      LoadedCloud loaded;
      loaded.meta.source = file.string() + "#" + std::to_string(row);
      loaded.meta.person = c.samples[row].person;
      loaded.cloud = std::move(clouds[k]);
      for (int a : attribute_index) {
        loaded.meta.truth.push_back(a < 0 ? kNoTruth
                                          : c.sample_labels[static_cast<size_t>(a)][row]);
      }
      out.push_back(std::move(loaded));
    }
  }
}

std::vector<LoadedCloud> LoadInputs(const ClassifyOptions& options,
                                    const std::vector<std::string>& attributes) {
  std::vector<LoadedCloud> clouds;
  for (const auto& input : options.inputs) {
    std::error_code error;
    if (std::filesystem::is_directory(input, error)) {
      AddPcdFolder(input, clouds);
    } else if (!std::filesystem::exists(input, error)) {
      throw InputError(input, "no such file or folder");
    } else if (input.extension() == ".json" || input.extension() == ".yaml" ||
               input.extension() == ".yml") {
      // What `--model A.json B.json` gives: CLI11 takes one value per --model.
      throw InputError(input, "is a model file, not a cloud: give each model its own --model");
    } else if (input.extension() == ".h5" || input.extension() == ".hdf5") {
      AddDataset(input, attributes, clouds);
    } else {
      clouds.push_back(ReadPcdInput(input));
    }
  }
  for (LoadedCloud& c : clouds) {
    if (c.meta.truth.empty()) c.meta.truth.assign(attributes.size(), kNoTruth);
  }
  return clouds;
}

// Classifies clouds[first, last) `repeat` times with one Classifier per model of this thread.
void ClassifyRange(std::vector<Classifier>& classifiers, std::vector<LoadedCloud>& clouds,
                   size_t first, size_t last, int repeat, const std::stop_token& stop) {
  for (int r = 0; r < repeat; ++r) {
    for (size_t i = first; i < last; ++i) {
      ThrowIfStopped(stop);
      for (size_t m = 0; m < classifiers.size(); ++m) {
        clouds[i].meta.results[m] = classifiers[m].Classify(clouds[i].cloud);
      }
    }
  }
}

}  // namespace

void ClassifyOptions::Check() const {
  if (models.empty()) throw std::invalid_argument("--model is required");
  if (inputs.empty()) throw std::invalid_argument("no input to classify");
  if (repeat < 1) throw std::invalid_argument("--repeat must be at least 1");
  if (threads < 1 || threads > 256) throw std::invalid_argument("--threads must be in 1..256");
}

ClassifyResult RunClassify(const ClassifyOptions& options, ProgressSink& progress,
                           const std::stop_token& stop) {
  try {
    options.Check();
  } catch (const std::invalid_argument& e) {
    throw InputError("options", e.what());
  }
  std::vector<AttributeModel> models;
  ClassifyResult result;
  for (const auto& path : options.models) {
    models.push_back(ReadModelFile(path));
    result.attributes.push_back(models.back().attribute);
    if (options.trees && !models.back().reference)
      throw InputError(path, "--trees needs a model with the SRL reference's semantics");
  }
  progress.Report("loading clouds", 0, 0);
  std::vector<LoadedCloud> clouds = LoadInputs(options, result.attributes);
  for (LoadedCloud& c : clouds) c.meta.results.resize(models.size());

  const size_t threads = std::min<size_t>(static_cast<size_t>(options.threads), clouds.size());
  std::vector<std::vector<Classifier>> per_thread(std::max<size_t>(threads, 1));
  for (auto& classifiers : per_thread) {
    for (const AttributeModel& m : models) classifiers.emplace_back(m);
  }
  progress.Report("classifying", 0, static_cast<int64_t>(clouds.size()));
  const auto start = std::chrono::steady_clock::now();
  // One contiguous share of the clouds per thread, each classified `repeat` times in turn, as a
  // real-time caller would meet them.
  ParallelFor(per_thread.size(), {static_cast<int>(per_thread.size()), stop},
              [&](size_t t, int, std::stop_token share_stop) {
                const size_t shares = per_thread.size();
                ClassifyRange(per_thread[t], clouds, clouds.size() * t / shares,
                              clouds.size() * (t + 1) / shares, options.repeat, share_stop);
              });
  result.seconds = SecondsSince(start);
  progress.Report("classifying", static_cast<int64_t>(clouds.size()),
                  static_cast<int64_t>(clouds.size()));
  const auto passes = static_cast<int64_t>(clouds.size()) * options.repeat;
  result.classifications = passes * static_cast<int64_t>(models.size());
  result.clouds_per_second =
      result.seconds > 0.0 ? static_cast<double>(passes) / result.seconds : 0.0;
  for (LoadedCloud& c : clouds) {
    for (size_t m = 0; options.trees && m < models.size(); ++m)
      c.meta.tree_values.push_back(SrlTreeValues(*models[m].reference, c.cloud));
    result.clouds.push_back(std::move(c.meta));
  }
  return result;
}

}  // namespace tessera

namespace tessera {

LiveClassifier::LiveClassifier(const std::vector<std::filesystem::path>& models) : files_(models) {
  for (const std::filesystem::path& file : models) {
    AttributeModel model = ReadModelFile(file);
    attributes_.push_back(model.attribute);
    classifiers_.emplace_back(std::move(model));
  }
}

std::vector<Classification> LiveClassifier::Classify(const PointCloud& crop) {
  std::vector<Classification> out;
  out.reserve(classifiers_.size());
  for (Classifier& c : classifiers_) out.push_back(c.Classify(crop));
  return out;
}

ConvertedModel ConvertModel(const std::filesystem::path& in, const std::filesystem::path& out) {
  const AttributeModel model = ReadModelFile(in);
  WriteModelFile(out, model);
  ConvertedModel c;
  c.attribute = model.attribute;
  c.reference = model.reference.has_value();
  c.volumes = c.reference ? model.reference->volumes.size() : model.voxels.size();
  c.weak = c.reference ? model.reference->trees.size() : model.stumps.size();
  return c;
}

}  // namespace tessera
