#include "core/labels/agreement.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "core/labels/label_rule.h"

namespace tessera {
namespace {

// Fleiss (1971) as worked in the literature: 10 subjects, 14 raters, 5 categories; kappa = 0.210.
TEST(FleissKappa, PublishedTenSubjectsFourteenRaters) {
  const std::vector<std::vector<int>> counts = {
      {0, 0, 0, 0, 14}, {0, 2, 6, 4, 2}, {0, 0, 3, 5, 6}, {0, 3, 9, 2, 0}, {2, 2, 8, 1, 1},
      {7, 7, 0, 0, 0},  {3, 2, 6, 3, 0}, {2, 5, 3, 2, 2}, {6, 5, 2, 1, 0}, {0, 2, 2, 3, 7}};
  const auto kappa = FleissKappa(counts);
  ASSERT_TRUE(kappa);
  EXPECT_NEAR(*kappa, 0.210, 1e-3);
}

TEST(FleissKappa, PerfectAgreementIsOneAndUnequalRatersAreRefused) {
  EXPECT_NEAR(*FleissKappa({{3, 0}, {0, 3}, {3, 0}}), 1.0, 1e-12);
  EXPECT_FALSE(FleissKappa({{3, 0}, {3, 0}}));  // one category only: chance agreement is 1
  EXPECT_THROW(FleissKappa({{3, 0}, {1, 1}}), std::invalid_argument);
}

// Krippendorff (2011), "Computing Krippendorff's Alpha-Reliability": 4 observers, 12 units,
// nominal values 1-5 with missing ratings; alpha = 0.743.
TEST(KrippendorffAlpha, PublishedNominalExampleWithMissingValues) {
  constexpr int x = kMissing;
  const std::vector<std::vector<int>> observers = {
      {1, 2, 3, 3, 2, 1, 4, 1, 2, x, x, x},
      {1, 2, 3, 3, 2, 2, 4, 1, 2, 5, x, 3},
      {x, 3, 3, 3, 2, 3, 4, 2, 2, 5, 1, x},
      {1, 2, 3, 3, 2, 4, 4, 1, 2, 5, 1, x},
  };
  std::vector<std::vector<int>> units(12, std::vector<int>(4));
  for (size_t c = 0; c < 4; ++c) {
    for (size_t u = 0; u < 12; ++u) units[u][c] = observers[c][u];
  }
  const auto alpha = KrippendorffAlphaNominal(units);
  ASSERT_TRUE(alpha);
  EXPECT_NEAR(*alpha, 0.743, 1e-3);
}

TEST(KrippendorffAlpha, UnpairableOrUniformDataIsUndefined) {
  EXPECT_FALSE(KrippendorffAlphaNominal({{1, kMissing}, {kMissing, 0}}));
  EXPECT_FALSE(KrippendorffAlphaNominal({{1, 1}, {1, 1}}));
  EXPECT_NEAR(*KrippendorffAlphaNominal({{1, 1}, {0, 0}, {1, 1}}), 1.0, 1e-12);
}

// Cohen's kappa, the common textbook table of 50 proposals: both yes 20, A yes B no 5, A no B
// yes 10, both no 15: p_o = 0.7, p_e = 0.5, kappa = 0.4.
TEST(CohenKappa, PublishedFiftyProposals) {
  std::vector<int> a, b;
  const auto add = [&](int va, int vb, int n) {
    for (int i = 0; i < n; ++i) {
      a.push_back(va);
      b.push_back(vb);
    }
  };
  add(1, 1, 20);
  add(1, 0, 5);
  add(0, 1, 10);
  add(0, 0, 15);
  const auto kappa = CohenKappa(a, b);
  ASSERT_TRUE(kappa);
  EXPECT_NEAR(*kappa, 0.4, 1e-3);
  EXPECT_NEAR(*CohenKappa(b, a), 0.4, 1e-12);
  // Pairs with a missing side do not count.
  a.push_back(1);
  b.push_back(kMissing);
  EXPECT_NEAR(*CohenKappa(a, b), 0.4, 1e-12);
  EXPECT_THROW(CohenKappa({1}, {1, 0}), std::invalid_argument);
}

TEST(MajorityLabel, DesignRuleWithTieAndTooFewCodedApart) {
  EXPECT_EQ(MajorityLabel(2, 1), kLabelYes);
  EXPECT_EQ(MajorityLabel(0, 3), kLabelNo);
  EXPECT_EQ(MajorityLabel(1, 1), kLabelTie);
  EXPECT_EQ(MajorityLabel(1, 0), kLabelTooFewVotes);  // e.g. yes, unsure, unsure
  EXPECT_EQ(MajorityLabel(2, 0, 3), kLabelTooFewVotes);
}

}  // namespace
}  // namespace tessera
