#include "app/jobs/evaluate_shards.h"

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

#include "app/jobs/evaluate_plan.h"
#include "core/util/error.h"
#include "core/util/stopwatch.h"
#include "io/files/output_file.h"

namespace tessera {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr const char* kPrefix = "evaluate";
constexpr const char* kSuffix = ".json";
constexpr const char* kFormat = "tessera evaluate shard";
constexpr int kVersion = 1;

// The options the results follow from, as their texts (job_options.h): all but those naming where
// things go or how many threads work, with the input paths made absolute for the merge.
json ResultOptions(const EvaluateOptions& options) {
  EvaluateOptions copy = options;
  copy.dataset = fs::absolute(options.dataset).lexically_normal();
  if (!copy.splits.empty()) copy.splits = fs::absolute(options.splits).lexically_normal();
  JobOptions described;
  DescribeEvaluateOptions(copy, described);
  return described.Texts({"--name", "--shard", "--shard-dir", "--threads", "--cache"});
}

// The run's name: what makes its results, hashed.
std::string RunName(const json& options, const std::string& dataset_hash, size_t items) {
  return RunNameOf(json{{"options", options}, {"dataset", dataset_hash}, {"items", items}}.dump());
}

json ExactNumber(double v) { return std::isnan(v) ? json(nullptr) : json(v); }
double NumberOf(const json& j) { return j.is_null() ? std::nan("") : j.get<double>(); }
json CountsArray(const BinaryCounts& c) { return {c.tp, c.tn, c.fp, c.fn}; }
BinaryCounts CountsOf(const json& j) {
  BinaryCounts c;
  c.tp = j.at(0).get<int64_t>();
  c.tn = j.at(1).get<int64_t>();
  c.fp = j.at(2).get<int64_t>();
  c.fn = j.at(3).get<int64_t>();
  return c;
}

json RoundRecord(const CellRound& r) {
  json voxels = json::array();
  for (const auto& [voxel, stumps] : r.voxels) voxels.push_back({voxel, stumps});
  return {{"round", r.round},
          {"split", r.split},
          {"skipped", r.skipped},
          {"accuracy", ExactNumber(r.accuracy)},
          {"balanced", CountsArray(r.balanced)},
          {"frames", CountsArray(r.frames)},
          {"persons", CountsArray(r.persons)},
          {"train_samples", r.train_samples},
          {"train_accuracy", ExactNumber(r.train_accuracy)},
          {"voxels", voxels}};
}

CellRound RoundFromRecord(const json& j) {
  CellRound r;
  r.round = j.at("round").get<int>();
  r.split = j.at("split").get<std::string>();
  r.skipped = j.at("skipped").get<std::string>();
  r.accuracy = NumberOf(j.at("accuracy"));
  r.balanced = CountsOf(j.at("balanced"));
  r.frames = CountsOf(j.at("frames"));
  r.persons = CountsOf(j.at("persons"));
  r.train_samples = j.at("train_samples").get<int64_t>();
  r.train_accuracy = NumberOf(j.at("train_accuracy"));
  for (const json& v : j.at("voxels")) r.voxels[v.at(0).get<int64_t>()] = v.at(1).get<int64_t>();
  return r;
}

// What one item added to its attribute's run (a run of its own, started empty) and its
// predictions.
json ItemJson(const AttributeRun& delta, const std::vector<PredictionRow>& predictions) {
  json cells = json::object();
  for (const auto& [key, rounds] : delta.rounds) {
    json& list = cells[key]["rounds"] = json::array();
    for (const CellRound& r : rounds) list.push_back(RoundRecord(r));
  }
  for (const auto& [key, usage] : delta.usage) cells[key]["usage"] = usage;
  for (const auto& [key, bins] : delta.distance_bins) cells[key]["bins"] = bins;
  for (const auto& [key, models] : delta.models) cells[key]["models"] = models;
  json rows = json::array();
  for (const PredictionRow& p : predictions) {
    rows.push_back({p.cell, p.run, p.sample, p.person_code,
                    p.detection_id ? json(*p.detection_id) : json(nullptr), p.train, p.label,
                    p.predicted, p.score});
  }
  return {{"cells", cells}, {"predictions", rows}};
}

// Adds the distance bins of an item to the run's (the counts of a bin add up).
void AddBins(json& to, const json& from) {
  if (from.is_null()) return;
  for (const auto& [bin, b] : from.items()) {
    json& t = to[bin];
    if (t.is_null()) {
      t = b;
      continue;
    }
    t["n"] = t["n"].get<int64_t>() + b.at("n").get<int64_t>();
    t["right"] = t["right"].get<int64_t>() + b.at("right").get<int64_t>();
  }
}

// An item's results into its attribute's run, as RunItem would have added them.
void FoldItem(const json& item, AttributeRun& run, std::vector<PredictionRow>& predictions) {
  for (const auto& [key, cell] : item.at("cells").items()) {
    if (cell.contains("rounds")) {
      std::vector<CellRound>& rounds = run.rounds[key];
      for (const json& r : cell["rounds"]) rounds.push_back(RoundFromRecord(r));
    }
    if (cell.contains("usage")) {
      std::map<std::string, int64_t>& usage = run.usage[key];
      for (const auto& [feature, n] : cell["usage"].items()) usage[feature] += n.get<int64_t>();
    }
    if (cell.contains("bins")) AddBins(run.distance_bins[key], cell["bins"]);
    if (cell.contains("models")) run.models[key] += cell["models"].get<int64_t>();
  }
  for (const json& p : item.at("predictions")) {
    PredictionRow row;
    row.cell = p.at(0).get<std::string>();
    row.run = p.at(1).get<int>();
    row.sample = p.at(2).get<int64_t>();
    row.attribute = run.attribute;
    row.person_code = p.at(3).get<std::string>();
    if (!p.at(4).is_null()) row.detection_id = p.at(4).get<int64_t>();
    row.train = p.at(5).get<bool>();
    row.label = p.at(6).get<int>();
    row.predicted = p.at(7).get<int>();
    row.score = p.at(8).get<double>();
    predictions.push_back(std::move(row));
  }
}

// Items k, k + N, k + 2N, ... of the run's.
size_t ItemsOfShard(size_t total, Shard shard) {
  return total > shard.index ? (total - shard.index + shard.count - 1) / shard.count : 0;
}

// The shard files of one run, read and checked against each other.
std::vector<json> ReadShards(const fs::path& folder) {
  std::vector<json> shards = ReadJsonShards(folder, kPrefix, kSuffix, "", kFormat, kVersion,
                                            {"options", "items", "dataset_hash"});
  for (size_t k = 0; k < shards.size(); ++k) {
    const json& j = shards[k];
    const size_t expected =
        ItemsOfShard(j["items"].get<size_t>(), {uint32_t(k), uint32_t(shards.size())});
    if (!j.contains("results") || j["results"].size() != expected) {
      throw InputError(
          folder /
              ShardFileName(kPrefix, j["run"], {uint32_t(k), uint32_t(shards.size())}, kSuffix),
          "is incomplete: " + std::to_string(j.value("results", json::array()).size()) + " of " +
              std::to_string(expected) + " items");
    }
  }
  return shards;
}

}  // namespace

