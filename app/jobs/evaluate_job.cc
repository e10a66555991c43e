#include "app/jobs/evaluate_job.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "app/jobs/evaluate_hog.h"
#include "core/features/voxel_features.h"
#include "core/util/error.h"
#include "io/db/project_database.h"

namespace tessera {
namespace {

using nlohmann::json;

// A model to train per attribute and round, and the subsets its test side is scored on.
struct Training {
  std::string method;
  std::string features;
  Subset subset;
  std::vector<EvalCell> cells;
};

std::vector<Training> TrainingsOf(const std::vector<EvalCell>& cells) {
  std::vector<Training> trainings;
  for (const EvalCell& cell : cells) {
    const Subset subset = TrainingSubset(cell.subset);
    auto it = std::find_if(trainings.begin(), trainings.end(), [&](const Training& t) {
      return t.method == cell.method && t.features == cell.features && t.subset == subset;
    });
    if (it == trainings.end()) {
      trainings.push_back({cell.method, cell.features, subset, {}});
      it = trainings.end() - 1;
    }
    it->cells.push_back(cell);
  }
  return trainings;
}

json CountsJson(const BinaryCounts& c) {
  auto number = [](double v) { return std::isnan(v) ? json(nullptr) : json(v); };
  return {{"accuracy", number(c.Accuracy())},
          {"ma", number(c.BalancedAccuracy())},
          {"f1", number(c.F1())},
          {"tp", c.tp},
          {"tn", c.tn},
          {"fp", c.fp},
          {"fn", c.fn}};
}

// What one round of one cell gives.
struct CellRound {
  double accuracy = std::nan("");  // balanced test set (the paper's figure)
  BinaryCounts balanced, frames, persons;
  int64_t train_samples = 0;
  double train_accuracy = std::nan("");
};

json CellRoundJson(const CellRound& r) {
  auto number = [](double v) { return std::isnan(v) ? json(nullptr) : json(v); };
  return {{"accuracy", number(r.accuracy)},   {"balanced_test_samples", r.balanced.total()},
          {"frames", CountsJson(r.frames)},   {"persons", CountsJson(r.persons)},
          {"train_samples", r.train_samples}, {"train_accuracy", number(r.train_accuracy)}};
}

// Mean ± std over rounds of the report's figures.
json SummaryJson(const std::vector<CellRound>& rounds) {
  auto summary = [&](auto value_of) {
    std::vector<double> values;
    for (const CellRound& r : rounds) values.push_back(value_of(r));
    const MeanStd s = Summarise(values);
    if (s.n == 0) return json(nullptr);
    return json{{"mean", s.mean}, {"std", s.std}, {"n", s.n}};
  };
  return {{"accuracy", summary([](const CellRound& r) { return r.accuracy; })},
          {"frame_ma", summary([](const CellRound& r) { return r.frames.BalancedAccuracy(); })},
          {"frame_f1", summary([](const CellRound& r) { return r.frames.F1(); })},
          {"person_accuracy", summary([](const CellRound& r) { return r.persons.Accuracy(); })},
          {"person_ma", summary([](const CellRound& r) { return r.persons.BalancedAccuracy(); })},
          {"person_f1", summary([](const CellRound& r) { return r.persons.F1(); })},
          {"train_accuracy", summary([](const CellRound& r) { return r.train_accuracy; })}};
}

double AccuracyOf(const std::vector<double>& scores, const std::vector<uint32_t>& rows,
                  const std::vector<int8_t>& labels) {
  BinaryCounts counts;
  for (size_t k = 0; k < rows.size(); ++k) counts.Add(labels[rows[k]], scores[k] > 0.0 ? 1 : 0);
  return counts.Accuracy();
}

// Distance bins of 0.5 m for the accuracy-against-distance chart.
void AddDistances(json& bins, const std::vector<EvalSample>& samples,
                  const std::vector<uint32_t>& rows, const std::vector<double>& scores,
                  const std::vector<int8_t>& labels) {
  for (size_t k = 0; k < rows.size(); ++k) {
    const double d = samples[rows[k]].distance;
    if (!std::isfinite(d)) continue;
    const std::string bin = std::to_string(static_cast<int>(std::floor(d / 0.5)));
    json& b = bins[bin];
    if (b.is_null()) b = {{"from", std::floor(d / 0.5) * 0.5}, {"n", 0}, {"right", 0}};
    b["n"] = b["n"].get<int64_t>() + 1;
    if ((scores[k] > 0.0 ? 1 : 0) == labels[rows[k]]) b["right"] = b["right"].get<int64_t>() + 1;
  }
}

struct AttributeRun {
  std::string attribute;
  const std::vector<int8_t>* labels = nullptr;
  std::map<std::string, std::vector<CellRound>> rounds;         // by cell key
  std::map<std::string, std::map<std::string, int64_t>> usage;  // cell key -> feature -> stumps
  std::map<std::string, json> distance_bins;                    // cell key -> bins
  std::map<std::string, int64_t> models;                        // cell key -> models trained
  std::map<std::string, int64_t> skipped;  // cell key -> rounds without both classes to train on
  LabelledRows left_out;
};

class Evaluation {
 public:
  Evaluation(const EvaluateOptions& options, TrainingData& data, ProgressSink& progress,
             const std::stop_token& stop)
      : options_(options), data_(data), progress_(progress), stop_(stop) {}

