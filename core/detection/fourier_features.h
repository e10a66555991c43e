#pragma once

#include <vector>

#include "core/detection/depth_grid.h"
#include "core/detection/depth_slices.h"
#include "core/detection/detector_options.h"
#include "core/detection/head_candidates.h"

namespace tessera::detection {

// The two features of Sec. 3.2 as functions of d_w (Eq. 4), resampled to `samples` values at
// d = 0, -b / (samples - 1), ..., -b (metres below the head top):
// - frontal: r_w (Eq. 3), the mean x (depth along the world's forward axis) of the slice's
//   points of the row within the head's columns;
// - width: b_w (Eq. 5), the horizontal extent across the line of sight between the row's
//   leftmost and rightmost points of the slice within width_window of the head.
// Rows without points are skipped and bridged by linear interpolation; beyond the last row with
// points the last value holds (a person cut by the image border). Empty when fewer than
// `min_rows` rows of R have points.
struct CandidateProfiles {
  std::vector<double> frontal;
  std::vector<double> width;
  bool Valid() const { return !frontal.empty() && !width.empty(); }
};

CandidateProfiles ComputeProfiles(const DepthGrid& grid, const DepthSlices& slices,
                                  const HeadCandidate& candidate, const FeatureOptions& options);

// Coefficients 1..count of the DFT X_k = (1/N) sum_n f_n exp(-2 pi i k n / N): the constant
// X_0 is dropped without dividing by it (Sec. 3.3), so the vector keeps metric scale and loses
// the distance. kComplex gives Re, Im of each; kMagnitude |X_k|.
std::vector<double> FourierCoefficients(const std::vector<double>& f, int count,
                                        CoefficientForm form);

// The SVM's input for the configured feature kind: frontal, width, or both (frontal first).
std::vector<float> FeatureVector(const CandidateProfiles& profiles, const FeatureOptions& options);
int FeatureDimension(const FeatureOptions& options);

// Samples (d, value) pairs at the `samples` depths of ComputeProfiles; `pairs` in any order.
std::vector<double> ResampleProfile(std::vector<std::pair<double, double>> pairs, double height,
                                    int samples);

}  // namespace tessera::detection
