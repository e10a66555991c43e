#include "app/jobs/evaluate_job.h"

#include <algorithm>
#include <chrono>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "app/jobs/evaluate_results.h"
#include "app/jobs/evaluate_rounds.h"
#include "app/jobs/evaluate_splits.h"
#include "core/util/error.h"
#include "io/db/project_database.h"

namespace tessera {
namespace {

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

void RequireNewName(const EvaluateOptions& options, const std::string& name) {
  const ProjectDatabase db = ProjectDatabase::Open(options.project, ProjectDatabase::Access::kRead);
  for (const ExperimentRow& e : db.Experiments()) {
    if (e.name == name) {
      throw InputError(options.project, "there is already an experiment named '" + name + "'");
    }
  }
}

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
    for (Subset s : kAllSubsets) add("ours", "ycbcr", s);
    for (Subset s : kAllSubsets) add("hog", "", s);
  } else if (grid == "paper") {
    for (const char* f : {"baseline", "extents", "scaling", "rgb", "hsv", "ycbcr"}) {
      add("ours", f, Subset::kSequence1);
    }
    add("hog", "", Subset::kSequence1);
    for (Subset s : kAllSubsets) {
      add("hog", "", s);
      add("ours", "baseline", s);
      add("ours", "ycbcr", s);
    }
  } else {
    throw std::invalid_argument("unknown grid '" + grid + "' (demo or paper)");
  }
  return cells;
}

void EvaluateOptions::Check() const {
  GridCells(grid);
  protocol.Check();
  learner.Check();
  data.box.Check();
}

EvaluateResult RunEvaluate(const EvaluateOptions& options, ProgressSink& progress,
                           const std::stop_token& stop) {
  try {
    options.Check();
  } catch (const std::invalid_argument& e) {
    throw InputError("options", e.what());
  }
  const auto start = std::chrono::steady_clock::now();
  const bool listed = !options.splits.empty();
  EvaluateResult result;
  result.name = options.name.empty() ? DefaultExperimentName() : options.name;
  RequireNewName(options, result.name);
  const std::vector<SrlSplitPair> pairs =
      listed ? ReadSrlSplitFolder(options.splits) : std::vector<SrlSplitPair>{};

  TrainingData::Options data_options = options.data;
  data_options.frame_step = options.protocol.frame_step;
  TrainingData data(options.dataset, data_options);
  const DatasetContents& contents = data.dataset().contents();
  std::vector<std::string> attributes =
      listed ? SplitAttributes(pairs, contents, options.attributes, options.splits, options.dataset)
             : options.attributes;
  if (attributes.empty()) attributes = contents.header.attributes;
  std::vector<AttributeRun> runs;
  for (const std::string& a : attributes) {
    AttributeRun run;
    run.attribute = a;
    run.labels = &data.Labels(a);
    runs.push_back(std::move(run));
  }
  const std::vector<SplitRound> splits =
      listed ? MatchSplitPairs(pairs, attributes, contents, data.eval_samples(), options.dataset)
             : std::vector<SplitRound>{};
  if (listed) data.SelectRows(ListedRows(splits));  // the lists are subsampled already
  std::vector<std::vector<EvalRound>> rounds;
  for (AttributeRun& run : runs) {
    if (listed) {
      rounds.push_back(ListedRounds(splits, run.attribute));
    } else {
      run.left_out = KeepLabelled(data.rows(), *run.labels);
      rounds.push_back(RandomRounds(options, data, data.rows(), run));
    }
  }
  result.warnings = SplitWarnings(splits);

  const std::vector<EvalCell> cells = GridCells(options.grid);
  std::vector<PredictionRow> predictions;
  Evaluation evaluation(options, data, progress, stop);
  evaluation.Run(cells, runs, rounds, data.rows(), predictions);

  result.results_json =
      ResultsJson({options, cells, runs, data, evaluation.hog_available(), splits, result.warnings})
          .dump();
  ExperimentRow row;
  row.name = result.name;
  row.kind = "evaluate";
  row.dataset_file = std::filesystem::absolute(options.dataset).string();
  row.options_json = OptionsJson(options, attributes, data);
  row.results_json = result.results_json;
  ProjectDatabase db = ProjectDatabase::Open(options.project, ProjectDatabase::Access::kWrite);
  result.experiment_id = db.AddExperiment(row, predictions);
  result.predictions = static_cast<int64_t>(predictions.size());
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace tessera