  void Run(const std::vector<EvalCell>& cells, std::vector<AttributeRun>& runs,
           std::vector<PredictionRow>& predictions) {
    const std::vector<Training> trainings = TrainingsOf(cells);
    base_rows_ = data_.rows();
    PrepareMatrices(trainings);
    if (std::any_of(trainings.begin(), trainings.end(),
                    [](const Training& t) { return t.method == "hog"; })) {
      hog_ = ComputeHogTable(data_.dataset(), base_rows_, progress_, stop_);
    }
    const int64_t total = static_cast<int64_t>(runs.size()) * options_.protocol.rounds *
                          static_cast<int64_t>(trainings.size());
    int64_t done = 0;
    for (AttributeRun& run : runs) {
      run.left_out = KeepLabelled(base_rows_, *run.labels);
      for (int round = 0; round < options_.protocol.rounds; ++round) {
        const auto [train_side, test_side] = SplitRows(run, round);
        for (const Training& training : trainings) {
          progress_.Report("evaluating", done++, total);
          ThrowIfStopped(stop_);
          RunTraining(run, round, training, train_side, test_side, predictions);
        }
      }
    }
    progress_.Report("evaluating", total, total);
  }

  bool hog_available() const { return hog_.available; }

 private:
  void PrepareMatrices(const std::vector<Training>& trainings) {
    for (const Training& t : trainings) {
      if (t.method == "ours") data_.Matrix(FeatureSetNamed(t.features).scaled, progress_, stop_);
    }
  }

  std::pair<std::vector<uint32_t>, std::vector<uint32_t>> SplitRows(const AttributeRun& run,
                                                                    int round) const {
    const std::vector<EvalSample>& samples = data_.eval_samples();
    const std::vector<int> subject_labels =
        SubjectLabels(samples, *run.labels, data_.subject_count());
    const std::vector<bool> train_subject = SplitSubjects(
        subject_labels,
        ProtocolSeed(options_.protocol.seed, {static_cast<uint64_t>(round), AttributeSeed(run)}));
    std::vector<uint32_t> train, test;
    for (uint32_t row : base_rows_) {
      (train_subject[static_cast<size_t>(samples[row].subject)] ? train : test).push_back(row);
    }
    return {train, test};
  }

  static uint64_t AttributeSeed(const AttributeRun& run) {
    uint64_t h = 1469598103934665603ull;  // FNV-1a: the seed follows the name, not the order
    for (char c : run.attribute) h = (h ^ static_cast<uint8_t>(c)) * 1099511628211ull;
    return h;
  }

  std::vector<uint32_t> Filter(const std::vector<uint32_t>& rows, const AttributeRun& run,
                               auto keep) const {
    std::vector<uint32_t> out;
    for (uint32_t row : rows) {
      const int8_t label = (*run.labels)[row];
      if ((label == 0 || label == 1) && keep(data_.eval_samples()[row])) out.push_back(row);
    }
    return out;
  }

