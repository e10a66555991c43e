#include "io/readers/cad60_skeleton.h"

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "core/util/error.h"
#include "io/readers/reader_util.h"

namespace tessera::cad60 {
namespace fs = std::filesystem;
namespace {

// Line layout (Cornell's CAD-60/CAD-120 readme): frame number, then 11 joints of
// [3x3 orientation, orientation confidence, x, y, z, position confidence] and 4 joints
// (hands and feet) of [x, y, z, position confidence], comma separated, often with a trailing comma.
constexpr int kOrientedJoints = 11;
constexpr int kPositionJoints = 4;
constexpr int kOrientedValues = 14;
constexpr int kPositionValues = 4;
constexpr int kValuesPerLine =
    kOrientedJoints * kOrientedValues + kPositionJoints * kPositionValues;

enum Joint { kHead = 0, kNeck = 1, kTorso = 2, kLeftHand = 11, kRightHand = 12 };
constexpr int kJoints = kOrientedJoints + kPositionJoints;

// A person's outline lies beyond the joints, which sit on the body's axis: the box is the joints'
// box widened by this much (metres at the joints' mean depth); it also covers the head top above
// the head joint.
constexpr double kBoxMargin = 0.2;

struct Skeleton {
  std::array<std::optional<Eigen::Vector3d>, kJoints> joints;  // camera frame, metres
};

// OpenNI's frame is x right, y up, z forward in mm; Tessera's camera frame has y down, in metres.
Eigen::Vector3d ToCameraFrame(double x, double y, double z) {
  return Eigen::Vector3d(x, -y, z) / 1000.0;
}

size_t StartOf(int joint) {
  const int start = joint < kOrientedJoints ? joint * kOrientedValues + 10
                                            : kOrientedJoints * kOrientedValues +
                                                  (joint - kOrientedJoints) * kPositionValues;
  return static_cast<size_t>(start);
}

Skeleton SkeletonOf(const std::vector<double>& values) {
  Skeleton skeleton;
  for (int joint = 0; joint < kJoints; ++joint) {
    const size_t at = StartOf(joint);
    const double confidence = values[at + 3];
    // OpenNI reports a lost joint with confidence 0 (its position is then a stale guess).
    if (confidence <= 0.0 || values[at + 2] <= 0.0) continue;
    skeleton.joints[static_cast<size_t>(joint)] =
        ToCameraFrame(values[at], values[at + 1], values[at + 2]);
  }
  return skeleton;
}

Eigen::Vector2d Project(const Eigen::Vector3d& p, const Intrinsics& k) {
  return {k.fx * p.x() / p.z() + k.cx, k.fy * p.y() / p.z() + k.cy};
}

// Clamped before the conversion: a joint far outside the image (or behind the sensor) gives a
// pixel beyond int's range, whose conversion is undefined.
int ClampedPixel(double pixel, int last) {
  if (!(pixel > 0.0)) return 0;  // NaN too
  return pixel >= static_cast<double>(last) ? last : static_cast<int>(pixel);
}

std::optional<PixelBox> BoxOf(const Skeleton& skeleton, const Intrinsics& k) {
  double u0 = static_cast<double>(INFINITY), v0 = static_cast<double>(INFINITY);
  double u1 = static_cast<double>(-INFINITY), v1 = static_cast<double>(-INFINITY);
  double z_sum = 0.0;
  int count = 0;
  for (const auto& joint : skeleton.joints) {
    if (!joint) continue;
    const Eigen::Vector2d pixel = Project(*joint, k);
    u0 = std::min(u0, pixel.x());
    u1 = std::max(u1, pixel.x());
    v0 = std::min(v0, pixel.y());
    v1 = std::max(v1, pixel.y());
    z_sum += joint->z();
    ++count;
  }
  if (count == 0) return std::nullopt;
  const double margin_u = k.fx * kBoxMargin * count / z_sum;
  const double margin_v = k.fy * kBoxMargin * count / z_sum;
  PixelBox box;
  box.x0 = ClampedPixel(std::floor(u0 - margin_u), k.width);
  box.y0 = ClampedPixel(std::floor(v0 - margin_v), k.height);
  box.x1 = ClampedPixel(std::floor(u1 + margin_u) + 1.0, k.width);
  box.y1 = ClampedPixel(std::floor(v1 + margin_v) + 1.0, k.height);
  if (box.IsEmpty()) return std::nullopt;
  return box;
}

std::optional<PersonObservation> ObservationOf(const Skeleton& skeleton, const std::string& code,
                                               const Intrinsics& k) {
  PersonObservation person;
  person.camera_frame = true;
  person.person_code = code;
  person.head_top_world = skeleton.joints[kHead];
  person.centroid_world = skeleton.joints[kTorso];
  person.box = BoxOf(skeleton, k);
  const std::array<std::pair<Joint, const char*>, 2> hands{
      {{kLeftHand, "left"}, {kRightHand, "right"}}};
  for (const auto& [joint, side] : hands) {
    const auto& position = skeleton.joints[joint];
    if (!position) continue;
    Hand hand;
    hand.side = side;
    hand.world = *position;
    hand.pixel = Project(*position, k);
    person.hands.push_back(hand);
  }
  if (!person.box && !person.head_top_world && !person.centroid_world) return std::nullopt;
  return person;
}

std::vector<double> ParseValues(const std::vector<std::string_view>& fields,
                                const std::string& where) {
  std::vector<double> values;
  values.reserve(kValuesPerLine);
  for (size_t i = 1; i < fields.size(); ++i) {
    const auto value = readers::ParseDouble(fields[i]);
    if (!value) {
      throw InputError(where, "field " + std::to_string(i + 1) + " ('" + std::string(fields[i]) +
                                  "') is not a number");
    }
    values.push_back(*value);
  }
  return values;
}

}  // namespace

std::map<long, PersonObservation> ReadSkeletons(const fs::path& file, const std::string& code,
                                                const Intrinsics& intrinsics) {
  readers::LineReader reader(file);
  std::map<long, PersonObservation> observations;
  std::string line;
  while (reader.Next(line)) {
    const std::string_view text = readers::Trim(line);
    if (text.empty()) continue;
    if (text == "END") break;
    auto fields = readers::Split(text, ',');
    if (!fields.empty() && readers::Trim(fields.back()).empty()) fields.pop_back();
    const auto frame = fields.empty() ? std::nullopt : readers::ParseLong(fields[0]);
    if (!frame) throw InputError(reader.where(), "expected a frame number first");
    if (fields.size() != kValuesPerLine + 1) {
      throw InputError(reader.where(), "expected " + std::to_string(kValuesPerLine) +
                                           " values after the frame number, found " +
                                           std::to_string(fields.size() - 1));
    }
    const auto observation =
        ObservationOf(SkeletonOf(ParseValues(fields, reader.where())), code, intrinsics);
    if (observation) observations[*frame] = *observation;
  }
  return observations;
}

}  // namespace tessera::cad60
