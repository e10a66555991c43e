#pragma once

// The cv::ml::Boost reference backend in pieces, for TrainOpenCvBoost and for tests that check
// the converted stumps against OpenCV's own prediction. Not part of Tessera's interface.
#include <cfloat>
#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>
#include <span>

#include "core/boost/boost.h"

namespace tessera::boost_internal {

// What a missing value (NaN) becomes in the matrix OpenCV is given: the lowest float, below every
// real feature value. OpenCV 4.6 ignores missing masks and replaces its own marker
// TrainData::missingValue() (FLT_MAX) by 0 (docs/learner.md), which would merge missing with 0.
inline constexpr float kOpenCvMissing = -FLT_MAX;

// Values of `columns` for one row as OpenCV sees them: NaN -> kOpenCvMissing.
void EncodeForOpenCv(std::span<float> values);

// The chosen rows × columns as a dense CV_32F matrix, NaN encoded.
cv::Mat OpenCvSamples(const TrainingSet& data);

// cv::ml::Boost configured from `options` (depth 1, no surrogates, no CV folds) and trained.
cv::Ptr<cv::ml::Boost> TrainOpenCvModel(const TrainingSet& data, const BoostOptions& options);

// The depth-1 trees of `boost` as stumps; variable i of OpenCV is columns[i].
BoostModel StumpsFromOpenCv(const cv::ml::Boost& boost, BoostKind kind,
                            std::span<const uint32_t> columns);

}  // namespace tessera::boost_internal