  void RunTraining(AttributeRun& run, int round, const Training& training,
                   const std::vector<uint32_t>& train_side, const std::vector<uint32_t>& test_side,
                   std::vector<PredictionRow>& predictions) {
    const std::vector<int8_t>& labels = *run.labels;
    const uint64_t seed =
        ProtocolSeed(options_.protocol.seed, {static_cast<uint64_t>(round), AttributeSeed(run),
                                              static_cast<uint64_t>(training.subset), 1});
    std::vector<uint32_t> train = Filter(
        train_side, run, [&](const EvalSample& s) { return InTrainingSubset(training.subset, s); });
    train = BalanceByUndersampling(train, labels, seed);
    if (training.method == "hog" && !hog_.available) return;
    if (train.empty()) {  // the round's training side lacks a class
      for (const EvalCell& cell : training.cells) ++run.skipped[cell.Key()];
      return;
    }
    Scorer scorer = TrainScorer(run, training, train, seed);
    const std::vector<double> train_scores = scorer(train);
    for (const EvalCell& cell : training.cells) {
      std::vector<uint32_t> test = Filter(test_side, run, [&](const EvalSample& s) {
        return InTestSubset(cell.subset, s, options_.protocol.far_distance);
      });
      CheckDisjointSubjects(data_.eval_samples(), train, test);
      if (test.empty()) continue;
      const std::vector<double> scores = scorer(test);
      CellRound result;
      result.train_samples = static_cast<int64_t>(train.size());
      result.train_accuracy = AccuracyOf(train_scores, train, labels);
      Score(run, cell, round, test, scores, result, predictions);
      run.rounds[cell.Key()].push_back(result);
      ++run.models[cell.Key()];
    }
  }

  using Scorer = std::function<std::vector<double>(const std::vector<uint32_t>&)>;

  Scorer TrainScorer(AttributeRun& run, const Training& training,
                     const std::vector<uint32_t>& train, uint64_t seed) {
    const std::vector<int8_t>& labels = *run.labels;
    if (training.method == "hog") {
      const HogSvm svm = TrainHogOnRows(hog_, data_.eval_samples(), train, labels, seed);
      return [this, svm](const std::vector<uint32_t>& rows) { return ScoreHog(hog_, svm, rows); };
    }
    const FeatureSetInfo& features = FeatureSetNamed(training.features);
    const FeatureCache& matrix = data_.Matrix(features.scaled, progress_, stop_);
    const TrainedBoost trained = TrainOnRows(matrix, data_.set(), features, train,
                                             LabelsOf(train, labels), options_.learner);
    for (const EvalCell& cell : training.cells) {
      auto& usage = run.usage[cell.Key()];
      for (const Stump& s : trained.model.stumps) {
        ++usage[FeatureTable()[s.column % kFeatureCount].name];
      }
    }
    return [&matrix, model = trained.model](const std::vector<uint32_t>& rows) {
      return ScoreRows(model, matrix, rows);
    };
  }

  void Score(AttributeRun& run, const EvalCell& cell, int round, const std::vector<uint32_t>& test,
             const std::vector<double>& scores, CellRound& result,
             std::vector<PredictionRow>& predictions) const {
    const std::vector<int8_t>& labels = *run.labels;
    const std::vector<EvalSample>& samples = data_.eval_samples();
    const DatasetContents& contents = data_.dataset().contents();
    std::map<uint32_t, double> score_of;
    for (size_t k = 0; k < test.size(); ++k) {
      const uint32_t row = test[k];
      const int predicted = scores[k] > 0.0 ? 1 : 0;
      result.frames.Add(labels[row], predicted);
      score_of[row] = scores[k];
      PredictionRow p;
      p.cell = cell.Key();
      p.run = round;
      p.sample = row;
      p.attribute = run.attribute;
      p.person_code = contents.samples[row].person;
      p.detection_id = contents.samples[row].detection_id;
      p.label = labels[row];
      p.predicted = predicted;
      p.score = scores[k];
      predictions.push_back(std::move(p));
    }
    result.persons = PersonMajorityCounts(samples, test, labels, scores);
    const uint64_t seed = ProtocolSeed(
        options_.protocol.seed,
        {static_cast<uint64_t>(round), AttributeSeed(run), static_cast<uint64_t>(cell.subset), 2});
    for (uint32_t row : BalanceByUndersampling(test, labels, seed)) {
      result.balanced.Add(labels[row], score_of[row] > 0.0 ? 1 : 0);
    }
    result.accuracy = result.balanced.Accuracy();
    AddDistances(run.distance_bins[cell.Key()], samples, test, scores, labels);
  }

