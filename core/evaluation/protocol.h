#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace tessera {

// The evaluation protocol of the first paper, Sec. V (docs/design.md, Method notes: Evaluation):
// rounds of repeated random sub-sampling split 50/50 by subject and stratified by label, frames of
// sequences 2-4 subsampled, training and test sets balanced by undersampling frames, subsets by
// sequence and distance. Pure functions of their inputs and a seed (docs/evaluation.md).

// What the protocol needs of one sample of the dataset file.
struct EvalSample {
  int person = 0;     // index into the dataset's persons
  int subject = 0;    // index of the person's subject (same human, several persons)
  int sequence = -1;  // SRL sequence 1-4, -1 when the recording has none
  int64_t frame = 0;
  double distance = 0.0;  // NaN when unknown
};

// The subsets of the evaluation. Fig. 3's kSequence1 is trained and tested on sequence 1. Fig. 4
// trains one model per round on sequences (1)-(4) and scores it on the frames of each subset of
// its one balanced test set (docs/evaluation.md, Subsets: the authors' own per-frame results give
// this reading): kFullSequence1, kFullSequences1To3, kSequences1To4 and kFar (farther than
// 0.8 m). kSequences1To3, trained and tested on (1)-(3), is what the official lists of sequences
// 1-3 (fold100-104) describe; experiments before 2026-12-24 also trained their (1) cell of Fig. 4
// on sequence 1 alone.
enum class Subset {
  kSequence1,
  kSequences1To3,
  kSequences1To4,
  kFar,
  kFullSequence1,
  kFullSequences1To3
};
inline constexpr std::array<Subset, 6> kAllSubsets = {
    Subset::kSequence1, Subset::kSequences1To3, Subset::kSequences1To4,
    Subset::kFar,       Subset::kFullSequence1, Subset::kFullSequences1To3};
// Fig. 4's columns, in the paper's order.
inline constexpr std::array<Subset, 4> kFig4Subsets = {
    Subset::kFullSequence1, Subset::kFullSequences1To3, Subset::kSequences1To4, Subset::kFar};
const char* SubsetName(Subset subset);  // "(1)", "(1)-(3)", "(1)-(4)", "d>0.8m"
// The same, the far subset with its threshold: "d>1.2m" for 1.2.
std::string SubsetName(Subset subset, double far_distance);
// "seq1", "seq1-3", "seq1-4", "far", "full-seq1", "full-seq1-3"
const char* SubsetKey(Subset subset);
Subset SubsetFromKey(const std::string& key);  // throws std::invalid_argument
// The subset whose model a subset's test side is scored with: (1)-(4) for the Fig. 4 subsets.
Subset TrainingSubset(Subset subset);
// Whether the subset's test frames are a share of the (1)-(4) model's balanced test set, taken
// as they fall rather than balanced again (kFar and the kFull subsets).
bool ScoredOnTheFullTestSet(Subset subset);
bool InTrainingSubset(Subset subset, const EvalSample& sample);
bool InTestSubset(Subset subset, const EvalSample& sample, double far_distance);

struct ProtocolOptions {
  int rounds = 10;
  uint64_t seed = 1;
  int frame_step = 5;         // sequences 2-4: every 5th frame of a person's sequence
  double far_distance = 0.8;  // m, the d > 0.8 m subset
  void Check() const;         // throws std::invalid_argument
};

// Samples kept by the frame subsampling: all of sequence 1 and of recordings without a sequence;
// of sequences 2-4, every frame_step-th frame of each person and sequence in frame order, starting
// with the first (relative to the export's own step, which already thinned the frames).
std::vector<uint32_t> SubsampleFrames(const std::vector<EvalSample>& samples, int frame_step);

// A subject's label for stratification: the majority of its persons' valid labels (1 or 0),
// -1 when it has none (its samples are left out anyway).
std::vector<int> SubjectLabels(const std::vector<EvalSample>& samples,
                               const std::vector<int8_t>& sample_labels, int subject_count);

// One round's split: train_subject[s] is true for the training side. Within each label stratum
// (1, 0, unlabelled) the subjects are shuffled by the round's seed and the first half (rounded
// alternately up and down across strata, so the sides stay within one subject) train.
std::vector<bool> SplitSubjects(const std::vector<int>& subject_labels, uint64_t round_seed);

// Throws std::logic_error naming the subject when a subject has samples on both sides: the
// evaluation job checks every split it uses with this, official lists included.
void CheckDisjointSubjects(const std::vector<EvalSample>& samples,
                           const std::vector<uint32_t>& train, const std::vector<uint32_t>& test);

// Undersamples the majority class frame by frame: all of the minority, the same number of the
// majority drawn by the seed. Returned in ascending sample order. Labels are 1 or 0 only.
std::vector<uint32_t> BalanceByUndersampling(const std::vector<uint32_t>& samples,
                                             const std::vector<int8_t>& labels, uint64_t seed);

// Seed of one part of an evaluation (round, attribute, purpose), independent of the order in
// which the parts run.
uint64_t ProtocolSeed(uint64_t base, std::initializer_list<uint64_t> path);

// Binary confusion counts and the scores of the report.
struct BinaryCounts {
  int64_t tp = 0, tn = 0, fp = 0, fn = 0;
  void Add(int label, int predicted);
  int64_t total() const { return tp + tn + fp + fn; }
  double Accuracy() const;          // NaN when empty
  double BalancedAccuracy() const;  // mA: mean of the two recalls; NaN when a class is absent
  double F1() const;                // of the positive class; NaN when undefined
};

// Per-person majority of predicted frame labels (a tie goes to the sign of the summed score);
// each person is counted once with its label.
BinaryCounts PersonMajorityCounts(const std::vector<EvalSample>& samples,
                                  const std::vector<uint32_t>& test,
                                  const std::vector<int8_t>& labels,
                                  const std::vector<double>& scores);

struct MeanStd {
  double mean = 0.0;
  double std = 0.0;  // n - 1; 0 for a single value
  int n = 0;
};
MeanStd Summarise(const std::vector<double>& values);  // NaNs are left out

}  // namespace tessera
