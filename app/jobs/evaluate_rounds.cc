#include "app/jobs/evaluate_rounds.h"

#include <algorithm>
#include <iterator>
#include <map>

#include "core/features/voxel_features.h"
#include "core/util/error.h"
#include "core/util/random.h"

namespace tessera {
namespace {

// The seed of one part of an attribute's round: it follows the attribute's name, not its place
// among the attributes evaluated.
uint64_t PartSeed(uint64_t base, int round, const std::string& attribute, Subset subset,
                  uint64_t purpose) {
  return ProtocolSeed(base, {static_cast<uint64_t>(round), Fnv1a(attribute),
                             static_cast<uint64_t>(subset), purpose});
}

double AccuracyOf(const std::vector<double>& scores, const std::vector<uint32_t>& rows,
                  const std::vector<int8_t>& labels) {
  BinaryCounts counts;
  for (size_t k = 0; k < rows.size(); ++k) counts.Add(labels[rows[k]], scores[k] > 0.0 ? 1 : 0);
  return counts.Accuracy();
}

bool HasBothClasses(const std::vector<uint32_t>& rows, const std::vector<int8_t>& labels) {
  bool seen[2] = {false, false};
  for (uint32_t row : rows) {
    const int8_t label = labels[row];
    if (label == 0 || label == 1) seen[label == 1 ? 1 : 0] = true;
  }
  return seen[0] && seen[1];
}

std::vector<uint32_t> Labelled(const std::vector<uint32_t>& rows, const std::vector<int8_t>& labels,
                               const auto& keep) {
  std::vector<uint32_t> out;
  for (uint32_t row : rows) {
    const int8_t label = labels[row];
    if ((label == 0 || label == 1) && keep(row)) out.push_back(row);
  }
  return out;
}

CellRound SkippedRound(const EvalRound& round, const char* reason) {
  CellRound r;
  r.round = round.round;
  r.split = round.split;
  r.skipped = reason;
  return r;
}

}  // namespace

std::vector<EvalRound> RandomRounds(const EvaluateOptions& options, const TrainingData& data,
                                    const std::vector<uint32_t>& rows, const AttributeRun& run) {
  const std::vector<EvalSample>& samples = data.eval_samples();
  const std::vector<int> subject_labels = SubjectLabels(samples, *run.labels, data.subject_count());
  std::vector<EvalRound> rounds;
  for (int r = 0; r < options.protocol.rounds; ++r) {
    const std::vector<bool> train_subject = SplitSubjects(
        subject_labels,
        ProtocolSeed(options.protocol.seed, {static_cast<uint64_t>(r), Fnv1a(run.attribute)}));
    EvalRound round;
    round.round = r;
    round.labels = run.labels;
    for (uint32_t row : rows) {
      (train_subject[static_cast<size_t>(samples[row].subject)] ? round.train : round.test)
          .push_back(row);
    }
    rounds.push_back(std::move(round));
  }
  return rounds;
}

std::vector<EvalRound> ListedRounds(const std::vector<SplitRound>& splits,
                                    const std::string& attribute) {
  std::vector<EvalRound> rounds;
  for (const SplitRound& s : splits) {
    if (s.attribute != attribute) continue;
    EvalRound round;
    round.round = s.round;
    round.split = s.key;
    round.subset = s.subset;
    round.listed = true;
    round.train = s.train;
    round.test = s.test;
    round.labels = &s.labels;
    rounds.push_back(std::move(round));
  }
  return rounds;
}

std::vector<Evaluation::Training> Evaluation::TrainingsOf(const std::vector<EvalCell>& cells) {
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

namespace {

bool Applies(const EvalRound& round, Subset training_subset) {
  return !round.subset || *round.subset == training_subset;
}

}  // namespace

std::vector<EvalItem> Evaluation::Items(const std::vector<std::vector<EvalRound>>& rounds) const {
  std::vector<EvalItem> items;
  for (size_t i = 0; i < rounds.size(); ++i) {
    for (size_t r = 0; r < rounds[i].size(); ++r) {
      for (size_t t = 0; t < trainings_.size(); ++t) {
        if (Applies(rounds[i][r], trainings_[t].subset)) items.push_back({i, r, t});
      }
    }
  }
  return items;
}

void Evaluation::Prepare(const std::vector<EvalItem>& items,
                         const std::vector<uint32_t>& hog_rows) {
  std::vector<bool> used(trainings_.size(), false);
  for (const EvalItem& item : items) used[item.training] = true;
  bool hog = false;
  for (size_t t = 0; t < trainings_.size(); ++t) {
    if (!used[t]) continue;
    if (trainings_[t].method == "ours") {
      data_.Matrix(FeatureSetNamed(trainings_[t].features).scaled, progress_, stop_);
    } else if (trainings_[t].method == "hog") {
      hog = true;
    }
  }
  if (hog) hog_ = CachedHogTable(data_, hog_rows, progress_, stop_);
}

void Evaluation::RunItem(const EvalItem& item, const std::vector<std::vector<EvalRound>>& rounds,
                         AttributeRun& run, std::vector<PredictionRow>& predictions) {
  ThrowIfStopped(stop_);
  RunTraining(run, rounds[item.run][item.round], trainings_[item.training], predictions);
}

void Evaluation::Run(std::vector<AttributeRun>& runs,
                     const std::vector<std::vector<EvalRound>>& rounds,
                     const std::vector<uint32_t>& hog_rows,
                     std::vector<PredictionRow>& predictions) {
  const std::vector<EvalItem> items = Items(rounds);
  Prepare(items, hog_rows);
  const auto total = static_cast<int64_t>(items.size());
  for (int64_t done = 0; done < total; ++done) {
    progress_.Report("evaluating", done, total);
    const EvalItem& item = items[static_cast<size_t>(done)];
    RunItem(item, rounds, runs[item.run], predictions);
  }
  progress_.Report("evaluating", total, total);
}

std::vector<uint32_t> Evaluation::TrainRows(const EvalRound& round, const Training& training,
                                            uint64_t seed) const {
  if (round.listed) return round.train;
  const std::vector<EvalSample>& samples = data_.eval_samples();
  const std::vector<uint32_t> train = Labelled(round.train, *round.labels, [&](uint32_t row) {
    return InTrainingSubset(training.subset, samples[row]);
  });
  return BalanceByUndersampling(train, *round.labels, seed);
}

std::vector<uint32_t> Evaluation::TestRows(const EvalRound& round, const EvalCell& cell) const {
  const std::vector<EvalSample>& samples = data_.eval_samples();
  const double far = options_.protocol.far_distance;
  // The listed samples as they are; of them, a Fig. 4 cell takes its subset's frames.
  if (round.listed && !ScoredOnTheFullTestSet(cell.subset)) return round.test;
  return Labelled(round.test, *round.labels,
                  [&](uint32_t row) { return InTestSubset(cell.subset, samples[row], far); });
}

std::vector<uint32_t> Evaluation::BalancedTestRows(const AttributeRun& run, const EvalCell& cell,
                                                   const EvalRound& round,
                                                   const std::vector<uint32_t>& test) const {
  if (round.listed) return test;  // the lists are balanced already
  const std::vector<int8_t>& labels = *round.labels;
  if (!ScoredOnTheFullTestSet(cell.subset)) {
    return BalanceByUndersampling(
        test, labels, PartSeed(options_.protocol.seed, round.round, run.attribute, cell.subset, 2));
  }
  // The paper scores one balanced test set per round and reads each subset's frames off it
  // (docs/evaluation.md, Subsets), so a subset's classes need not be even.
  const EvalCell full{cell.method, cell.features, Subset::kSequences1To4};
  const std::vector<uint32_t> balanced = BalancedTestRows(run, full, round, TestRows(round, full));
  std::vector<uint32_t> share;
  std::set_intersection(balanced.begin(), balanced.end(), test.begin(), test.end(),
                        std::back_inserter(share));
  return share;
}

void Evaluation::RunTraining(AttributeRun& run, const EvalRound& round, const Training& training,
                             std::vector<PredictionRow>& predictions) {
  const std::vector<int8_t>& labels = *round.labels;
  const uint64_t seed =
      PartSeed(options_.protocol.seed, round.round, run.attribute, training.subset, 1);
  const std::vector<uint32_t> train = TrainRows(round, training, seed);
  auto skip = [&](const char* reason) {
    for (const EvalCell& cell : training.cells) {
      run.rounds[cell.Key()].push_back(SkippedRound(round, reason));
    }
  };
  if (training.method == "hog" && !hog_.available) return skip(kSkipHogNotApplicable);
  if (!HasBothClasses(train, labels)) return skip(kSkipOneClassInTraining);
  std::map<int64_t, int64_t> voxels;
  const Scorer scorer = TrainScorer(run, training, train, labels, seed, voxels);
  const std::vector<double> train_scores = scorer(train);
  for (const EvalCell& cell : training.cells) {
    ++run.models[cell.Key()];
    const std::vector<uint32_t> test = TestRows(round, cell);
    CheckDisjointSubjects(data_.eval_samples(), train, test);
    if (test.empty()) {
      run.rounds[cell.Key()].push_back(SkippedRound(round, kSkipNoTestSamples));
      continue;
    }
    const std::vector<double> scores = scorer(test);
    CellRound result;
    result.round = round.round;
    result.split = round.split;
    result.train_samples = static_cast<int64_t>(train.size());
    result.train_accuracy = AccuracyOf(train_scores, train, labels);
    result.voxels = voxels;
    Score(run, cell, round, test, scores, result, predictions);
    run.rounds[cell.Key()].push_back(result);
  }
}

Evaluation::Scorer Evaluation::TrainScorer(AttributeRun& run, const Training& training,
                                           const std::vector<uint32_t>& train,
                                           const std::vector<int8_t>& labels, uint64_t seed,
                                           std::map<int64_t, int64_t>& voxels) {
  if (training.method == "hog") {
    const HogSvm svm = TrainHogOnRows(hog_, data_.eval_samples(), train, labels, seed);
    return [this, svm](const std::vector<uint32_t>& rows) { return ScoreHog(hog_, svm, rows); };
  }
  const FeatureSetInfo& features = FeatureSetNamed(training.features);
  const FeatureCache& matrix = data_.Matrix(features.scaled, progress_, stop_);
  const TrainedBoost trained =
      TrainOnRows(matrix, data_.set(), features, train, LabelsOf(train, labels), options_.learner);
  for (const EvalCell& cell : training.cells) {
    auto& usage = run.usage[cell.Key()];
    for (const Stump& s : trained.model.stumps) {
      ++usage[FeatureTable()[s.column % kFeatureCount].name];
    }
  }
  // A matrix column is voxel × kFeatureCount + feature (the feature usage above reads the same).
  for (const Stump& s : trained.model.stumps)
    ++voxels[static_cast<int64_t>(s.column / kFeatureCount)];
  return [&matrix, model = trained.model](const std::vector<uint32_t>& rows) {
    return ScoreRows(model, matrix, rows);
  };
}

void Evaluation::Score(AttributeRun& run, const EvalCell& cell, const EvalRound& round,
                       const std::vector<uint32_t>& test, const std::vector<double>& scores,
                       CellRound& result, std::vector<PredictionRow>& predictions) const {
  const std::vector<int8_t>& labels = *round.labels;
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
    p.run = round.round;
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
  for (uint32_t row : BalancedTestRows(run, cell, round, test))
    result.balanced.Add(labels[row], score_of[row] > 0.0 ? 1 : 0);
  result.accuracy = result.balanced.Accuracy();
  AddDistances(run.distance_bins[cell.Key()], samples, test, scores, labels);
}

}  // namespace tessera
