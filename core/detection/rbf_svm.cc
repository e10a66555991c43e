#include "core/detection/rbf_svm.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <opencv2/ml.hpp>
#include <stdexcept>

#include "core/util/progress.h"
#include "core/util/random.h"
#include "core/util/worker_pool.h"

namespace tessera::detection {
namespace {

struct Standardiser {
  std::vector<float> mean, scale;
};

Standardiser FitStandardiser(const std::vector<float>& x, int dim,
                             const std::vector<size_t>& rows) {
  Standardiser s;
  s.mean.assign(static_cast<size_t>(dim), 0.0f);
  s.scale.assign(static_cast<size_t>(dim), 1.0f);
  const auto d = static_cast<size_t>(dim);
  for (size_t j = 0; j < d; ++j) {
    double sum = 0.0, sum2 = 0.0;
    for (size_t r : rows) sum += static_cast<double>(x[r * d + j]);
    const double m = sum / static_cast<double>(rows.size());
    for (size_t r : rows) {
      sum2 += (static_cast<double>(x[r * d + j]) - m) * (static_cast<double>(x[r * d + j]) - m);
    }
    const double sd =
        rows.size() > 1 ? std::sqrt(sum2 / static_cast<double>(rows.size() - 1)) : 0.0;
    s.mean[j] = static_cast<float>(m);
    s.scale[j] = sd > 1e-12 ? static_cast<float>(1.0 / sd) : 1.0f;
  }
  return s;
}

cv::Mat Standardised(const std::vector<float>& x, int dim, const std::vector<size_t>& rows,
                     const Standardiser& s) {
  cv::Mat m(static_cast<int>(rows.size()), dim, CV_32F);
  for (size_t i = 0; i < rows.size(); ++i) {
    float* out = m.ptr<float>(static_cast<int>(i));
    for (int j = 0; j < dim; ++j) {
      const size_t k = static_cast<size_t>(j);
      out[j] = (x[rows[i] * static_cast<size_t>(dim) + k] - s.mean[k]) * s.scale[k];
    }
  }
  return m;
}

cv::Ptr<cv::ml::SVM> Fit(const cv::Mat& samples, const std::vector<int>& labels, double c,
                         double gamma) {
  int positives = 0;
  for (int l : labels) positives += l;
  const int negatives = static_cast<int>(labels.size()) - positives;
  cv::Ptr<cv::ml::SVM> svm = cv::ml::SVM::create();
  svm->setType(cv::ml::SVM::C_SVC);
  svm->setKernel(cv::ml::SVM::RBF);
  svm->setC(c);
  svm->setGamma(gamma);
  svm->setTermCriteria(
      cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, 100000, 1e-4));
  // Class weights for labels 0 and 1 (OpenCV sorts the labels), inversely to their frequency.
  cv::Mat weights(2, 1, CV_64F);
  const double n = static_cast<double>(labels.size());
  weights.at<double>(0) = n / (2.0 * std::max(negatives, 1));
  weights.at<double>(1) = n / (2.0 * std::max(positives, 1));
  svm->setClassWeights(weights);
  cv::Mat responses(static_cast<int>(labels.size()), 1, CV_32S);
  for (size_t i = 0; i < labels.size(); ++i) responses.at<int>(static_cast<int>(i)) = labels[i];
  svm->train(cv::ml::TrainData::create(samples, cv::ml::ROW_SAMPLE, responses));
  return svm;
}

RbfSvm ToRbfSvm(const cv::ml::SVM& svm, const Standardiser& s, int dim) {
  RbfSvm out;
  out.dimension = dim;
  out.mean = s.mean;
  out.scale = s.scale;
  out.gamma = svm.getGamma();
  cv::Mat alpha, index;
  const double rho = svm.getDecisionFunction(0, alpha, index);
  const cv::Mat sv = svm.getSupportVectors();
  // OpenCV's decision value sum_k alpha_k K - rho votes for the first (lower) label, 0, when
  // positive: both signs are turned so that a positive score means label 1.
  out.rho = -rho;
  for (int k = 0; k < alpha.cols * alpha.rows; ++k) {
    const int row = index.at<int>(k);
    out.alpha.push_back(-alpha.at<double>(k));
    const float* v = sv.ptr<float>(row);
    out.support.insert(out.support.end(), v, v + dim);
  }
  return out;
}

// A stratified subset of at most `limit` rows: the same share of each class, drawn with `seed`.
std::vector<size_t> Subset(const std::vector<int>& y, size_t limit, uint64_t seed) {
  std::vector<size_t> rows(y.size());
  std::iota(rows.begin(), rows.end(), size_t{0});
  if (rows.size() <= limit) return rows;
  Rng rng(seed);
  for (size_t i = rows.size() - 1; i > 0; --i)
    std::swap(rows[i], rows[static_cast<size_t>(rng.Index(static_cast<int>(i + 1)))]);
  const double share = static_cast<double>(limit) / static_cast<double>(rows.size());
  std::vector<size_t> out;
  std::array<size_t, 2> taken{0, 0}, wanted{0, 0};
  for (int label : y) ++wanted[label != 0];
  for (size_t& w : wanted) w = static_cast<size_t>(std::ceil(share * static_cast<double>(w)));
  for (size_t r : rows) {
    const size_t cls = y[r] != 0;
    if (taken[cls] < wanted[cls]) {
      out.push_back(r);
      ++taken[cls];
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Folds by group: groups shuffled with `seed` and dealt round-robin; samples when there are
// fewer groups than folds.
std::vector<int> FoldOf(const std::vector<size_t>& rows, const std::vector<int64_t>& group,
                        int folds, uint64_t seed) {
  std::map<int64_t, int> groups;
  for (size_t r : rows) groups.emplace(group[r], 0);
  std::vector<int> fold(rows.size());
  Rng rng(seed ^ 0x5eedf01dULL);
  if (static_cast<int>(groups.size()) >= folds) {
    std::vector<int64_t> ids;
    for (const auto& [id, _] : groups) ids.push_back(id);
    for (size_t i = ids.size() - 1; i > 0; --i)
      std::swap(ids[i], ids[static_cast<size_t>(rng.Index(static_cast<int>(i + 1)))]);
    for (size_t i = 0; i < ids.size(); ++i) groups[ids[i]] = static_cast<int>(i) % folds;
    for (size_t i = 0; i < rows.size(); ++i) fold[i] = groups[group[rows[i]]];
  } else {
    for (size_t i = 0; i < rows.size(); ++i) fold[i] = static_cast<int>(i) % folds;
  }
  return fold;
}

SvmGridPoint CrossValidate(const std::vector<float>& x, int dim, const std::vector<int>& y,
                           const std::vector<size_t>& rows, const std::vector<int>& fold, int folds,
                           double c, double gamma) {
  int64_t tp = 0, fp = 0, fn = 0;
  for (int f = 0; f < folds; ++f) {
    std::vector<size_t> train, test;
    for (size_t i = 0; i < rows.size(); ++i) (fold[i] == f ? test : train).push_back(rows[i]);
    std::vector<int> train_y;
    for (size_t r : train) train_y.push_back(y[r]);
    const int pos = std::accumulate(train_y.begin(), train_y.end(), 0);
    if (test.empty() || pos == 0 || pos == static_cast<int>(train_y.size())) continue;
    const Standardiser s = FitStandardiser(x, dim, train);
    const RbfSvm svm = ToRbfSvm(*Fit(Standardised(x, dim, train, s), train_y, c, gamma), s, dim);
    for (size_t r : test) {
      const bool predicted = svm.Score(&x[r * static_cast<size_t>(dim)]) > 0.0;
      tp += predicted && y[r] != 0;
      fp += predicted && y[r] == 0;
      fn += !predicted && y[r] != 0;
    }
  }
  SvmGridPoint p;
  p.c = c;
  p.gamma = gamma;
  p.precision = tp + fp > 0 ? static_cast<double>(tp) / static_cast<double>(tp + fp) : 0.0;
  p.recall = tp + fn > 0 ? static_cast<double>(tp) / static_cast<double>(tp + fn) : 0.0;
  p.f1 = tp > 0 ? 2.0 * p.precision * p.recall / (p.precision + p.recall) : 0.0;
  return p;
}

}  // namespace

double RbfSvm::Score(const float* x) const {
  thread_local std::vector<float> z;
  z.resize(static_cast<size_t>(dimension));
  for (size_t j = 0; j < z.size(); ++j) z[j] = (x[j] - mean[j]) * scale[j];
  double sum = -rho;
  const float* sv = support.data();
  for (size_t k = 0; k < alpha.size(); ++k, sv += dimension) {
    float d2 = 0.0f;
    for (size_t j = 0; j < z.size(); ++j) {
      const float d = z[j] - sv[j];
      d2 += d * d;
    }
    sum += alpha[k] * std::exp(-gamma * static_cast<double>(d2));
  }
  return sum;
}

SvmTrainingResult TrainRbfSvm(const std::vector<float>& x, int dimension, const std::vector<int>& y,
                              const std::vector<int64_t>& group, const SvmTrainingOptions& options,
                              const std::stop_token& stop) {
  const size_t n = y.size();
  if (dimension <= 0 || x.size() != n * static_cast<size_t>(dimension) || group.size() != n)
    throw std::invalid_argument("TrainRbfSvm: sizes do not agree");
  const int64_t positives = std::count_if(y.begin(), y.end(), [](int l) { return l != 0; });
  if (positives == 0 || positives == static_cast<int64_t>(n))
    throw std::invalid_argument("TrainRbfSvm: the training set needs persons and non-persons");
  const std::vector<size_t> cv_rows =
      Subset(y, static_cast<size_t>(options.max_cv_samples), options.seed);
  const std::vector<int> fold = FoldOf(cv_rows, group, options.folds, options.seed);
  SvmTrainingResult result;
  for (double c : options.c_values)
    for (double g : options.gamma_factors) result.grid.push_back({c, g / dimension});
  ParallelFor(result.grid.size(), {options.threads, stop}, [&](size_t i, int, std::stop_token) {
    SvmGridPoint& p = result.grid[i];
    p = CrossValidate(x, dimension, y, cv_rows, fold, options.folds, p.c, p.gamma);
  });
  const SvmGridPoint* best = &result.grid.front();
  for (const SvmGridPoint& p : result.grid)
    if (p.f1 > best->f1) best = &p;  // grid order: smaller C, then smaller gamma, wins ties
  result.c = best->c;
  result.gamma = best->gamma;
  ThrowIfStopped(stop);
  const std::vector<size_t> rows =
      Subset(y, static_cast<size_t>(options.max_training_samples), options.seed + 1);
  std::vector<int> labels;
  for (size_t r : rows) labels.push_back(y[r] != 0);
  result.positives = std::accumulate(labels.begin(), labels.end(), int64_t{0});
  result.negatives = static_cast<int64_t>(labels.size()) - result.positives;
  const Standardiser s = FitStandardiser(x, dimension, rows);
  result.svm = ToRbfSvm(*Fit(Standardised(x, dimension, rows, s), labels, result.c, result.gamma),
                        s, dimension);
  return result;
}

}  // namespace tessera::detection
