#pragma once

#include <Eigen/Core>
#include <vector>

namespace tessera::tracking {

// Linking one recording's detections into tracks (docs/detection.md, Tracks): a constant-velocity
// Kalman filter per track on the world x/y of the head top, gated assignment by the Mahalanobis
// distance of the innovation, the Hungarian method for the assignment.
struct TrackerOptions {
  double measurement_sigma = 0.08;   // m, of a head top's x and y
  double acceleration_sigma = 2.0;   // m/s^2, the process noise of constant velocity
  double initial_speed_sigma = 1.0;  // m/s, of a new track's unknown velocity
  double gate = 9.21;                // Mahalanobis d^2 (chi^2 with 2 dof, 99%)
  double max_jump = 1.0;             // m: farther from the prediction is never the same person
  // Birth: an unmatched detection starts a tentative track, confirmed once it has `confirm_hits`
  // detections within its first `confirm_frames` frames (else dropped: its detections stay
  // without a track).
  int confirm_hits = 2;
  int confirm_frames = 3;
  // Death: a confirmed track ends after `max_missed` frames in a row without a detection or
  // `max_missed_s` seconds since its last one, whichever comes first.
  int max_missed = 8;
  double max_missed_s = 2.0;
};

struct FrameDetections {
  double timestamp = 0.0;  // seconds, non-decreasing from frame to frame
  std::vector<Eigen::Vector2d> positions;
};

struct TrackingResult {
  // Per frame and detection: the confirmed track (0, 1, ... in order of confirmation), or -1.
  std::vector<std::vector<int>> track_of;
  int tracks = 0;
};

// Frames in recording order. Deterministic.
TrackingResult LinkTracks(const std::vector<FrameDetections>& frames,
                          const TrackerOptions& options);

}  // namespace tessera::tracking