  const EvaluateOptions& options_;
  TrainingData& data_;
  ProgressSink& progress_;
  const std::stop_token& stop_;
  std::vector<uint32_t> base_rows_;
  HogTable hog_;
};

// Persons per label of an attribute (Fig. 3's n_pos and n_neg).
json PersonCounts(const DatasetContents& contents, size_t attribute) {
  int64_t yes = 0, no = 0, other = 0;
  for (const DatasetPerson& p : contents.persons) {
    const int8_t label = p.labels[attribute];
    ++(label == 1 ? yes : label == 0 ? no : other);
  }
  return {{"yes", yes}, {"no", no}, {"unlabelled", other}};
}

json ResultsJson(const EvaluateOptions& options, const std::vector<EvalCell>& cells,
                 const std::vector<AttributeRun>& runs, const TrainingData& data,
                 bool hog_available) {
  json cell_list = json::array();
  for (const EvalCell& c : cells) {
    cell_list.push_back({{"key", c.Key()},
                         {"method", c.method},
                         {"features", c.features},
                         {"subset", SubsetKey(c.subset)},
                         {"subset_name", SubsetName(c.subset)}});
  }
  json attributes = json::object();
  const DatasetContents& contents = data.dataset().contents();
  for (const AttributeRun& run : runs) {
    const auto index =
        static_cast<size_t>(std::find(contents.header.attributes.begin(),
                                      contents.header.attributes.end(), run.attribute) -
                            contents.header.attributes.begin());
    json per_cell = json::object();
    for (const auto& [key, rounds] : run.rounds) {
      json round_list = json::array();
      for (const CellRound& r : rounds) round_list.push_back(CellRoundJson(r));
      json usage = json::object();
      if (run.usage.count(key)) {
        for (const auto& [feature, n] : run.usage.at(key)) usage[feature] = n;
      }
      json bins = json::array();
      if (run.distance_bins.count(key)) {
        for (const auto& [bin, b] : run.distance_bins.at(key).items()) bins.push_back(b);
      }
      const auto skipped = run.skipped.find(key);
      per_cell[key] = {{"rounds", round_list},
                       {"summary", SummaryJson(rounds)},
                       {"models", run.models.at(key)},
                       {"skipped_rounds", skipped == run.skipped.end() ? 0 : skipped->second},
                       {"feature_usage", usage},
                       {"distance_bins", bins}};
    }
    attributes[run.attribute] = {
        {"persons", PersonCounts(contents, index)},
        {"left_out", {{"too_few_votes", run.left_out.too_few_votes}, {"ties", run.left_out.ties}}},
        {"cells", per_cell}};
  }
  return {{"grid", options.grid},
          {"rounds", options.protocol.rounds},
          {"seed", options.protocol.seed},
          {"frame_step", options.protocol.frame_step},
          {"far_distance", options.protocol.far_distance},
          {"weak", options.learner.boost.weak_count},
          {"backend", options.learner.backend},
          {"boost", BoostKindName(options.learner.boost.kind)},
          {"hog_available", hog_available},
          {"samples", contents.samples.size()},
          {"persons", contents.persons.size()},
          {"subjects", data.subject_count()},
          {"cells", cell_list},
          {"attributes", attributes}};
}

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
  EvaluateResult result;
  result.name = options.name.empty() ? DefaultExperimentName() : options.name;
  {
    const ProjectDatabase db =
        ProjectDatabase::Open(options.project, ProjectDatabase::Access::kRead);
    for (const ExperimentRow& e : db.Experiments()) {
      if (e.name == result.name) {
        throw InputError(options.project,
                         "there is already an experiment named '" + result.name + "'");
      }
    }
  }
  TrainingData::Options data_options = options.data;
  data_options.frame_step = options.protocol.frame_step;
  TrainingData data(options.dataset, data_options);
  std::vector<std::string> attributes = options.attributes;
  if (attributes.empty()) attributes = data.dataset().contents().header.attributes;
  std::vector<AttributeRun> runs;
  for (const std::string& a : attributes) {
    AttributeRun run;
    run.attribute = a;
    run.labels = &data.Labels(a);
    runs.push_back(std::move(run));
  }
  const std::vector<EvalCell> cells = GridCells(options.grid);
  std::vector<PredictionRow> predictions;
  Evaluation evaluation(options, data, progress, stop);
  evaluation.Run(cells, runs, predictions);

  const json results = ResultsJson(options, cells, runs, data, evaluation.hog_available());
  result.results_json = results.dump();
  ExperimentRow row;
  row.name = result.name;
  row.kind = "evaluate";
  row.dataset_file = std::filesystem::absolute(options.dataset).string();
  row.options_json =
      json{{"attributes", attributes},
           {"grid", options.grid},
           {"rounds", options.protocol.rounds},
           {"seed", options.protocol.seed},
           {"dataset_hash", data.dataset_hash()},
           {"box",
            {options.data.box.box_width, options.data.box.box_depth, options.data.box.box_height}},
           {"theta", options.data.box.theta}}
          .dump();
  row.results_json = result.results_json;
  ProjectDatabase db = ProjectDatabase::Open(options.project, ProjectDatabase::Access::kWrite);
  result.experiment_id = db.AddExperiment(row, predictions);
  result.predictions = static_cast<int64_t>(predictions.size());
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace tessera
