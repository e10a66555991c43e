#include "core/boost/boost.h"

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "core/boost/float_sort.h"
#include "core/boost/opencv_boost.h"
#include "core/boost/quantize.h"

namespace tessera {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// A row-major matrix with labels; rows [0, train) train, the rest test.
struct Problem {
  size_t rows = 0, cols = 0, train = 0;
  std::vector<float> values;
  std::vector<uint8_t> labels;
  float& at(size_t r, size_t c) { return values[r * cols + c]; }
  float at(size_t r, size_t c) const { return values[r * cols + c]; }
};

Problem Empty(size_t rows, size_t cols, size_t train, uint32_t seed) {
  Problem p;
  p.rows = rows, p.cols = cols, p.train = train;
  p.values.assign(rows * cols, 0.0f);
  p.labels.resize(rows);
  std::mt19937 rng(seed);
  for (uint8_t& y : p.labels) y = static_cast<uint8_t>(rng() & 1u);
  return p;
}

// Gaussian columns; the first `informative` are shifted by ±shift/2 with the label, a share of
// values is missing at random, and 5% of the labels flip. Half the rows train unless told.
Problem Noisy(size_t rows, size_t cols, size_t informative, float shift, double missing,
              uint32_t seed, size_t train = 0) {
  Problem p = Empty(rows, cols, train > 0 ? train : rows / 2, seed);
  std::mt19937 rng(seed + 1);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (size_t r = 0; r < rows; ++r) {
    const float sign = p.labels[r] ? 0.5f : -0.5f;
    for (size_t c = 0; c < cols; ++c) {
      float x = normal(rng);
      if (c < informative) x += sign * shift;
      p.at(r, c) = uniform(rng) < missing ? kNaN : x;
    }
  }
  for (uint8_t& y : p.labels) {
    if (uniform(rng) < 0.05) y = static_cast<uint8_t>(1 - y);
  }
  return p;
}

// The problem's matrix and a training set over its training rows (all columns by default).
struct Split {
  DenseFeatureRows matrix;
  TrainingSet train;

