// The detector's parts on hand-made data: histogram minima, run-length masks, Fourier
// coefficients, profile resampling, the model file, the SVM.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <opencv2/core.hpp>
#include <random>

#include "core/detection/depth_grid.h"
#include "core/detection/depth_slices.h"
#include "core/detection/detector_model.h"
#include "core/detection/fourier_features.h"
#include "core/detection/rbf_svm.h"
#include "core/detection/run_length.h"

namespace tessera::detection {
namespace {

TEST(SignificantMinima, CutsBetweenObjectsNotInsideOne) {
  // Two objects; the first has a dip inside it (noise) that is not a cut.
  const std::vector<int64_t> h = {0, 50, 40, 55, 60, 5, 0, 3, 80, 90, 20, 0};
  const std::vector<int> cuts = SignificantMinima(h, 0.6);
  ASSERT_EQ(cuts.size(), 1u);
  EXPECT_EQ(cuts[0], 6);  // the empty bin between the objects, not the dip at 2 (40 of 50)
  EXPECT_EQ(SignificantMinima(h, 0.9), (std::vector<int>{2, 6}));
}

TEST(SignificantMinima, APlateauIsOneCutAtItsMiddle) {
  const std::vector<int64_t> h = {10, 40, 0, 0, 0, 30, 10};
  const std::vector<int> cuts = SignificantMinima(h, 0.6);
  ASSERT_EQ(cuts.size(), 1u);
  EXPECT_EQ(cuts[0], 3);
}

// FillHoles as depth_grid.h states the rule, written plainly: the median by nth_element.
std::vector<std::pair<size_t, float>> PlainFill(const DepthGrid& g, int radius, double spread) {
  std::vector<std::pair<size_t, float>> out;
  auto measured = [&](int u, int v) { return g.range[g.Index(u, v)] > 0.0f; };
  for (int v = 0; v < g.height; ++v) {
    for (int u = 0; u < g.width; ++u) {
      if (measured(u, v)) continue;
      std::vector<float> around;
      bool left = false, right = false, above = false, below = false;
      for (int b = std::max(0, v - radius); b <= std::min(g.height - 1, v + radius); ++b) {
        for (int a = std::max(0, u - radius); a <= std::min(g.width - 1, u + radius); ++a) {
          if (!measured(a, b)) continue;
          around.push_back(g.range[g.Index(a, b)]);
          left |= a<u, right |= a> u, above |= b<v, below |= b> v;
        }
      }
      if (!(left && right && above && below)) continue;
      const auto middle = around.begin() + static_cast<std::ptrdiff_t>(around.size() / 2);
      std::nth_element(around.begin(), middle, around.end());
      const float median = *middle;
      const double m = static_cast<double>(median);
      const auto lo = static_cast<float>(m - spread), hi = static_cast<float>(m + spread);
      const auto near =
          std::count_if(around.begin(), around.end(), [&](float d) { return d >= lo && d <= hi; });
      if (2 * static_cast<size_t>(near) >= around.size()) out.emplace_back(g.Index(u, v), median);
    }
  }
  return out;
}

TEST(FillHoles, FillsWhatThePlainRuleFillsWithTheSameMedian) {
  std::mt19937 random(7);
  std::uniform_real_distribution<float> depth(1.0f, 1.3f);
  std::uniform_int_distribution<int> coarse(0, 3);  // repeated depths: ties in the windows
  for (const int radius : {1, 2, 3}) {
    for (const double missing : {0.1, 0.4, 0.7}) {
      DepthGrid g;
      g.width = 37;
      g.height = 23;
      g.range.resize(static_cast<size_t>(g.width * g.height));
      std::bernoulli_distribution hole(missing), tie(0.3);
      for (float& r : g.range) {
        r = tie(random) ? 1.0f + 0.1f * static_cast<float>(coarse(random)) : depth(random);
        if (hole(random)) r = std::numeric_limits<float>::quiet_NaN();
      }
      const std::vector<std::pair<size_t, float>> want = PlainFill(g, radius, 0.1);
      const std::vector<size_t> filled = FillHoles(g, radius, 0.1);
      ASSERT_EQ(filled.size(), want.size()) << "radius " << radius << ", missing " << missing;
      for (size_t k = 0; k < want.size(); ++k) {
        EXPECT_EQ(filled[k], want[k].first);
        EXPECT_EQ(g.range[want[k].first], want[k].second);
      }
      EXPECT_GT(filled.size(), 0u);
    }
  }
}

TEST(RunLength, RoundTripsRandomMasks) {
  cv::RNG rng(4);
  for (int trial = 0; trial < 20; ++trial) {
    cv::Mat mask(rng.uniform(1, 60), rng.uniform(1, 80), CV_8UC1);
    rng.fill(mask, cv::RNG::UNIFORM, 0, 2);
    mask *= 255;
    const cv::Mat back = DecodeRunLength(EncodeRunLength(mask));
    ASSERT_EQ(back.size(), mask.size());
    EXPECT_EQ(cv::countNonZero(back != mask), 0);
  }
  // Encoding only a box around the set pixels gives the same bytes as the whole image, also when
  // the box reaches beyond the image.
  cv::Mat sparse = cv::Mat::zeros(40, 50, CV_8UC1);
  sparse(cv::Rect(12, 7, 9, 20)).setTo(255);
  sparse.at<uint8_t>(8, 13) = 0;
  const cv::Rect box(10, 5, 20, 25);
  EXPECT_EQ(EncodeRunLength(sparse(box).clone(), sparse.size(), box.tl()), EncodeRunLength(sparse));
  cv::Mat wide = cv::Mat::zeros(40, 50, CV_8UC1);  // box (5, 0)-(55, 40) over an image 50 wide
  sparse(cv::Rect(5, 0, 45, 40)).copyTo(wide(cv::Rect(0, 0, 45, 40)));
  EXPECT_EQ(EncodeRunLength(wide, sparse.size(), cv::Point(5, 0)), EncodeRunLength(sparse));
  EXPECT_EQ(cv::countNonZero(DecodeRunLength(EncodeRunLength(sparse(box).clone(), sparse.size(),
                                                             box.tl())) != sparse),
            0);
  const cv::Mat empty = cv::Mat::zeros(480, 640, CV_8UC1);
  EXPECT_EQ(EncodeRunLength(empty).size(), 4u);  // just the size
}

TEST(RunLength, RefusesDamagedEncodings) {
  cv::Mat mask = cv::Mat::zeros(4, 4, CV_8UC1);
  mask.at<uint8_t>(2, 2) = 255;
  std::vector<uint8_t> bytes = EncodeRunLength(mask);
  std::vector<uint8_t> truncated(bytes.begin(), bytes.begin() + 1);
  EXPECT_THROW(DecodeRunLength(truncated), std::invalid_argument);
  bytes.push_back(100);  // a run beyond the 16 pixels
  EXPECT_THROW(DecodeRunLength(bytes), std::invalid_argument);
  EXPECT_THROW(DecodeRunLength({0, 5}), std::invalid_argument);  // width 0
}

TEST(FourierCoefficients, DropTheConstantAndKeepTheShape) {
  std::vector<double> constant(50, 2.0), cosine(50), shifted(50);
  for (int n = 0; n < 50; ++n) {
    cosine[static_cast<size_t>(n)] = 3.0 + std::cos(2.0 * std::numbers::pi * 2 * n / 50.0);
    shifted[static_cast<size_t>(n)] = cosine[static_cast<size_t>(n)] + 10.0;
  }
  for (double c : FourierCoefficients(constant, 6, CoefficientForm::kComplex))
    EXPECT_NEAR(c, 0.0, 1e-12);
  const auto m = FourierCoefficients(cosine, 6, CoefficientForm::kMagnitude);
  ASSERT_EQ(m.size(), 6u);
  EXPECT_NEAR(m[1], 0.5, 1e-12);  // X_2 = 1/2 of the cosine's amplitude
  EXPECT_NEAR(m[0], 0.0, 1e-12);
  // The distance (a constant added) changes nothing.
  EXPECT_EQ(FourierCoefficients(cosine, 6, CoefficientForm::kComplex).size(), 12u);
  const auto a = FourierCoefficients(cosine, 6, CoefficientForm::kComplex);
  const auto b = FourierCoefficients(shifted, 6, CoefficientForm::kComplex);
  for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-9);
}

TEST(ResampleProfile, InterpolatesByDepthAndHoldsTheEnds) {
  // Rows at d = 0, -0.25 (value 1, 3); -0.5 beyond the last row holds 3.
  const std::vector<double> f = ResampleProfile({{-0.25, 3.0}, {0.0, 1.0}}, 0.5, 5);
  ASSERT_EQ(f.size(), 5u);
  EXPECT_DOUBLE_EQ(f[0], 1.0);
  EXPECT_DOUBLE_EQ(f[1], 2.0);
  EXPECT_DOUBLE_EQ(f[2], 3.0);
  EXPECT_DOUBLE_EQ(f[4], 3.0);
}

TEST(FeatureVector, HasTheDimensionOfItsConfiguration) {
  CandidateProfiles p{std::vector<double>(50, 1.0), std::vector<double>(50, 2.0)};
  for (const FeatureKind kind : {FeatureKind::kFrontal, FeatureKind::kWidth, FeatureKind::kBoth}) {
    for (const CoefficientForm form : {CoefficientForm::kComplex, CoefficientForm::kMagnitude}) {
      FeatureOptions o;
      o.kind = kind;
      o.form = form;
      EXPECT_EQ(static_cast<int>(FeatureVector(p, o).size()), FeatureDimension(o));
    }
  }
}

// Two Gaussian blobs in 3 dimensions, with the samples' recordings as groups.
void Blobs(std::vector<float>& x, std::vector<int>& y, std::vector<int64_t>& g) {
  cv::RNG rng(7);
  for (int i = 0; i < 400; ++i) {
    const int label = i % 2;
    for (int d = 0; d < 3; ++d)
      x.push_back(static_cast<float>(rng.gaussian(1.0) + (label ? 2.5 : -2.5) * (d == 0)));
    y.push_back(label);
    g.push_back(i % 5);
  }
}

TEST(RbfSvm, SeparatesTwoBlobsTheSameWayWithOneOrTwoThreads) {
  std::vector<float> x;
  std::vector<int> y;
  std::vector<int64_t> g;
  Blobs(x, y, g);
  SvmTrainingOptions o;
  o.c_values = {1.0, 10.0};
  o.gamma_factors = {0.5, 2.0};
  const SvmTrainingResult one = TrainRbfSvm(x, 3, y, g, o);
  o.threads = 2;
  const SvmTrainingResult two = TrainRbfSvm(x, 3, y, g, o);
  EXPECT_EQ(one.c, two.c);
  EXPECT_EQ(one.svm.alpha, two.svm.alpha);
  int right = 0;
  for (size_t i = 0; i < y.size(); ++i) right += (one.svm.Score(&x[3 * i]) > 0.0) == (y[i] == 1);
  EXPECT_GT(right, 390);  // the blobs are 5 standard deviations apart
  EXPECT_EQ(one.grid.size(), 4u);
  for (const SvmGridPoint& p : one.grid) EXPECT_GT(p.f1, 0.9);
}

TEST(RbfSvm, RefusesASingleClass) {
  std::vector<float> x(30, 1.0f);
  EXPECT_THROW(TrainRbfSvm(x, 3, std::vector<int>(10, 1), std::vector<int64_t>(10, 0), {}),
               std::invalid_argument);
}

DetectorModel SmallModel() {
  DetectorModel m;
  m.options.features.kind = FeatureKind::kWidth;
  m.svm.dimension = FeatureDimension(m.options.features);
  m.svm.mean.assign(12, 0.5f);
  m.svm.scale.assign(12, 2.0f);
  m.svm.gamma = 0.1;
  m.svm.rho = -0.25;
  m.svm.support.assign(24, 0.125f);
  m.svm.alpha = {1.5, -0.5};
  return m;
}

TEST(DetectorModelJson, RoundTripsEveryOption) {
  DetectorModel m = SmallModel();
  m.options.candidates.valley_ratio = 0.55;
  m.options.hands.beta = 0.7;
  m.options.find_hands = false;
  const DetectorModel back = DetectorModelFromJson(DetectorModelToJson(m));
  EXPECT_EQ(DetectorModelToJson(back), DetectorModelToJson(m));
  EXPECT_EQ(back.options.features.kind, FeatureKind::kWidth);
  EXPECT_DOUBLE_EQ(back.options.candidates.valley_ratio, 0.55);
  EXPECT_FALSE(back.options.find_hands);
  const std::vector<float> x(12, 0.3f);
  EXPECT_DOUBLE_EQ(back.svm.Score(x.data()), m.svm.Score(x.data()));
}

TEST(DetectorModelJson, AnOlderFileGivesTheSecondHandTheFirstOnesThreshold) {
  DetectorModel m = SmallModel();
  m.options.hands.min_confidence = 0.5;
  nlohmann::json j = nlohmann::json::parse(DetectorModelToJson(m));
  ASSERT_TRUE(j["options"]["hands"].contains("second_min_confidence"));
  j["options"]["hands"].erase("second_min_confidence");
  EXPECT_DOUBLE_EQ(DetectorModelFromJson(j.dump()).options.hands.second_min_confidence, 0.5);
}

TEST(DetectorModelJson, RefusesWhatIsWrongNamingIt) {
  const std::string good = DetectorModelToJson(SmallModel());
  auto fails = [](const std::string& text, const std::string& part) {
    try {
      DetectorModelFromJson(text);
      ADD_FAILURE() << "accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  fails("{", "not JSON");
  fails(R"({"format": "tessera-attribute-model"})", "format");
  std::string s = good;
  s.replace(s.find("\"format_version\": 1"), 19, "\"format_version\": 2");
  fails(s, "not supported");
  s = good;
  s.replace(s.find("\"valley_ratio\": 0.6"), 19, "\"valley_ratio\": 7.0");
  fails(s, "options.candidates.valley_ratio");
  s = good;
  s.replace(s.find("\"kind\": \"width\""), 15, "\"kind\": \"both\"");
  fails(s, "svm.dimension");  // both needs 24 numbers
}

}  // namespace
}  // namespace tessera::detection
