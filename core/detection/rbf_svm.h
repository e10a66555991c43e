#pragma once

#include <cstdint>
#include <stop_token>
#include <vector>

namespace tessera::detection {

// A trained two-class RBF SVM as plain numbers, so that the model file is JSON and scoring needs
// no OpenCV object: score(x) = sum_k alpha_k exp(-gamma |z - sv_k|^2) - rho with z the
// standardised input (x - mean) * scale. Score > 0 means person. Training is cv::ml::SVM's
// (TrainRbfSvm); the signs are turned so that a positive score is the positive class.
struct RbfSvm {
  int dimension = 0;
  std::vector<float> mean, scale;  // per input dimension
  double gamma = 1.0;
  double rho = 0.0;
  std::vector<float> support;  // support vectors, row-major, standardised
  std::vector<double> alpha;   // one per support vector

  size_t SupportVectors() const { return alpha.size(); }
  double Score(const float* x) const;
};

// One point of the cross-validation grid over C and gamma.
struct SvmGridPoint {
  double c = 0.0, gamma = 0.0;
  double f1 = 0.0, precision = 0.0, recall = 0.0;  // pooled over the folds
};

struct SvmTrainingOptions {
  std::vector<double> c_values = {0.5, 2.0, 8.0, 32.0, 128.0};
  // Multiples of 1 / dimension (the inputs are standardised).
  std::vector<double> gamma_factors = {0.125, 0.5, 2.0, 8.0};
  int folds = 3;
  // Cross-validation runs on at most this many samples (a stratified subset), the final model on
  // at most max_training_samples (likewise); both are drawn with `seed`.
  int max_cv_samples = 4000;
  int max_training_samples = 12000;
  uint64_t seed = 1;
  int threads = 1;
};

struct SvmTrainingResult {
  RbfSvm svm;
  double c = 0.0, gamma = 0.0;
  std::vector<SvmGridPoint> grid;
  int64_t positives = 0, negatives = 0;  // in the final training set
};

// Trains on samples x (rows of `dimension` floats) with labels y (1 person, 0 not). C and gamma
// are chosen by `folds`-fold cross-validation with whole groups (recordings) in one fold, so no
// recording's frames are on both sides; the best pooled F1 of the positive class wins (ties: the
// smaller C, then the smaller gamma). Classes are weighted inversely to their frequency.
// Deterministic for any thread count. Throws std::invalid_argument without both classes.
SvmTrainingResult TrainRbfSvm(const std::vector<float>& x, int dimension, const std::vector<int>& y,
                              const std::vector<int64_t>& group, const SvmTrainingOptions& options,
                              const std::stop_token& stop = {});

}  // namespace tessera::detection
