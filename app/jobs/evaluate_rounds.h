#pragma once

// Private to the evaluate job: the rounds of an attribute and the models each round trains and
// scores, cell by cell (docs/evaluation.md, The protocol).

#include <functional>
#include <optional>
#include <stop_token>
#include <string>
#include <vector>

#include "app/jobs/evaluate_hog.h"
#include "app/jobs/evaluate_results.h"
#include "io/db/project_database.h"

namespace tessera {

// The rows of one round of one attribute.
struct EvalRound {
  int round = 0;
  std::string split;             // --splits: the key of the pair of lists
  std::optional<Subset> subset;  // --splits: the training subset of the pair; else every subset
  // --splits: `train` and `test` are the listed samples, used as they are (no balancing; the
  // Fig. 4 cells take their subset's share of the test list). Else the two sides of the subject
  // split.
  bool listed = false;
  std::vector<uint32_t> train, test;
  const std::vector<int8_t>* labels = nullptr;  // the dataset's, or the lists'
};

// Random sub-sampling by subject (Sec. V): `rounds` splits of `rows`, by the protocol's seeds.
std::vector<EvalRound> RandomRounds(const EvaluateOptions& options, const TrainingData& data,
                                    const std::vector<uint32_t>& rows, const AttributeRun& run);

// The rounds of one attribute's pairs of lists.
std::vector<EvalRound> ListedRounds(const std::vector<SplitRound>& splits,
                                    const std::string& attribute);

// One model to train and score: of attribute runs[run], its round rounds[run][round], the
// training `training` of the grid (the cells sharing one model, e.g. seq1-4 and far).
struct EvalItem {
  size_t run = 0, round = 0, training = 0;
};

// Trains and scores every cell of every round; results go to the runs, test frames to
// `predictions`. `rounds[i]` are the rounds of `runs[i]`.
class Evaluation {
 public:
  Evaluation(const EvaluateOptions& options, TrainingData& data, const std::vector<EvalCell>& cells,
             ProgressSink& progress, const std::stop_token& stop)
      : options_(options),
        data_(data),
        trainings_(TrainingsOf(cells)),
        progress_(progress),
        stop_(stop) {}

  // Every item, in the order Run takes them (attribute, round, training).
  std::vector<EvalItem> Items(const std::vector<std::vector<EvalRound>>& rounds) const;
  // The feature matrices the items' trainings read, and the HOG descriptors of `hog_rows`.
  void Prepare(const std::vector<EvalItem>& items, const std::vector<uint32_t>& hog_rows);
  // Trains and scores one item into `run` (the item's attribute) and `predictions`.
  void RunItem(const EvalItem& item, const std::vector<std::vector<EvalRound>>& rounds,
               AttributeRun& run, std::vector<PredictionRow>& predictions);
  // Prepare and RunItem for every item, reporting progress.
  void Run(std::vector<AttributeRun>& runs, const std::vector<std::vector<EvalRound>>& rounds,
           const std::vector<uint32_t>& hog_rows, std::vector<PredictionRow>& predictions);

  bool hog_available() const { return hog_.available; }

 private:
  // A model to train per attribute and round, and the cells its test side is scored for.
  struct Training {
    std::string method;
    std::string features;
    Subset subset;
    std::vector<EvalCell> cells;
  };
  using Scorer = std::function<std::vector<double>(const std::vector<uint32_t>&)>;

  static std::vector<Training> TrainingsOf(const std::vector<EvalCell>& cells);
  void RunTraining(AttributeRun& run, const EvalRound& round, const Training& training,
                   std::vector<PredictionRow>& predictions);
  std::vector<uint32_t> TrainRows(const EvalRound& round, const Training& training,
                                  uint64_t seed) const;
  std::vector<uint32_t> TestRows(const EvalRound& round, const EvalCell& cell) const;
  // The rows of `test` (the cell's TestRows) its accuracy is taken on: balanced by undersampling,
  // or for a Fig. 4 subset its share of the (1)-(4) cell's balanced set.
  std::vector<uint32_t> BalancedTestRows(const AttributeRun& run, const EvalCell& cell,
                                         const EvalRound& round,
                                         const std::vector<uint32_t>& test) const;
  // Trains the cell's model and returns its scorer; `voxels` gets the voxels its stumps use.
  Scorer TrainScorer(AttributeRun& run, const Training& training,
                     const std::vector<uint32_t>& train, const std::vector<int8_t>& labels,
                     uint64_t seed, std::map<int64_t, int64_t>& voxels);
  void Score(AttributeRun& run, const EvalCell& cell, const EvalRound& round,
             const std::vector<uint32_t>& test, const std::vector<double>& scores,
             CellRound& result, std::vector<PredictionRow>& predictions) const;

  const EvaluateOptions& options_;
  TrainingData& data_;
  std::vector<Training> trainings_;
  ProgressSink& progress_;
  const std::stop_token& stop_;
  HogTable hog_;
};

}  // namespace tessera
