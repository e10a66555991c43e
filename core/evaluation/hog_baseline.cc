#include "core/evaluation/hog_baseline.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <opencv2/ml.hpp>
#include <opencv2/objdetect.hpp>
#include <stdexcept>

#include "core/evaluation/protocol.h"
#include "core/util/random.h"

namespace tessera {
namespace {

const cv::HOGDescriptor& Descriptor() {
  static const cv::HOGDescriptor hog(cv::Size(kHogWindowWidth, kHogWindowHeight), cv::Size(16, 16),
                                     cv::Size(8, 8), cv::Size(8, 8), 9);
  return hog;
}

void CheckCrop(const cv::Mat& image, int type, const char* what) {
  if (image.type() != type || image.cols != kHogWindowWidth || image.rows != kHogWindowHeight) {
    throw std::invalid_argument(std::string("HOG: the ") + what + " crop must be 64 x 128");
  }
}

cv::Ptr<cv::ml::SVM> FitLinearSvm(const cv::Mat& features, const cv::Mat& labels, double c) {
  cv::Ptr<cv::ml::SVM> svm = cv::ml::SVM::create();
  svm->setType(cv::ml::SVM::C_SVC);
  svm->setKernel(cv::ml::SVM::LINEAR);
  svm->setC(c);
  svm->setTermCriteria(
      cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, 10000, 1e-4));
  svm->train(features, cv::ml::ROW_SAMPLE, labels);
  return svm;
}

// OpenCV's raw two-class output has the sign of whichever class it saw first; the training rows
// tell which one is "yes".
double YesSign(const cv::ml::SVM& svm, const cv::Mat& features) {
  for (int r = 0; r < features.rows; ++r) {
    const float raw = svm.predict(features.row(r), cv::noArray(), cv::ml::StatModel::RAW_OUTPUT);
    const float label = svm.predict(features.row(r));
    if (raw != 0.0f) return (label > 0.5f) == (raw > 0.0f) ? 1.0 : -1.0;
  }
  return 1.0;
}

cv::Mat Rows(const cv::Mat& m, const std::vector<int>& rows) {
  cv::Mat out(static_cast<int>(rows.size()), m.cols, m.type());
  for (size_t k = 0; k < rows.size(); ++k) m.row(rows[k]).copyTo(out.row(static_cast<int>(k)));
  return out;
}

// Balanced accuracy of C on folds of whole subjects.
double CrossValidate(const cv::Mat& features, const std::vector<int>& labels,
                     const std::vector<int>& fold_of_row, int folds, double c) {
  BinaryCounts counts;
  for (int f = 0; f < folds; ++f) {
    std::vector<int> train, test;
    for (size_t r = 0; r < labels.size(); ++r) {
      (fold_of_row[r] == f ? test : train).push_back(static_cast<int>(r));
    }
    std::vector<int> train_labels;
    for (int r : train) train_labels.push_back(labels[static_cast<size_t>(r)]);
    const bool both = std::count(train_labels.begin(), train_labels.end(), 1) > 0 &&
                      std::count(train_labels.begin(), train_labels.end(), 0) > 0;
    if (test.empty() || !both) continue;
    const cv::Mat train_features = Rows(features, train);
    const auto svm = FitLinearSvm(train_features, cv::Mat(train_labels, true), c);
    const double sign = YesSign(*svm, train_features);
    for (int r : test) {
      const auto raw = static_cast<double>(
          svm->predict(features.row(r), cv::noArray(), cv::ml::StatModel::RAW_OUTPUT));
      counts.Add(labels[static_cast<size_t>(r)], sign * raw > 0.0 ? 1 : 0);
    }
  }
  return counts.BalancedAccuracy();
}

}  // namespace

struct HogSvm::Model {
  cv::Ptr<cv::ml::SVM> svm;
  double sign = 1.0;
};

