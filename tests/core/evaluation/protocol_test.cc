#include "core/evaluation/protocol.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace tessera {
namespace {

// persons × sequences 1-4 × frames; subject = person / 2 (two persons per human).
std::vector<EvalSample> MakeSamples(int persons, int frames_per_sequence) {
  std::vector<EvalSample> samples;
  for (int p = 0; p < persons; ++p) {
    for (int seq = 1; seq <= 4; ++seq) {
      for (int f = 0; f < frames_per_sequence; ++f) {
        // Frames out of order, so subsampling must sort.
        samples.push_back({p, p / 2, seq, (f * 7) % frames_per_sequence, 0.5 + 0.1 * f});
      }
    }
  }
  return samples;
}

TEST(Protocol, SubsampleKeepsSequenceOneAndEveryFifthFrameOfTheOthers) {
  const auto samples = MakeSamples(2, 12);
  const auto kept = SubsampleFrames(samples, 5);
  int seq1 = 0, others = 0;
  std::set<int64_t> frames;
  for (uint32_t i : kept) {
    if (samples[i].sequence == 1) {
      ++seq1;
    } else {
      ++others;
      frames.insert(samples[i].frame);
    }
  }
  EXPECT_EQ(seq1, 2 * 12);
  EXPECT_EQ(others, 2 * 3 * 3);  // frames 0, 5, 10 of each person and sequence
  EXPECT_EQ(frames, (std::set<int64_t>{0, 5, 10}));
  EXPECT_TRUE(std::is_sorted(kept.begin(), kept.end()));
}

TEST(Protocol, SplitIsBySubjectStratifiedAndSeeded) {
  std::vector<int> subject_labels;
  for (int s = 0; s < 41; ++s) subject_labels.push_back(s < 30 ? 1 : 0);
  subject_labels.push_back(-1);
  const auto a = SplitSubjects(subject_labels, 11);
  EXPECT_EQ(a, SplitSubjects(subject_labels, 11));
  EXPECT_NE(a, SplitSubjects(subject_labels, 12));
  int train_yes = 0, train_no = 0, train_unlabelled = 0;
  for (size_t s = 0; s < subject_labels.size(); ++s) {
    if (!a[s]) continue;
    if (subject_labels[s] == 1) ++train_yes;
    if (subject_labels[s] == 0) ++train_no;
    if (subject_labels[s] == -1) ++train_unlabelled;
  }
  EXPECT_EQ(train_yes, 15);
  EXPECT_TRUE(train_no == 5 || train_no == 6);  // 11 "no" subjects split 5/6
  // Odd strata round alternately up and down, so the sides stay within one subject.
  EXPECT_EQ(train_no + train_unlabelled, 6);
}

TEST(Protocol, DisjointCheckCatchesASubjectOnBothSides) {
  const auto samples = MakeSamples(4, 2);  // subjects 0 and 1
  std::vector<uint32_t> train, test;
  for (uint32_t i = 0; i < samples.size(); ++i) {
    (samples[i].subject == 0 ? train : test).push_back(i);
  }
  EXPECT_NO_THROW(CheckDisjointSubjects(samples, train, test));
  // Person 1 belongs to subject 0: putting one of its frames in the test set must be caught,
  // although no person appears on both sides... but its subject does.
  train.clear();
  test.clear();
  for (uint32_t i = 0; i < samples.size(); ++i) {
    (samples[i].person == 0 || samples[i].person == 2 ? train : test).push_back(i);
  }
  EXPECT_THROW(CheckDisjointSubjects(samples, train, test), std::logic_error);
}

TEST(Protocol, BalancingKeepsTheMinorityAndAsManyOfTheMajority) {
  std::vector<int8_t> labels;
  std::vector<uint32_t> rows;
  for (uint32_t i = 0; i < 100; ++i) {
    labels.push_back(i < 30 ? 1 : 0);
    rows.push_back(i);
  }
  const auto kept = BalanceByUndersampling(rows, labels, 5);
  ASSERT_EQ(kept.size(), 60u);
  int yes = 0;
  for (uint32_t i : kept) yes += labels[i];
  EXPECT_EQ(yes, 30);
  EXPECT_EQ(kept, BalanceByUndersampling(rows, labels, 5));
  EXPECT_NE(kept, BalanceByUndersampling(rows, labels, 6));
}

TEST(Protocol, SubsetsSelectSequencesAndTheFarSideOnlyForTesting) {
  EvalSample near{0, 0, 4, 0, 0.6};
  EvalSample far{0, 0, 4, 0, 1.5};
  EvalSample unknown{0, 0, 2, 0, std::nan("")};
  EXPECT_FALSE(InTrainingSubset(Subset::kSequences1To3, near));
  EXPECT_TRUE(InTrainingSubset(Subset::kFar, near));  // trained on (1)-(4)
  EXPECT_FALSE(InTestSubset(Subset::kFar, near, 0.8));
  EXPECT_TRUE(InTestSubset(Subset::kFar, far, 0.8));
  EXPECT_FALSE(InTestSubset(Subset::kFar, unknown, 0.8));
  EXPECT_TRUE(InTestSubset(Subset::kSequences1To3, unknown, 0.8));
  EXPECT_EQ(SubsetFromKey("seq1-3"), Subset::kSequences1To3);
  // Fig. 4's (1) and (1)-(3): the (1)-(4) model, tested on its frames of those sequences.
  for (Subset s : {Subset::kFullSequence1, Subset::kFullSequences1To3}) {
    EXPECT_EQ(TrainingSubset(s), Subset::kSequences1To4);
    EXPECT_TRUE(ScoredOnTheFullTestSet(s));
    EXPECT_TRUE(InTrainingSubset(s, near));
    EXPECT_FALSE(InTestSubset(s, near, 0.8));
    EXPECT_EQ(SubsetFromKey(SubsetKey(s)), s);
  }
  EXPECT_TRUE(InTestSubset(Subset::kFullSequences1To3, unknown, 0.8));
  EXPECT_FALSE(InTestSubset(Subset::kFullSequence1, unknown, 0.8));
  EXPECT_FALSE(ScoredOnTheFullTestSet(Subset::kSequence1));
  EXPECT_EQ(SubsetFromKey("full-seq1"), Subset::kFullSequence1);
  EXPECT_THROW(SubsetFromKey("seq5"), std::invalid_argument);
  // A far subset at another distance says so (docs/evaluation.md, The far subset's distance).
  EXPECT_FALSE(InTestSubset(Subset::kFar, far, 1.6));
  EXPECT_EQ(SubsetName(Subset::kFar, 1.2), "d>1.2m");
  EXPECT_EQ(SubsetName(Subset::kFar, 0.8), SubsetName(Subset::kFar));
  EXPECT_EQ(SubsetName(Subset::kSequence1, 1.2), "(1)");
}

TEST(Protocol, CountsGiveAccuracyBalancedAccuracyAndF1) {
  BinaryCounts c;
  for (int i = 0; i < 8; ++i) c.Add(1, 1);
  for (int i = 0; i < 2; ++i) c.Add(1, 0);
  for (int i = 0; i < 5; ++i) c.Add(0, 0);
  for (int i = 0; i < 5; ++i) c.Add(0, 1);
  EXPECT_DOUBLE_EQ(c.Accuracy(), 13.0 / 20.0);
  EXPECT_DOUBLE_EQ(c.BalancedAccuracy(), (0.8 + 0.5) / 2.0);
  EXPECT_DOUBLE_EQ(c.F1(), 16.0 / (16.0 + 5.0 + 2.0));
  EXPECT_TRUE(std::isnan(BinaryCounts{}.Accuracy()));
}

TEST(Protocol, PersonMajorityCountsEachPersonOnce) {
  const std::vector<EvalSample> samples = {
      {0, 0, 1, 0, 1}, {0, 0, 1, 1, 1}, {0, 0, 1, 2, 1}, {1, 1, 1, 0, 1}, {1, 1, 1, 1, 1}};
  const std::vector<int8_t> labels = {1, 1, 1, 0, 0};
  const std::vector<uint32_t> test = {0, 1, 2, 3, 4};
  // Person 0: two of three frames say yes; person 1: a tie settled by the summed score (< 0).
  const auto counts = PersonMajorityCounts(samples, test, labels, {0.5, 0.2, -0.1, 0.3, -0.4});
  EXPECT_EQ(counts.tp, 1);
  EXPECT_EQ(counts.tn, 1);
  EXPECT_EQ(counts.total(), 2);
}

TEST(Protocol, SummaryUsesNMinusOneAndSkipsNaN) {
  const MeanStd s = Summarise({0.5, 0.7, std::nan("")});
  EXPECT_EQ(s.n, 2);
  EXPECT_DOUBLE_EQ(s.mean, 0.6);
  EXPECT_NEAR(s.std, std::sqrt(0.02), 1e-15);
}

}  // namespace
}  // namespace tessera
