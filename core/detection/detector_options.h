#pragma once

namespace tessera::detection {

// Every threshold of the person and hand detector of the second seed paper (Fourier features,
// Sec. 3 and 4), in metres unless named otherwise. docs/detection.md gives the reading of the
// paper behind each one and how the defaults were chosen (on a development set, never on a test
// split).

// Sec. 3.1: depth slices and the head model.
struct CandidateOptions {
  // The detector works on every `grid_step`-th pixel of every `grid_step`-th row (2: 320 x 240 of
  // a Kinect v1 frame). The Kinect's depth is about that coarse anyway; the stored silhouette is
  // refined at full resolution (FullResolutionMask).
  int grid_step = 2;
  // Holes of the grid enclosed by measured depth within this many grid pixels are filled
  // (DepthGrid, FillHoles): black hair and dark cloth lose most of their depth.
  int fill_radius = 2;
  double slice_thickness = 0.1;  // a: bin width of the histogram along x
  double max_range = 8.0;        // points farther along x are ignored
  // Points below this height are floor and left out of the histogram and the binary images (the
  // floor would fill every slice and hide the minima between objects); points above
  // `max_height` are ceiling and lamps.
  double floor_margin = 0.1;
  double max_height = 2.5;
  // A histogram minimum cuts only when it is at most this share of the lower of the two peaks
  // beside it, so that noise inside one object does not split it.
  double valley_ratio = 0.6;
  // theta_h: head height; the middle point lies theta_h / 2 below the head's top (Eq. 1).
  double head_height = 0.22;
  // theta_w bounds of the head width of Eq. 2 (the paper's Eq. 2 writes theta_h; its text calls
  // the measured value the head width theta_w, which is what is bounded here).
  double head_width_min = 0.10;
  double head_width_max = 0.34;
  // Local maxima of the top contour: higher than every column within this distance (metres at
  // the column's depth) on either side whose top point lies within `maximum_depth_window` along
  // x (a slice can be a metre deep; the tops of things behind a head, and flying pixels on its
  // outline, are not the head's neighbours).
  double maximum_half_width = 0.1;
  double maximum_depth_window = 0.3;
  // Border search on the middle row: gaps of up to this width (depth holes in hair) are
  // bridged; a step in depth of more than `border_depth_step` ends the head.
  double border_gap = 0.06;
  double border_depth_step = 0.15;
  // Fill ratios of the four test regions (Fig. 3 c). Above: theta_h / 2 high, theta_w wide;
  // left and right: theta_w wide, `side_height` x theta_h high from the top; below: theta_w wide,
  // from theta_h below the top down to the floor at the head's position.
  double above_max_fill = 0.15;
  double side_max_fill = 0.3;
  // One side may be fuller (an arm raised beside the head, Sec. 4's gestures) when the other is
  // empty: at most side_max_fill / 2 on one side and `side_max_fill_raised` on the other.
  double side_max_fill_raised = 0.7;
  double side_height = 0.8;
  double below_min_fill = 0.4;
};

// Sec. 3.2 and 3.3: the Frontal and Width features and their Fourier coefficients.
enum class FeatureKind { kFrontal, kWidth, kBoth };
enum class CoefficientForm { kComplex, kMagnitude };  // real and imaginary parts, or |X_k|

struct FeatureOptions {
  FeatureKind kind = FeatureKind::kFrontal;
  CoefficientForm form = CoefficientForm::kComplex;
  double section_height = 0.5;  // b: R reaches from the head top this far down
  int samples = 50;             // the functions of d_w are resampled to this many values
  int coefficients = 6;         // kept, after the constant one, which is dropped
  // The Width feature's rows are searched this far on either side of the head centre (the paper
  // takes the whole binary image, which also holds whatever else lies in the slice).
  double width_window = 0.6;
  int min_rows = 6;  // rows of R with points; fewer: the candidate is dropped
};

// Sec. 4: the silhouette M by region growing from the head top.
struct SilhouetteOptions {
  // c1 (Eq. 6): neighbour to region point. The Kinect v1's depth steps grow with the square of
  // the distance (4-5 cm at 4 m), so c1 is `neighbour_distance` plus `neighbour_distance_per_m2`
  // times the squared distance of the pixel.
  double neighbour_distance = 0.06;
  double neighbour_distance_per_m2 = 0.006;
  double head_distance = 2.1;  // c2 (Eq. 7): region point to the head top
  // And along x at most `depth_behind` behind the head top (a back, a ponytail) and
  // `depth_in_front` in front of it (an arm pointing at the sensor): a wall or sofa just behind
  // someone would otherwise join the silhouette.
  double depth_behind = 0.4;
  double depth_in_front = 0.9;
  // And at most this far from the head top across the line of sight (an arm's span), and this
  // far above it (a raised hand): a wall or a cupboard beside a person stays out.
  double lateral_extent = 1.0;
  double above_head = 0.5;
};

// Sec. 4.1 and 4.2: hands on the silhouette.
struct HandOptions {
  double alpha = 1.0;  // weight of the distance cue D (metres)
  double beta = 0.5;   // weight of the skin cue S / max(S)
  // HSV histogram of the face: H x S classes, coarse enough that the shading of a small face at
  // 4 m does not spread the skin over many classes.
  int hue_bins = 12;
  int saturation_bins = 4;
  double min_value = 0.05;  // darker pixels have no reliable hue and are no class
  // Classes are taken from the fullest down until they hold this share of the face's pixels.
  double skin_share = 0.6;
  // Around the first maximum, before the second is sought: a forearm's length, so that the
  // second maximum is not the first hand's own wrist.
  double suppression_radius = 0.35;
  double arm_length = 0.65;      // on the first hand's side of the body's axis, suppressed this far
  double min_confidence = 0.55;  // M_hand at a reported hand
  // M_hand at the second hand. With the other hand hidden or against the body, the maximum left
  // after suppression is the other arm's upper part or the body's outline, just above
  // min_confidence (docs/detection.md). Model files without it use min_confidence.
  double second_min_confidence = 0.6;
  double min_height = 0.5;  // lower points are legs below the knees (an adult's knee: 0.45-0.55 m)
  // The maximum's neighbourhood searched for the arm's far end: elbow to fingertips, so that a
  // maximum on the elbow of a hanging arm still reaches the hand.
  double hand_search = 0.5;
  double hand_radius = 0.1;      // the hand's points around the maximum (LocalMedian)
  double hairline_depth = 0.07;  // the face's skin starts this far below the head top
  // A person is frontal (hands are searched) when the silhouette's width at the shoulders is at
  // least this many times the head width (the Width feature's premise, Sec. 3.2).
  double frontal_width_ratio = 1.5;
  double shoulder_depth = 0.3;  // below the head top, where the shoulder width is measured
};

struct DetectorOptions {
  CandidateOptions candidates;
  FeatureOptions features;
  SilhouetteOptions silhouette;
  HandOptions hands;
  double merge_radius = 0.4;  // detections whose head tops are nearer (horizontally) are one
  double threshold = 0.0;     // SVM score from which a candidate is a person
  bool find_hands = true;
};

}  // namespace tessera::detection
