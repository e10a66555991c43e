#include "core/evaluation/protocol.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <stdexcept>

#include "core/util/random.h"

namespace tessera {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Ratio(double a, double b) { return b > 0.0 ? a / b : kNaN; }

// Fisher-Yates with the project's own generator, so a seed shuffles alike everywhere.
template <typename T>
void Shuffle(std::vector<T>& items, Rng& rng) {
  for (size_t i = items.size(); i > 1; --i) {
    const auto j = static_cast<size_t>(rng.Index(static_cast<int>(i)));
    std::swap(items[i - 1], items[j]);
  }
}

}  // namespace

const char* SubsetName(Subset subset) {
  switch (subset) {
    case Subset::kSequence1:
      return "(1)";
    case Subset::kSequences1To3:
      return "(1)-(3)";
    case Subset::kSequences1To4:
      return "(1)-(4)";
    case Subset::kFar:
      return "d>0.8m";
    case Subset::kFullSequence1:
      return "(1)";
    case Subset::kFullSequences1To3:
      return "(1)-(3)";
  }
  return "?";
}

std::string SubsetName(Subset subset, double far_distance) {
  if (subset != Subset::kFar) return SubsetName(subset);
  char name[32];
  std::snprintf(name, sizeof name, "d>%gm", far_distance);
  return name;
}

const char* SubsetKey(Subset subset) {
  switch (subset) {
    case Subset::kSequence1:
      return "seq1";
    case Subset::kSequences1To3:
      return "seq1-3";
    case Subset::kSequences1To4:
      return "seq1-4";
    case Subset::kFar:
      return "far";
    case Subset::kFullSequence1:
      return "full-seq1";
    case Subset::kFullSequences1To3:
      return "full-seq1-3";
  }
  return "?";
}

Subset SubsetFromKey(const std::string& key) {
  for (Subset s : kAllSubsets) {
    if (key == SubsetKey(s)) return s;
  }
  throw std::invalid_argument("unknown subset '" + key + "' (seq1, seq1-3, seq1-4 or far)");
}

Subset TrainingSubset(Subset subset) {
  return ScoredOnTheFullTestSet(subset) ? Subset::kSequences1To4 : subset;
}

bool ScoredOnTheFullTestSet(Subset subset) {
  return subset == Subset::kFar || subset == Subset::kFullSequence1 ||
         subset == Subset::kFullSequences1To3;
}

bool InTrainingSubset(Subset subset, const EvalSample& sample) {
  switch (TrainingSubset(subset)) {
    case Subset::kSequence1:
      return sample.sequence == 1;
    case Subset::kSequences1To3:
      return sample.sequence >= 1 && sample.sequence <= 3;
    default:
      return sample.sequence >= 1 && sample.sequence <= 4;
  }
}

bool InTestSubset(Subset subset, const EvalSample& sample, double far_distance) {
  switch (subset) {
    case Subset::kFullSequence1:
      return InTrainingSubset(Subset::kSequence1, sample);
    case Subset::kFullSequences1To3:
      return InTrainingSubset(Subset::kSequences1To3, sample);
    case Subset::kFar:
      // An unknown distance cannot be shown to be far, so it is left out of the far subset.
      return InTrainingSubset(subset, sample) && sample.distance > far_distance;
    default:
      return InTrainingSubset(subset, sample);
  }
}

void ProtocolOptions::Check() const {
  if (rounds < 1 || rounds > 1000) throw std::invalid_argument("rounds must be in 1..1000");
  if (frame_step < 1) throw std::invalid_argument("the frame step must be at least 1");
  if (!(far_distance >= 0.0)) throw std::invalid_argument("the far distance must be >= 0");
}

std::vector<uint32_t> SubsampleFrames(const std::vector<EvalSample>& samples, int frame_step) {
  // Rank of each frame within its person and sequence, in frame order.
  std::map<std::pair<int, int>, std::vector<std::pair<int64_t, uint32_t>>> runs;
  std::vector<uint32_t> kept;
  for (uint32_t i = 0; i < samples.size(); ++i) {
    const EvalSample& s = samples[i];
    if (s.sequence >= 2 && s.sequence <= 4) {
      runs[{s.person, s.sequence}].push_back({s.frame, i});
    } else {
      kept.push_back(i);
    }
  }
  for (auto& [key, frames] : runs) {
    std::sort(frames.begin(), frames.end());
    for (size_t k = 0; k < frames.size(); k += static_cast<size_t>(frame_step)) {
      kept.push_back(frames[k].second);
    }
  }
  std::sort(kept.begin(), kept.end());
  return kept;
}

std::vector<int> SubjectLabels(const std::vector<EvalSample>& samples,
                               const std::vector<int8_t>& sample_labels, int subject_count) {
  std::vector<std::array<int64_t, 2>> counts(static_cast<size_t>(subject_count), {0, 0});
  for (size_t i = 0; i < samples.size(); ++i) {
    const int8_t label = sample_labels[i];
    if (label == 0 || label == 1) {
      ++counts[static_cast<size_t>(samples[i].subject)][static_cast<size_t>(label)];
    }
  }
  std::vector<int> labels(counts.size(), -1);
  for (size_t s = 0; s < counts.size(); ++s) {
    if (counts[s][0] + counts[s][1] > 0) labels[s] = counts[s][1] >= counts[s][0] ? 1 : 0;
  }
  return labels;
}

