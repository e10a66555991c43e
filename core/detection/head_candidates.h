#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/detection/depth_grid.h"
#include "core/detection/depth_slices.h"
#include "core/detection/detector_options.h"

namespace tessera::detection {

// A head hypothesis that passed the head model and the four test regions (Sec. 3.1, Fig. 3).
// Pixels are grid pixels of the candidate's slice.
struct HeadCandidate {
  int slice = 0;  // 0-based; its binary image is label == slice + 1
  int top_u = 0;  // I(v_h, w_h): the local maximum (the paper's v is the column, w the row)
  int top_v = 0;
  int middle_v = 0;  // row of the middle point (Eq. 1)
  int left_u = 0;    // border points on the middle row (Eq. 2)
  int right_u = 0;
  Eigen::Vector3d head_top = Eigen::Vector3d::Zero();  // P(I(v_h, w_h)), world
  double head_width = 0.0;                             // theta_w found
  double depth = 0.0;                                  // camera z of the head top
  double fill_above = 0.0, fill_left = 0.0, fill_right = 0.0, fill_below = 0.0;
};

// Why hypotheses were dropped, for the development statistics of docs/detection.md.
enum class Rejection { kNone, kNoMiddle, kWidth, kAbove, kSide, kBelow };
struct CandidateCounts {
  int maxima = 0, no_middle = 0, bad_width = 0, regions = 0, kept = 0;
};

// Every local maximum examined, with the reason it was dropped (kNone: kept), when `trace` is
// given.
struct HeadHypothesis {
  HeadCandidate candidate;
  Rejection rejection = Rejection::kNone;
};

std::vector<HeadCandidate> FindHeadCandidates(const DepthGrid& grid, const DepthSlices& slices,
                                              const CandidateOptions& options,
                                              CandidateCounts* counts = nullptr,
                                              std::vector<HeadHypothesis>* trace = nullptr);

}  // namespace tessera::detection