EvaluateShardResult RunEvaluateShard(const EvaluateOptions& options, ProgressSink& progress,
                                     const std::stop_token& stop) {
  CheckEvaluateOptions(options);
  const Shard shard = ParseShard("--shard", options.shard);
  const auto start = std::chrono::steady_clock::now();
  MakeFolders(options.shard_dir);
  const std::unique_ptr<TrainingData> data = OpenEvaluationData(options);
  data->dataset_hash(options.shard_dir);  // read once for all the shards (docs/scaling.md)
  EvaluatePlan plan = PlanEvaluation(options, *data);
  Evaluation evaluation(options, *data, plan.cells, progress, stop);
  const std::vector<EvalItem> all = evaluation.Items(plan.rounds);
  std::vector<EvalItem> mine;
  for (size_t j = shard.index; j < all.size(); j += shard.count) mine.push_back(all[j]);
  // The HOG rows of the whole run: their descriptors are computed once into the cache, by the
  // first shard that needs them (or the unsharded run), and read by the others (docs/scaling.md).
  evaluation.Prepare(mine, data->rows());
  json results = json::array();
  for (size_t k = 0; k < mine.size(); ++k) {
    progress.Report("evaluating", static_cast<int64_t>(k), static_cast<int64_t>(mine.size()));
    const AttributeRun& run = plan.runs[mine[k].run];
    AttributeRun delta;
    delta.attribute = run.attribute;
    delta.labels = run.labels;
    std::vector<PredictionRow> predictions;
    evaluation.RunItem(mine[k], plan.rounds, delta, predictions);
    results.push_back(ItemJson(delta, predictions));
  }
  progress.Report("evaluating", static_cast<int64_t>(mine.size()),
                  static_cast<int64_t>(mine.size()));
  const json options_json = ResultOptions(options);
  const std::string run = RunName(options_json, data->dataset_hash(), all.size());
  const json file = {{"format", kFormat},
                     {"version", kVersion},
                     {"run", run},
                     {"shard", shard.index},
                     {"of", shard.count},
                     {"items", all.size()},
                     {"dataset_hash", data->dataset_hash()},
                     {"options", options_json},
                     {"hog_available", evaluation.hog_available()},
                     {"results", results}};
  EvaluateShardResult result;
  result.file = options.shard_dir / ShardFileName(kPrefix, run, shard, kSuffix);
  WriteAtomically(result.file, [&](const fs::path& temp) { WriteTextFile(temp, file.dump()); });
  result.items = mine.size();
  result.total_items = all.size();
  result.seconds = SecondsSince(start);
  return result;
}

