#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace tessera {

// Where a detection comes from; stored as this text in the project database.
enum class DetectionSource { kGroundTruth, kDetector, kManual };
const char* ToString(DetectionSource source);

// Axis-aligned pixel box with half-open bounds [x0, x1) x [y0, y1).
struct PixelBox {
  int x0 = 0;
  int y0 = 0;
  int x1 = 0;
  int y1 = 0;

  int Width() const { return x1 - x0; }
  int Height() const { return y1 - y0; }
  bool IsEmpty() const { return x1 <= x0 || y1 <= y0; }
};

struct Hand {
  std::string side;                      // "left", "right" or "" when unknown
  std::optional<Eigen::Vector3d> world;  // world frame (or camera frame, see PersonObservation)
  std::optional<Eigen::Vector2d> pixel;  // depth-image pixel
  std::optional<bool> visible;           // ground truth: seen by the sensor (not occluded)
  std::optional<double> confidence;      // detected hands: the detector's M_hand
};

// What a person is doing in a frame, as the generator knows it (empty when unknown).
inline constexpr const char* kPostures[] = {"standing", "walking", "sitting", "bending"};

// One person seen in one frame, as a recording's ground truth gives it. Fields the format does not
// provide stay empty.
struct PersonObservation {
  // When true the 3D fields are in the camera frame (CAD-60 skeletons); the import converts them to
  // the world frame once the recording's extrinsics are known.
  bool camera_frame = false;
  std::string person_code;  // code of the person in the recording (before any import prefix)
  std::string track;        // track name within the recording; empty = one track per person
  std::optional<PixelBox> box;
  std::optional<Eigen::Vector3d> head_top_world;
  std::optional<Eigen::Vector3d> centroid_world;
  std::optional<double> visible_fraction;
  // Share of the head's pixels (hair and hat included) that are seen: not occluded and inside
  // the image. A head-based detector cannot find a person whose head is not seen.
  std::optional<double> head_visible_fraction;
  std::string posture;                    // one of kPostures, or empty
  std::optional<double> distance;         // metres, horizontal
  std::optional<double> orientation_deg;  // facing direction, 0 = facing the sensor, CCW from above
  std::vector<Hand> hands;
};

// A piece of furniture or a distractor of a recording's scene (the generator's props), for the
// detector's evaluation: what a false detection stood on, and whether a person stood beside
// something tall. World frame.
struct SceneObject {
  std::string kind;  // chair, table, sofa, shelf, cabinet, coat_stand, plant, mannequin, doll
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // centre of the footprint
  Eigen::Vector2d half_extent = Eigen::Vector2d::Zero();  // of the footprint, before the yaw
  double yaw_deg = 0.0;
  double height = 0.0;  // top above the floor

  // Signed horizontal distance from `point` to the footprint (negative inside).
  double FootprintDistance(const Eigen::Vector2d& point) const;
};

}  // namespace tessera
