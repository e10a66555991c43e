#include "app/jobs/evaluate_job.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "app/jobs/box_options.h"
#include "app/jobs/evaluate_plan.h"
#include "app/jobs/evaluate_results.h"
#include "app/jobs/evaluate_rounds.h"
#include "app/jobs/evaluate_shards.h"
#include "app/jobs/evaluate_splits.h"
#include "core/util/error.h"
#include "core/util/stopwatch.h"
#include "io/db/project_database.h"
#include "io/files/shard_files.h"

namespace tessera {

using nlohmann::json;

// evaluate-20261213-205002: the UTC time without separators, safe as a folder name.
std::string DefaultExperimentName() {
  std::string stamp;
  for (const char c : UtcTimeIso()) {
    if (c == 'T') {
      stamp += '-';
    } else if (c >= '0' && c <= '9') {
      stamp += c;
    }
  }
  return "evaluate-" + stamp;
}

void RequireNewName(const std::filesystem::path& project, const std::string& name) {
  const ProjectDatabase db = ProjectDatabase::Open(project, ProjectDatabase::Access::kRead);
  for (const ExperimentRow& e : db.Experiments()) {
    if (e.name == name) {
      throw InputError(
          project, "there is already an experiment named '" + name + "'; choose another --name");
    }
  }
}

namespace {

// Every row some list names: the rows the feature matrix and the HOG descriptors need.
std::vector<uint32_t> ListedRows(const std::vector<SplitRound>& splits) {
  std::vector<uint32_t> rows;
  for (const SplitRound& s : splits) {
    rows.insert(rows.end(), s.train.begin(), s.train.end());
    rows.insert(rows.end(), s.test.begin(), s.test.end());
  }
  std::sort(rows.begin(), rows.end());
  rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
  return rows;
}

std::string OptionsJson(const EvaluateOptions& options, const std::vector<std::string>& attributes,
                        TrainingData& data) {
  json j = {{"attributes", attributes},
            {"grid", options.grid},
            {"rounds", options.protocol.rounds},
            {"seed", options.protocol.seed},
            {"dataset_hash", data.dataset_hash()},
            {"box",
             {options.data.box.box_width, options.data.box.box_depth, options.data.box.box_height}},
            {"theta", options.data.box.theta}};
  if (!options.splits.empty()) {
    j["splits"] = std::filesystem::absolute(options.splits).lexically_normal().string();
  }
  return j.dump();
}

}  // namespace

std::string EvalCell::Key() const {
  return method == "hog" ? "hog/" + std::string(SubsetKey(subset))
                         : method + "/" + features + "/" + SubsetKey(subset);
}

std::vector<EvalCell> GridCells(const std::string& grid) {
  std::vector<EvalCell> cells;
  auto add = [&](const std::string& method, const std::string& features, Subset subset) {
    EvalCell cell{method, features, subset};
    for (const EvalCell& c : cells) {
      if (c.Key() == cell.Key()) return;
    }
    cells.push_back(cell);
  };
  if (grid == "demo") {
    // Y'CbCr and HOG on sequence 1 (Fig. 3) and on Fig. 4's subsets, and the geometry-only
    // baseline on sequence 1, so the report can say whether the paper's ordering holds.
    add("ours", "ycbcr", Subset::kSequence1);
    for (Subset s : kFig4Subsets) add("ours", "ycbcr", s);
    add("hog", "", Subset::kSequence1);
    for (Subset s : kFig4Subsets) add("hog", "", s);
    add("ours", "baseline", Subset::kSequence1);
  } else if (grid == "paper") {
    for (const char* f : {"baseline", "extents", "scaling", "rgb", "hsv", "ycbcr"}) {
      add("ours", f, Subset::kSequence1);
    }
    add("hog", "", Subset::kSequence1);
    for (Subset s : kFig4Subsets) {
      add("hog", "", s);
      add("ours", "baseline", s);
      add("ours", "ycbcr", s);
    }
  } else {
    throw std::invalid_argument("unknown grid '" + grid + "' (demo or paper)");
  }
  return cells;
}

void DescribeEvaluateOptions(EvaluateOptions& o, JobOptions& out) {
  out.Path("--dataset", o.dataset, "the .h5 dataset file (tessera export)", OptionKind::kInputPath,
           true);
  out.Strings("--attributes", o.attributes, "attributes, comma-separated (default: all)");
  out.Integer("--rounds", o.protocol.rounds, "rounds of random sub-sampling");
  out.Choice("--grid", o.grid, {"demo", "paper"},
             "demo (ours with Y'CbCr and HOG on sequence 1 and Fig. 4's subsets, the baseline on "
             "sequence 1) or paper (Fig. 3-5)");
  out.Text("--name", o.name, "experiment name (default evaluate-<UTC time>)");
  out.Integer("--seed", o.protocol.seed, "seed of the splits and balancing");
  out.Integer("--frame-step", o.protocol.frame_step, "keep every N-th frame of sequences 2-4");
  out.Number("--far-distance", o.protocol.far_distance,
             "metres: Fig. 4's far subset keeps frames farther than this (the paper's 0.8)");
  out.Path("--splits", o.splits,
           "folder of official SRL split lists (train.txt with val.txt, or <name>_train.txt with "
           "<name>_test.txt): each pair is one round, in place of --rounds and --frame-step");
  out.Integer("--weak", o.learner.boost.weak_count, "weak classifiers n_weak");
  out.Choice("--backend", o.learner.backend, {"own", "opencv"}, "the boosting learner");
  DescribeBoxOptions(o.data.box, out);
  out.Path("--cache", o.data.cache_dir,
           "feature cache folder (default $XDG_CACHE_HOME/tessera/features)");
  out.Threads(o.data.threads, o.learner.boost.threads, "threads (0: one per core)");
  out.Text("--shard", o.shard,
           "run only shard K of N (0-based K) into --shard-dir, without the project; "
           "`tessera merge evaluate` joins them");
  out.Path("--shard-dir", o.shard_dir, "where shards are written (shared by all of them)",
           OptionKind::kOutputPath);
}

JobRun MakeEvaluateJob(const std::filesystem::path& project) {
  EvaluateOptions options;
  options.project = project;
  return MakeJobRun(
      "Evaluate", std::move(options), &DescribeEvaluateOptions,
      [](const EvaluateOptions& o, ProgressSink& progress, std::stop_token stop) {
        if (!o.shard.empty()) {
          const EvaluateShardResult shard = RunEvaluateShard(o, progress, stop);
          return std::vector<std::string>{"shard " + o.shard + ": " + std::to_string(shard.items) +
                                          " of " + std::to_string(shard.total_items) +
                                          " items, written to " + shard.file.string()};
        }
        const EvaluateResult result = RunEvaluate(o, progress, stop);
        std::vector<std::string> lines = EvaluateSummary(result);
        for (const std::string& w : result.warnings) lines.push_back("warning: " + w);
        return lines;
      });
}

std::vector<std::string> EvaluateSummary(const EvaluateResult& r) {
  std::vector<std::string> lines;
  char line[512];
  const nlohmann::json results = nlohmann::json::parse(r.results_json);
  std::snprintf(line, sizeof line, "experiment %lld '%s': %lld predictions in %.0f s",
                static_cast<long long>(r.experiment_id), r.name.c_str(),
                static_cast<long long>(r.predictions), r.seconds);
  lines.emplace_back(line);
  if (const auto& splits = results["splits"]; splits.is_object()) {
    std::snprintf(
        line, sizeof line,
        "split lists: %lld pairs; %lld of %lld listed samples matched, %lld labels differ "
        "from the dataset's (the lists' are used)",
        static_cast<long long>(splits["pairs"].get<int64_t>()),
        static_cast<long long>(splits["matched"].get<int64_t>()),
        static_cast<long long>(splits["listed"].get<int64_t>()),
        static_cast<long long>(splits["label_disagreements"].get<int64_t>()));
    lines.emplace_back(line);
  }
  for (const auto& [attribute, a] : results["attributes"].items()) {
    std::snprintf(line, sizeof line, "%s", attribute.c_str());
    lines.emplace_back(line);
    for (const auto& [cell, c] : a["cells"].items()) {
      const auto& accuracy = c["summary"]["accuracy"];
      const auto& person = c["summary"]["person_accuracy"];
      if (c["skipped"].is_string()) {
        std::snprintf(line, sizeof line, "  %-22s skipped: %s", cell.c_str(),
                      c["skipped"].get<std::string>().c_str());
        lines.emplace_back(line);
        continue;
      }
      if (accuracy.is_null()) {
        std::snprintf(line, sizeof line,
                      "  %-22s no balanced test set (one class on the test side)", cell.c_str());
        lines.emplace_back(line);
        continue;
      }
      std::snprintf(line, sizeof line, "  %-22s %5.1f%% +- %4.1f  (per person %s)", cell.c_str(),
                    100.0 * accuracy["mean"].get<double>(), 100.0 * accuracy["std"].get<double>(),
                    person.is_null() ? "-"
                                     : (std::to_string(static_cast<int>(
                                            std::lround(100.0 * person["mean"].get<double>()))) +
                                        "%")
                                           .c_str());
      lines.emplace_back(line);
    }
  }
  if (!results["hog_available"].get<bool>()) {
    std::snprintf(line, sizeof line, "HOG: not applicable (the dataset file has no image crops)");
    lines.emplace_back(line);
  }
  std::snprintf(line, sizeof line, "report: tessera report %s", r.name.c_str());
  lines.emplace_back(line);
  return lines;
}

void EvaluateOptions::Check() const {
  GridCells(grid);
  // The lists are the rounds and the frames: other values would be silently ignored.
  const ProtocolOptions defaults;
  if (!splits.empty() &&
      (protocol.rounds != defaults.rounds || protocol.frame_step != defaults.frame_step))
    throw InputError("--splits", "replaces --rounds and --frame-step; give one or the other");
  if (!(protocol.far_distance >= 0.0)) throw InputError("--far-distance", "must be 0 or more");
  protocol.Check();
  learner.Check();
  data.box.Check();
  CheckShardOptions(shard, shard_dir);
  // The shards of a run share the feature matrices and the HOG descriptors through the cache; the
  // default is a folder of each node's own (docs/scaling.md).
  if (!shard.empty() && data.cache_dir.empty())
    throw InputError("--cache",
                     "a shard needs the feature cache on storage all shards see: give --cache DIR");
}

void CheckEvaluateOptions(const EvaluateOptions& options) {
  try {
    options.Check();
  } catch (const std::invalid_argument& e) {
    throw InputError("options", e.what());
  }
}

std::unique_ptr<TrainingData> OpenEvaluationData(const EvaluateOptions& options) {
  TrainingData::Options data_options = options.data;
  data_options.frame_step = options.protocol.frame_step;
  return std::make_unique<TrainingData>(options.dataset, data_options);
}

EvaluatePlan PlanEvaluation(const EvaluateOptions& options, TrainingData& data) {
  const bool listed = !options.splits.empty();
  const std::vector<SrlSplitPair> pairs =
      listed ? ReadSrlSplitFolder(options.splits) : std::vector<SrlSplitPair>{};
  const DatasetContents& contents = data.dataset().contents();
  EvaluatePlan plan;
  plan.attributes =
      listed ? SplitAttributes(pairs, contents, options.attributes, options.splits, options.dataset)
             : options.attributes;
  if (plan.attributes.empty()) plan.attributes = contents.header.attributes;
  for (const std::string& a : plan.attributes) {
    AttributeRun run;
    run.attribute = a;
    run.labels = &data.Labels(a);
    plan.runs.push_back(std::move(run));
  }
  plan.splits = listed ? MatchSplitPairs(pairs, plan.attributes, contents, data.eval_samples(),
                                         options.dataset)
                       : std::vector<SplitRound>{};
  if (listed) data.SelectRows(ListedRows(plan.splits));  // the lists are subsampled already
  for (AttributeRun& run : plan.runs) {
    if (listed) {
      plan.rounds.push_back(ListedRounds(plan.splits, run.attribute));
    } else {
      run.left_out = KeepLabelled(data.rows(), *run.labels);
      plan.rounds.push_back(RandomRounds(options, data, data.rows(), run));
    }
  }
  plan.warnings = SplitWarnings(plan.splits);
  plan.cells = GridCells(options.grid);
  return plan;
}

EvaluateResult StoreExperiment(const EvaluateOptions& options, const std::string& name,
                               const EvaluatePlan& plan, TrainingData& data, bool hog_available,
                               const std::vector<PredictionRow>& predictions) {
  EvaluateResult result;
  result.name = name;
  result.warnings = plan.warnings;
  result.results_json =
      ResultsJson({options, plan.cells, plan.runs, data, hog_available, plan.splits, plan.warnings})
          .dump();
  ExperimentRow row;
  row.name = name;
  row.kind = "evaluate";
  row.dataset_file = std::filesystem::absolute(options.dataset).string();
  row.options_json = OptionsJson(options, plan.attributes, data);
  row.results_json = result.results_json;
  ProjectDatabase db = ProjectDatabase::Open(options.project, ProjectDatabase::Access::kWrite);
  result.experiment_id = db.AddExperiment(row, predictions);
  result.predictions = static_cast<int64_t>(predictions.size());
  return result;
}

EvaluateResult RunEvaluate(const EvaluateOptions& options, ProgressSink& progress,
                           const std::stop_token& stop) {
  CheckEvaluateOptions(options);
  if (!options.shard.empty()) {
    throw std::logic_error("RunEvaluate with --shard: RunEvaluateShard runs shards");
  }
  const auto start = std::chrono::steady_clock::now();
  const std::string name = options.name.empty() ? DefaultExperimentName() : options.name;
  RequireNewName(options.project, name);
  const std::unique_ptr<TrainingData> data = OpenEvaluationData(options);
  EvaluatePlan plan = PlanEvaluation(options, *data);
  std::vector<PredictionRow> predictions;
  Evaluation evaluation(options, *data, plan.cells, progress, stop);
  evaluation.Run(plan.runs, plan.rounds, data->rows(), predictions);
  EvaluateResult result =
      StoreExperiment(options, name, plan, *data, evaluation.hog_available(), predictions);
  result.seconds = SecondsSince(start);
  return result;
}

}  // namespace tessera