std::vector<bool> SplitSubjects(const std::vector<int>& subject_labels, uint64_t round_seed) {
  Rng rng(round_seed);
  std::vector<bool> train(subject_labels.size(), false);
  bool round_up = rng.Bernoulli(0.5);
  for (int stratum : {1, 0, -1}) {
    std::vector<size_t> members;
    for (size_t s = 0; s < subject_labels.size(); ++s) {
      if (subject_labels[s] == stratum) members.push_back(s);
    }
    Shuffle(members, rng);
    size_t half = members.size() / 2;
    if (members.size() % 2 == 1) {
      half += round_up ? 1 : 0;
      round_up = !round_up;
    }
    for (size_t k = 0; k < half; ++k) train[members[k]] = true;
  }
  return train;
}

void CheckDisjointSubjects(const std::vector<EvalSample>& samples,
                           const std::vector<uint32_t>& train, const std::vector<uint32_t>& test) {
  std::vector<bool> in_train;
  for (uint32_t i : train) {
    const auto s = static_cast<size_t>(samples[i].subject);
    if (s >= in_train.size()) in_train.resize(s + 1, false);
    in_train[s] = true;
  }
  for (uint32_t i : test) {
    const auto s = static_cast<size_t>(samples[i].subject);
    if (s < in_train.size() && in_train[s]) {
      throw std::logic_error("subject " + std::to_string(s) +
                             " has samples in both the training and the test set (sample " +
                             std::to_string(i) + ")");
    }
  }
}

std::vector<uint32_t> BalanceByUndersampling(const std::vector<uint32_t>& samples,
                                             const std::vector<int8_t>& labels, uint64_t seed) {
  std::vector<uint32_t> by_class[2];
  for (uint32_t i : samples) {
    const int8_t label = labels[i];
    if (label != 0 && label != 1) throw std::invalid_argument("balancing needs labels 0 or 1");
    by_class[static_cast<size_t>(label)].push_back(i);
  }
  const size_t keep = std::min(by_class[0].size(), by_class[1].size());
  Rng rng(seed);
  std::vector<uint32_t> kept;
  for (auto& members : by_class) {
    Shuffle(members, rng);
    kept.insert(kept.end(), members.begin(), members.begin() + static_cast<long>(keep));
  }
  std::sort(kept.begin(), kept.end());
  return kept;
}

uint64_t ProtocolSeed(uint64_t base, std::initializer_list<uint64_t> path) {
  return SeedFor(base, path);
}

void BinaryCounts::Add(int label, int predicted) {
  if (label == 1) {
    ++(predicted == 1 ? tp : fn);
  } else {
    ++(predicted == 1 ? fp : tn);
  }
}

double BinaryCounts::Accuracy() const {
  return Ratio(static_cast<double>(tp + tn), static_cast<double>(total()));
}

double BinaryCounts::BalancedAccuracy() const {
  const double recall_yes = Ratio(static_cast<double>(tp), static_cast<double>(tp + fn));
  const double recall_no = Ratio(static_cast<double>(tn), static_cast<double>(tn + fp));
  return (recall_yes + recall_no) / 2.0;  // NaN when either class is absent
}

double BinaryCounts::F1() const {
  return Ratio(2.0 * static_cast<double>(tp), static_cast<double>(2 * tp + fp + fn));
}

BinaryCounts PersonMajorityCounts(const std::vector<EvalSample>& samples,
                                  const std::vector<uint32_t>& test,
                                  const std::vector<int8_t>& labels,
                                  const std::vector<double>& scores) {
  struct Tally {
    int label = 0;
    int64_t yes = 0, no = 0;
    double score = 0.0;
  };
  std::map<int, Tally> persons;
  for (size_t k = 0; k < test.size(); ++k) {
    const uint32_t i = test[k];
    Tally& t = persons[samples[i].person];
    t.label = labels[i];
    ++(scores[k] > 0.0 ? t.yes : t.no);
    t.score += scores[k];
  }
  BinaryCounts counts;
  for (const auto& [person, t] : persons) {
    const int predicted = t.yes != t.no ? (t.yes > t.no ? 1 : 0) : (t.score > 0.0 ? 1 : 0);
    counts.Add(t.label, predicted);
  }
  return counts;
}

MeanStd Summarise(const std::vector<double>& values) {
  MeanStd out;
  double sum = 0.0;
  for (double v : values) {
    if (std::isnan(v)) continue;
    sum += v;
    ++out.n;
  }
  if (out.n == 0) return {kNaN, kNaN, 0};
  out.mean = sum / out.n;
  double squares = 0.0;
  for (double v : values) {
    if (!std::isnan(v)) squares += (v - out.mean) * (v - out.mean);
  }
  out.std = out.n > 1 ? std::sqrt(squares / (out.n - 1)) : 0.0;
  return out;
}

}  // namespace tessera