  explicit Split(const Problem& p, std::vector<uint32_t> columns = {})
      : matrix(p.values.data(), p.rows, p.cols) {
    train.matrix = &matrix;
    for (uint32_t r = 0; r < p.train; ++r) {
      train.rows.push_back(r);
      train.labels.push_back(p.labels[r]);
    }
    if (columns.empty()) {
      for (uint32_t c = 0; c < p.cols; ++c) columns.push_back(c);
    }
    train.columns = std::move(columns);
  }
  Split(const Split&) = delete;  // train points at matrix
  Split& operator=(const Split&) = delete;
};

double Score(const BoostModel& model, const Problem& p, size_t row) {
  return BoostScore(model, [&](uint32_t c) { return static_cast<double>(p.at(row, c)); });
}

double Accuracy(const BoostModel& model, const Problem& p, size_t begin, size_t end) {
  size_t correct = 0;
  for (size_t r = begin; r < end; ++r) correct += (Score(model, p, r) > 0) == (p.labels[r] == 1);
  return static_cast<double>(correct) / static_cast<double>(end - begin);
}

BoostOptions Options(BoostKind kind, int weak = 100) {
  BoostOptions o;
  o.kind = kind;
  o.weak_count = weak;
  o.threads = 1;
  return o;
}

void ExpectSameModel(const BoostModel& a, const BoostModel& b) {
  ASSERT_EQ(a.stumps.size(), b.stumps.size());
  for (size_t i = 0; i < a.stumps.size(); ++i) {
    const Stump &x = a.stumps[i], &y = b.stumps[i];
    EXPECT_EQ(x.column, y.column) << i;
    EXPECT_EQ(x.threshold, y.threshold) << i;
    EXPECT_EQ(x.left, y.left) << i;
    EXPECT_EQ(x.right, y.right) << i;
    EXPECT_EQ(x.missing, y.missing) << i;
    EXPECT_EQ(x.weight, y.weight) << i;
  }
}

class BothKinds : public ::testing::TestWithParam<BoostKind> {};
INSTANTIATE_TEST_SUITE_P(Boost, BothKinds,
                         ::testing::Values(BoostKind::kReal, BoostKind::kDiscrete),
                         [](const auto& param) { return std::string(BoostKindName(param.param)); });

// Column 7 alone decides the label; it is listed out of order to check the column mapping.
TEST_P(BothKinds, SeparableProblemIsLearntByBothBackends) {
  Problem p = Noisy(600, 12, 0, 0.0f, 0.1, 11);
  for (size_t r = 0; r < p.rows; ++r) p.at(r, 7) = p.labels[r] ? 2.0f + p.at(r, 7) * 0.1f : -1.0f;
  const Split s(p, {9, 7, 0, 3, 11});
  for (const BoostModel& m : {TrainBoost(s.train, Options(GetParam(), 10)),
                              TrainOpenCvBoost(s.train, Options(GetParam(), 10))}) {
    ASSERT_EQ(m.stumps.size(), 10u);
    EXPECT_EQ(m.stumps[0].column, 7u);
    EXPECT_GT(m.stumps[0].threshold, -1.0);
    EXPECT_LT(m.stumps[0].threshold, 1.0);
    EXPECT_EQ(Accuracy(m, p, 0, p.train), 1.0);
    EXPECT_EQ(Accuracy(m, p, p.train, p.rows), 1.0);
  }
}

// The label shows only in whether column 2 is missing; its values are pure noise.
TEST_P(BothKinds, InformativeMissingnessIsUsed) {
  Problem p = Noisy(2000, 20, 0, 0.0f, 0.0, 12);
  std::mt19937 rng(5);
  for (size_t r = 0; r < p.rows; ++r) {
    if ((rng() % 10 < 9) == (p.labels[r] == 1)) p.at(r, 2) = kNaN;
  }
  const Split s(p);
  const BoostModel own = TrainBoost(s.train, Options(GetParam(), 20));
  EXPECT_EQ(own.stumps[0].column, 2u);
  EXPECT_GT(own.stumps[0].missing * own.stumps[0].weight, 0.0);
  EXPECT_LT(own.stumps[0].left * own.stumps[0].weight, 0.0);
  EXPECT_GT(Accuracy(own, p, p.train, p.rows), 0.8);
  // OpenCV sees missing as the lowest value, so it can split it off as well.
  const BoostModel cv = TrainOpenCvBoost(s.train, Options(GetParam(), 20));
  EXPECT_EQ(cv.stumps[0].column, 2u);
  EXPECT_GT(Accuracy(cv, p, p.train, p.rows), 0.8);
}

// Labels flip between two adjacent floats: only a threshold that is exactly one of them (no
// float lies between) reproduces the training labels, in float and in double comparisons.
TEST_P(BothKinds, RawThresholdsReproduceTrainingPredictions) {
  Problem p = Empty(400, 2, 400, 3);
  const float a = 1.0f, b = std::nextafter(1.0f, 2.0f);
  for (size_t r = 0; r < p.rows; ++r) {
    p.at(r, 0) = p.labels[r] ? b + static_cast<float>(r % 3) : a - static_cast<float>(r % 5);
    p.at(r, 1) = static_cast<float>(r % 7);
  }
  const Split s(p);
  const BoostModel m = TrainBoost(s.train, Options(GetParam(), 1));
  ASSERT_EQ(m.stumps[0].column, 0u);
  const float t = static_cast<float>(m.stumps[0].threshold);
  EXPECT_EQ(static_cast<double>(t), m.stumps[0].threshold);  // a float: same in both precisions
  EXPECT_TRUE(a <= t && t < b);
  EXPECT_EQ(Accuracy(m, p, 0, p.rows), 1.0);
}

// Every stump's raw threshold puts each training row on the same side as its byte code does,
// with few bins (quantile cuts), heavy ties and missing values.
TEST(OwnBoost, RawThresholdsMatchTheQuantisedSplits) {
  Problem p = Noisy(1500, 30, 10, 1.5f, 0.2, 21);
  for (size_t r = 0; r < p.rows; ++r) {
    for (size_t c = 0; c < 10; c += 3) p.at(r, c) = std::round(p.at(r, c) * 2.0f);  // ties
  }
  const Split s(p);
  BoostOptions o = Options(BoostKind::kReal, 40);
  o.bins = 7;
  const BoostModel m = TrainBoost(s.train, o);
  std::vector<uint32_t> order(s.train.rows.size());
  for (uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  const auto q = boost_internal::Quantise(s.train, order, o.bins, 1);
  for (const Stump& st : m.stumps) {
    const uint8_t* codes = q.column(st.column);
    // The bin of the threshold: the codes at or below it are exactly those of values <= it.
    const auto edges =
        boost_internal::EdgesOfColumns(s.train, std::vector<uint32_t>{st.column}, o.bins)[0];
    ASSERT_LE(edges.size(), 6u);
    for (size_t r = 0; r < p.train; ++r) {
      const float x = p.at(r, st.column);
      if (std::isnan(x)) {
        EXPECT_EQ(codes[r], boost_internal::kMissingCode);
        continue;
      }
      const uint8_t bin_of_t = boost_internal::BinOf(edges, static_cast<float>(st.threshold));
      EXPECT_EQ(codes[r] <= bin_of_t, static_cast<double>(x) <= st.threshold);
      EXPECT_EQ(codes[r] <= bin_of_t, x <= static_cast<float>(st.threshold));
    }
  }
}

TEST(OwnBoost, EdgesAreQuantilesOfTheTrainingValues) {
  std::vector<float> values;
  boost_internal::ColumnScratch scratch;
  for (int i = 999; i >= 0; --i) values.push_back(static_cast<float>(i));
  values.push_back(kNaN);
  size_t distinct = 0;
  const std::vector<float> edges = boost_internal::ColumnEdges(values, 4, scratch, &distinct);
  EXPECT_EQ(distinct, 1000u);
  EXPECT_EQ(edges, (std::vector<float>{249.5f, 499.5f, 749.5f}));
  // Fewer distinct values than bins: one bin each. A single value: no edge.
  EXPECT_EQ(boost_internal::ColumnEdges(std::vector<float>{3, 1, 3, kNaN, 2}, 255, scratch),
            (std::vector<float>{1.5f, 2.5f}));
  EXPECT_TRUE(boost_internal::ColumnEdges(std::vector<float>{5, 5, kNaN}, 255, scratch).empty());
}

TEST(OwnBoost, RadixSortAgreesWithStdSort) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> uniform(-1e6f, 1e6f);
  boost_internal::SortScratch scratch;
  for (size_t n : {5u, 63u, 64u, 3000u}) {
    std::vector<float> values(n);
    for (float& x : values)
      x = (rng() % 4 == 0) ? static_cast<float>(rng() % 3) - 1.0f : uniform(rng);
    values[0] = -0.0f, values[n - 1] = std::numeric_limits<float>::infinity();
    std::vector<float> expected = values, sorted = values, tagged = values;
    std::sort(expected.begin(), expected.end());
    boost_internal::SortFloats(sorted, scratch);
    EXPECT_EQ(sorted, expected);
    std::vector<uint32_t> tags(n);
    for (uint32_t i = 0; i < n; ++i) tags[i] = i;
    boost_internal::SortFloatsTagged(tagged, tags, scratch);
    EXPECT_EQ(tagged, expected);
    for (size_t i = 0; i < n; ++i) {
      EXPECT_EQ(tagged[i], values[tags[i]]);
      if (i > 0 && tagged[i] == tagged[i - 1]) {
        EXPECT_LT(tags[i - 1], tags[i]);
      }
    }
  }
}

TEST_P(BothKinds, ModelIsTheSameForAnyThreadCount) {
  const Problem p = Noisy(1200, 150, 20, 1.0f, 0.15, 31);
  const Split s(p);
  BoostOptions o = Options(GetParam(), 30);
  o.weight_trim = 0.9;
  const BoostModel one = TrainBoost(s.train, o);
  o.threads = 2;
  ExpectSameModel(one, TrainBoost(s.train, o));
  o.threads = 3;
  ExpectSameModel(one, TrainBoost(s.train, o));
}

// Boost::predict returns the class unless asked for the sum explicitly (boost.cpp, predictTrees).
constexpr int kRawSum =
    static_cast<int>(cv::ml::StatModel::RAW_OUTPUT) | static_cast<int>(cv::ml::DTrees::PREDICT_SUM);

// OpenCV's own prediction of the raw sum agrees with our score of its converted stumps, on
// rows with and without missing values, and its class decision is the sign of that score.
TEST_P(BothKinds, ConvertedOpenCvStumpsPredictAsOpenCv) {
  const Problem p = Noisy(1000, 40, 8, 1.2f, 0.25, 41);
  const Split s(p);
  const BoostOptions o = Options(GetParam(), 25);
  const cv::Ptr<cv::ml::Boost> boost = boost_internal::TrainOpenCvModel(s.train, o);
  const BoostModel m = boost_internal::StumpsFromOpenCv(*boost, o.kind, s.train.columns);
  ASSERT_EQ(m.stumps.size(), 25u);
  size_t with_missing = 0;
  for (size_t r = p.train; r < p.rows; ++r) {
    cv::Mat row(1, static_cast<int>(p.cols), CV_32F);
    for (size_t c = 0; c < p.cols; ++c) row.at<float>(static_cast<int>(c)) = p.at(r, c);
    for (size_t c = 0; c < p.cols; ++c) with_missing += std::isnan(p.at(r, c)) ? 1u : 0u;
    boost_internal::EncodeForOpenCv(std::span<float>(row.ptr<float>(), p.cols));
    const float raw = boost->predict(row, cv::noArray(), kRawSum);
    const double ours = Score(m, p, r);
    EXPECT_NEAR(ours, static_cast<double>(raw), 1e-4 * (1.0 + std::abs(ours))) << r;
    if (std::abs(ours) > 1e-4) {
      EXPECT_EQ(boost->predict(row) == 1.0f, ours > 0) << r;
    }
  }
  EXPECT_GT(with_missing, 100u);
}

// Same synthetic problems, same options: the two backends generalise equally well. Without
// missing values: with them OpenCV cannot give missing its own output (it sees the lowest value),
// and ours is up to 2 points better on such problems (docs/learner.md).
TEST_P(BothKinds, OwnAndOpenCvReachTheSameTestAccuracy) {
  for (uint32_t seed : {51u, 53u, 54u}) {
    const Problem p = Noisy(1500 + 10000, 40, 6, 1.2f, 0.0, seed, 1500);
    const Split s(p);
    const BoostOptions o = Options(GetParam(), 100);
    const double own = Accuracy(TrainBoost(s.train, o), p, p.train, p.rows);
    const double cv = Accuracy(TrainOpenCvBoost(s.train, o), p, p.train, p.rows);
    EXPECT_NEAR(own, cv, 0.01) << "seed " << seed;
    EXPECT_GT(own, 0.8) << "seed " << seed;
  }
}

TEST(OwnBoost, ConstantColumnsAreNeverChosen) {
  Problem p = Noisy(400, 6, 6, 2.0f, 0.0, 61);
  for (size_t r = 0; r < p.rows; ++r) p.at(r, 0) = 4.0f, p.at(r, 5) = kNaN;
  const Split s(p);
  for (const Stump& st : TrainBoost(s.train, Options(BoostKind::kReal, 20)).stumps) {
    EXPECT_NE(st.column, 0u);
    EXPECT_NE(st.column, 5u);
  }
  const Split only_constant(p, {0, 5});
  EXPECT_THROW(TrainBoost(only_constant.train, Options(BoostKind::kReal, 5)),
               std::invalid_argument);
}

TEST(BoostOptions, InvalidOptionsThrow) {
  EXPECT_NO_THROW(BoostOptions{}.Check());
  auto bad = [](auto change) {
    BoostOptions o;
    change(o);
    return o;
  };
  for (const BoostOptions& o :
       {bad([](BoostOptions& o) { o.weak_count = 0; }),
        bad([](BoostOptions& o) { o.weight_trim = 0.0; }),
        bad([](BoostOptions& o) { o.weight_trim = 1.5; }),
        bad([](BoostOptions& o) { o.weight_trim = std::nan(""); }),
        bad([](BoostOptions& o) { o.bins = 1; }), bad([](BoostOptions& o) { o.bins = 256; }),
        bad([](BoostOptions& o) { o.threads = -1; }),
        bad([](BoostOptions& o) { o.kind = static_cast<BoostKind>(7); })}) {
    EXPECT_THROW(o.Check(), std::invalid_argument);
  }
}

TEST(TrainingSet, InvalidSetsThrowInBothBackends) {
  const Problem p = Noisy(50, 4, 2, 1.0f, 0.0, 71);
  const Split good(p);
  EXPECT_NO_THROW(good.train.Check());
  auto bad = [&](auto change) {
    TrainingSet t = good.train;
    change(t);
    return t;
  };
  const std::vector<TrainingSet> sets = {
      bad([](TrainingSet& t) { t.matrix = nullptr; }),
      bad([](TrainingSet& t) { t.rows.clear(), t.labels.clear(); }),
      bad([](TrainingSet& t) { t.columns.clear(); }),
      bad([](TrainingSet& t) { t.labels.pop_back(); }),
      bad([](TrainingSet& t) { t.labels[0] = 2; }),
      bad([](TrainingSet& t) { t.rows[0] = 50; }),
      bad([](TrainingSet& t) { t.columns[0] = 4; }),
      bad([](TrainingSet& t) { t.columns[1] = t.columns[0]; }),
      bad([](TrainingSet& t) { std::fill(t.labels.begin(), t.labels.end(), 1); }),
  };
  for (const TrainingSet& t : sets) {
    EXPECT_THROW(t.Check(), std::invalid_argument);
    EXPECT_THROW(TrainBoost(t, BoostOptions{}), std::invalid_argument);
    EXPECT_THROW(TrainOpenCvBoost(t, BoostOptions{}), std::invalid_argument);
  }
  BoostOptions zero_rounds;
  zero_rounds.weak_count = 0;
  EXPECT_THROW(TrainBoost(good.train, zero_rounds), std::invalid_argument);
  EXPECT_THROW(TrainOpenCvBoost(good.train, zero_rounds), std::invalid_argument);
}

TEST(BoostKind, Names) {
  EXPECT_STREQ(BoostKindName(BoostKind::kReal), "real");
  EXPECT_STREQ(BoostKindName(BoostKind::kDiscrete), "discrete");
}

}  // namespace
}  // namespace tessera