cv::Mat DepthCropTo8Bit(const cv::Mat& depth_mm) {
  CV_Assert(depth_mm.type() == CV_16UC1);
  std::vector<uint16_t> valid;
  for (int r = 0; r < depth_mm.rows; ++r) {
    for (int c = 0; c < depth_mm.cols; ++c) {
      if (depth_mm.at<uint16_t>(r, c) > 0) valid.push_back(depth_mm.at<uint16_t>(r, c));
    }
  }
  cv::Mat out(depth_mm.size(), CV_8UC1, cv::Scalar(0));
  if (valid.empty()) return out;
  std::nth_element(valid.begin(), valid.begin() + static_cast<long>(valid.size() / 2), valid.end());
  const double median = valid[valid.size() / 2];  // mm
  for (int r = 0; r < depth_mm.rows; ++r) {
    for (int c = 0; c < depth_mm.cols; ++c) {
      const uint16_t d = depth_mm.at<uint16_t>(r, c);
      if (d == 0) continue;
      const double v = 127.5 + (median - d) * (127.5 / 1000.0);
      out.at<uint8_t>(r, c) = cv::saturate_cast<uint8_t>(v);
    }
  }
  return out;
}

int HogDescriptorLength() { return static_cast<int>(Descriptor().getDescriptorSize()); }

std::vector<float> HogFeatures(const cv::Mat& rgb, const cv::Mat& depth_mm) {
  CheckCrop(rgb, CV_8UC3, "RGB");
  CheckCrop(depth_mm, CV_16UC1, "depth");
  std::vector<float> rgb_descriptor, depth_descriptor;
  Descriptor().compute(rgb, rgb_descriptor);
  Descriptor().compute(DepthCropTo8Bit(depth_mm), depth_descriptor);
  rgb_descriptor.insert(rgb_descriptor.end(), depth_descriptor.begin(), depth_descriptor.end());
  return rgb_descriptor;
}

HogSvm HogSvm::Train(const cv::Mat& features, const std::vector<int>& labels,
                     const std::vector<int>& groups, const HogSvmOptions& options) {
  if (features.type() != CV_32F || static_cast<size_t>(features.rows) != labels.size() ||
      groups.size() != labels.size() || options.c_values.empty() || options.folds < 2) {
    throw std::invalid_argument("HOG SVM: features, labels and groups do not match");
  }
  if (std::count(labels.begin(), labels.end(), 1) == 0 ||
      std::count(labels.begin(), labels.end(), 0) == 0) {
    throw std::invalid_argument("HOG SVM: the training side needs both classes");
  }
  // Folds of whole subjects, assigned by the seed.
  std::vector<int> subjects(groups);
  std::sort(subjects.begin(), subjects.end());
  subjects.erase(std::unique(subjects.begin(), subjects.end()), subjects.end());
  Rng rng(options.seed);
  for (size_t i = subjects.size(); i > 1; --i) {
    std::swap(subjects[i - 1], subjects[static_cast<size_t>(rng.Index(static_cast<int>(i)))]);
  }
  std::vector<int> fold_of_row(labels.size());
  for (size_t r = 0; r < labels.size(); ++r) {
    const auto at = std::find(subjects.begin(), subjects.end(), groups[r]) - subjects.begin();
    fold_of_row[r] = static_cast<int>(at % options.folds);
  }
  double best_c = options.c_values.front();
  double best = -1.0;
  for (double c : options.c_values) {
    const double score = CrossValidate(features, labels, fold_of_row, options.folds, c);
    if (score > best) {  // strict: the smaller C wins a tie
      best = score;
      best_c = c;
    }
  }
  HogSvm out;
  auto model = std::make_shared<Model>();
  model->svm = FitLinearSvm(features, cv::Mat(labels, true), best_c);
  model->sign = YesSign(*model->svm, features);
  out.model_ = model;
  out.c_ = best_c;
  return out;
}

double HogSvm::Score(const cv::Mat& row) const {
  return model_->sign * static_cast<double>(model_->svm->predict(row, cv::noArray(),
                                                                 cv::ml::StatModel::RAW_OUTPUT));
}

}  // namespace tessera