void DescribeMergeEvaluateOptions(MergeEvaluateOptions& o, JobOptions& out) {
  out.Path("--shard-dir", o.shard_dir, "the folder the shards were written into",
           OptionKind::kInputPath, true);
  out.Text("--name", o.name, "experiment name (default evaluate-<UTC time>)");
}

EvaluateResult RunMergeEvaluate(const MergeEvaluateOptions& merge, ProgressSink& progress) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<json> shards = ReadShards(merge.shard_dir);
  EvaluateOptions options;
  JobOptions described;
  DescribeEvaluateOptions(options, described);
  described.Assign(shards[0]["options"], merge.shard_dir);
  options.project = merge.project;
  CheckEvaluateOptions(options);
  const std::string name = merge.name.empty() ? DefaultExperimentName() : merge.name;
  RequireNewName(merge.project, name);
  const std::unique_ptr<TrainingData> data = OpenEvaluationData(options);
  EvaluatePlan plan = PlanEvaluation(options, *data);
  const Evaluation evaluation(options, *data, plan.cells, progress, {});
  const std::vector<EvalItem> items = evaluation.Items(plan.rounds);
  if (RunName(ResultOptions(options), data->dataset_hash(merge.shard_dir), items.size()) !=
      shards[0]["run"].get<std::string>()) {
    throw InputError(options.dataset, "is not the dataset the shards in " +
                                          merge.shard_dir.string() + " ran on (it has changed)");
  }
  std::vector<PredictionRow> predictions;
  const size_t count = shards.size();
  for (size_t j = 0; j < items.size(); ++j) {
    FoldItem(shards[j % count]["results"][j / count], plan.runs[items[j].run], predictions);
  }
  bool hog_available = false;
  for (const json& s : shards) hog_available = hog_available || s["hog_available"].get<bool>();
  EvaluateResult result = StoreExperiment(options, name, plan, *data, hog_available, predictions);
  result.seconds = SecondsSince(start);
  return result;
}

}  // namespace tessera
