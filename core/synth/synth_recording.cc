#include "core/synth/synth_recording.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>

#include "core/geometry/person_crop.h"
#include "core/synth/body_internal.h"
#include "core/synth/raycast.h"

namespace tessera::synth {
namespace {

constexpr double kSequence1IntervalS = 2.0;  // one frame per 45 degree step, a turn takes a while

double Degrees(double rad) { return rad * 180.0 / std::numbers::pi; }

// (-180, 180]
double WrapDegrees(double deg) {
  deg = std::fmod(deg, 360.0);
  if (deg <= -180.0) deg += 360.0;
  if (deg > 180.0) deg -= 360.0;
  return deg;
}

SequenceTiming TimingOf(int sequence, const SequenceOptions& options) {
  if (sequence == 1) return {options.frames, kSequence1IntervalS};
  return {options.frames, options.step / options.rate_hz};
}

// Robots and tripods aim their sensor at people a few metres away: a low sensor looks up a little,
// a high one down. The pitch is drawn around that aim and kept inside the configured range.
SensorMount DrawMount(const MountRange& range, Rng& rng) {
  SensorMount mount;
  mount.height = rng.Uniform(range.height_min, range.height_max);
  const double aim = Degrees(std::atan2(mount.height - 1.0, 2.75));
  mount.pitch_deg =
      std::clamp(aim + rng.Uniform(-5.0, 5.0), range.pitch_min_deg, range.pitch_max_deg);
  mount.roll_deg = rng.Uniform(-range.roll_max_deg, range.roll_max_deg);
  return mount;
}

// A room: a ceiling light anywhere above. Controlled: a lab's light beside and above the sensor,
// towards the subject, as for a portrait; the ambient share is the room's.
Lighting DrawLighting(bool controlled, const CameraToWorld& camera, Rng& rng) {
  Lighting light;
  double azimuth = rng.Uniform(0.0, 2.0 * std::numbers::pi);
  double elevation = internal::Deg(rng.Uniform(40.0, 80.0));
  if (controlled) {
    const Eigen::Vector3d optical_axis = camera.block<3, 1>(0, 2);
    azimuth =
        std::atan2(-optical_axis.y(), -optical_axis.x()) + internal::Deg(rng.Uniform(-30.0, 30.0));
    elevation = internal::Deg(rng.Uniform(20.0, 45.0));
  }
  light.direction_world =
      Eigen::Vector3d(std::cos(azimuth) * std::cos(elevation),
                      std::sin(azimuth) * std::cos(elevation), std::sin(elevation));
  light.ambient = rng.Uniform(0.35, 0.55);
  light.diffuse = 1.0 - light.ambient;
  light.gain = rng.Uniform(0.75, 1.25);
  // Indoor white balance drifts warm or cool; green is the reference channel.
  const double warmth = rng.Uniform(-0.08, 0.08);
  light.white_balance = Eigen::Vector3d(1.0 + warmth, 1.0, 1.0 - warmth);
  return light;
}

std::optional<PixelBox> BoxOfMask(const cv::Mat& mask, uint16_t instance, int64_t& pixels) {
  PixelBox box{mask.cols, mask.rows, 0, 0};
  pixels = 0;
  for (int v = 0; v < mask.rows; ++v) {
    const uint16_t* row = mask.ptr<uint16_t>(v);
    for (int u = 0; u < mask.cols; ++u) {
      if (row[u] != instance) continue;
      ++pixels;
      box.x0 = std::min(box.x0, u);
      box.y0 = std::min(box.y0, v);
      box.x1 = std::max(box.x1, u + 1);
      box.y1 = std::max(box.y1, v + 1);
    }
  }
  if (pixels == 0) return std::nullopt;
  return box;
}

std::optional<Eigen::Vector2d> ProjectToPixel(const Eigen::Vector3d& world,
                                              const CameraToWorld& camera_to_world,
                                              const Intrinsics& intrinsics) {
  const Eigen::Vector3d camera = camera_to_world.topLeftCorner<3, 3>().transpose() *
                                 (world - camera_to_world.topRightCorner<3, 1>());
  if (camera.z() <= 0.0) return std::nullopt;
  const Eigen::Vector2d pixel(intrinsics.fx * camera.x() / camera.z() + intrinsics.cx,
                              intrinsics.fy * camera.y() / camera.z() + intrinsics.cy);
  if (pixel.x() < -0.5 || pixel.y() < -0.5 || pixel.x() > intrinsics.width - 0.5 ||
      pixel.y() > intrinsics.height - 0.5) {
    return std::nullopt;
  }
  return pixel;
}

double Share(int64_t part, int64_t whole) {
  return whole > 0 ? std::min(1.0, static_cast<double>(part) / static_cast<double>(whole)) : 0.0;
}

int64_t VisibleHeadPixels(const IdealImage& ideal, const PrimitiveList& primitives,
                          uint16_t instance) {
  int64_t n = 0;
  for (int v = 0; v < ideal.primitive.rows; ++v) {
    const int32_t* index = ideal.primitive.ptr<int32_t>(v);
    for (int u = 0; u < ideal.primitive.cols; ++u) {
      if (index[u] < 0) continue;
      const Primitive& p = primitives[static_cast<size_t>(index[u])];
      n += p.instance == instance && IsHeadPart(p.part);
    }
  }
  return n;
}

// A hand is seen when a pixel within 3 of its projection shows this person's hand at about the
// hand's depth (a hand behind the body projects onto the body).
bool HandSeen(const IdealImage& ideal, const PrimitiveList& primitives, uint16_t instance,
              const Eigen::Vector2d& pixel, const Eigen::Vector3d& world) {
  const Eigen::Vector3d camera = ideal.camera_to_world.topLeftCorner<3, 3>().transpose() *
                                 (world - ideal.camera_to_world.topRightCorner<3, 1>());
  const int u0 = static_cast<int>(std::lround(pixel.x()));
  const int v0 = static_cast<int>(std::lround(pixel.y()));
  for (int v = std::max(0, v0 - 3); v <= std::min(ideal.primitive.rows - 1, v0 + 3); ++v) {
    for (int u = std::max(0, u0 - 3); u <= std::min(ideal.primitive.cols - 1, u0 + 3); ++u) {
      const int32_t index = ideal.primitive.at<int32_t>(v, u);
      if (index < 0) continue;
      const Primitive& p = primitives[static_cast<size_t>(index)];
      if (p.instance == instance && p.part == Part::kHand &&
          std::abs(static_cast<double>(ideal.depth.at<float>(v, u)) - camera.z()) < 0.1)
        return true;
    }
  }
  return false;
}

// Standing, walking, sitting or bending, from the pose the motion planner gave.
const char* PostureOf(const BodyPose& pose) {
  if (pose.sit >= 0.5) return "sitting";
  if (pose.bend >= internal::Deg(30.0)) return "bending";
  if (pose.stride >= 0.2) return "walking";
  return "standing";
}

}  // namespace

std::vector<RecordingPlan> PlanRecordings(const SynthConfig& config,
                                          const std::vector<PersonSpec>& population,
                                          uint64_t seed) {
  std::vector<RecordingPlan> plans;
  for (size_t p = 0; p < population.size(); ++p) {
    for (int sequence = 1; sequence <= 4; ++sequence) {
      const SequenceOptions& options = config.srl_sequences[static_cast<size_t>(sequence - 1)];
      if (!options.enabled) continue;
      RecordingPlan plan;
      plan.name = population[p].code + "_seq" + std::to_string(sequence);
      plan.sequence_kind = "srl_" + std::to_string(sequence);
      plan.srl_sequence = sequence;
      plan.persons = {static_cast<int>(p)};
      plan.timing = TimingOf(sequence, options);
      plan.seed = SeedFor(seed, {1, p, static_cast<uint64_t>(sequence)});
      plans.push_back(std::move(plan));
    }
  }
  const HomeSceneOptions& home = config.home;
  int next = 0;
  for (int r = 0; r < home.recordings && !population.empty(); ++r) {
    RecordingPlan plan;
    char name[32];
    std::snprintf(name, sizeof(name), "home_%03d", r + 1);
    plan.name = name;
    plan.sequence_kind = "home";
    const int count = std::min(home.persons_per_recording, static_cast<int>(population.size()));
    for (int i = 0; i < count; ++i) {
      plan.persons.push_back(next++ % static_cast<int>(population.size()));
    }
    plan.timing = {home.frames, home.step / home.rate_hz};
    plan.seed = SeedFor(seed, {2, static_cast<uint64_t>(r)});
    plans.push_back(std::move(plan));
  }
  return plans;
}

RecordingScene::RecordingScene(const RecordingPlan& plan, const std::vector<PersonSpec>& population,
                               const SynthConfig& config)
    : plan_(plan), population_(population), sensor_(config.sensor) {
  Rng rng(plan.seed);
  mount_ = DrawMount(config.mount, rng);
  camera_to_world_ = MountPose(mount_);
  lighting_ = DrawLighting(
      plan.srl_sequence > 0 && config.srl_lighting == SynthConfig::SrlLighting::kControlled,
      camera_to_world_, rng);
  RoomOptions room_options;
  room_options.home = plan.srl_sequence == 0;
  room_options.distractors = room_options.home ? config.home.distractors : config.distractors;
  layout_ = DrawRoom(room_options, rng);
  const Room& room = layout_;
  room_ = BuildRoom(room);
  const View view{sensor_.intrinsics, camera_to_world_};
  if (plan.srl_sequence > 0) {
    SequenceTiming timing = plan.timing;
    timing.stature = Person(0).shape.stature;  // step length scales with the body
    poses_ = {PlanSrlSequence(plan.srl_sequence, timing, view, room, rng)};
  } else {
    poses_ = PlanHomeScene(static_cast<int>(plan.persons.size()), plan.timing, view, room, rng);
  }
}

SynthFrame RecordingScene::Render(int frame) const {
  PrimitiveList primitives = room_;
  std::vector<BodyModel> bodies;
  for (size_t slot = 0; slot < plan_.persons.size(); ++slot) {
    bodies.push_back(BuildBody(Person(slot), Pose(slot, frame), static_cast<uint16_t>(slot + 1)));
    primitives.insert(primitives.end(), bodies.back().primitives.begin(),
                      bodies.back().primitives.end());
  }
  const IdealImage ideal = RenderIdeal(sensor_.intrinsics, camera_to_world_, primitives);
  Rng rng(SeedFor(plan_.seed, {static_cast<uint64_t>(frame)}));
  Lighting lighting = lighting_;
  lighting.gain *= 1.0 + 0.02 * rng.Normal();  // mains flicker and auto exposure
  SensorFrame sensed = ApplySensorModel(ideal, primitives, sensor_, lighting, rng);

  SynthFrame out;
  out.index = frame;
  out.timestamp = frame * plan_.timing.interval_s;
  out.rgb = std::move(sensed.rgb);
  out.depth = std::move(sensed.depth);
  out.mask = ideal.instance;
  for (size_t slot = 0; slot < bodies.size(); ++slot) {
    int64_t visible = 0;
    const auto box = BoxOfMask(out.mask, static_cast<uint16_t>(slot + 1), visible);
    if (!box) continue;
    PersonObservation observation =
        Observe(slot, Pose(slot, frame), bodies[slot], ideal, primitives, visible);
    observation.box = box;
    out.persons.push_back(std::move(observation));
  }
  return out;
}

PersonObservation RecordingScene::Observe(size_t slot, const BodyPose& pose, const BodyModel& body,
                                          const IdealImage& ideal, const PrimitiveList& primitives,
                                          int64_t visible_pixels) const {
  const uint16_t instance = static_cast<uint16_t>(slot + 1);
  PersonObservation observation;
  observation.person_code = Person(slot).code;
  observation.head_top_world = body.head_top;
  observation.centroid_world = body.centroid;
  // The denominator is counted at half resolution (a quarter of the rays) and scaled: the share
  // needs no more precision, and the extended canvas would otherwise cost more than the frame.
  Intrinsics half = sensor_.intrinsics;
  half.width /= 2;
  half.height /= 2;
  half.fx /= 2.0;
  half.fy /= 2.0;
  half.cx = (half.cx - 0.5) / 2.0;  // a half-resolution pixel centre lies between two full ones
  half.cy = (half.cy - 0.5) / 2.0;
  const UnoccludedCoverage whole =
      UnoccludedCoverageOf(half, camera_to_world_, primitives, instance);
  observation.visible_fraction = Share(visible_pixels, 4 * whole.pixels);
  observation.head_visible_fraction =
      Share(VisibleHeadPixels(ideal, primitives, instance), 4 * whole.head_pixels);
  observation.posture = PostureOf(pose);
  // Distance and bearing of the noiseless visible points, as docs/design.md defines them.
  const Eigen::Vector2d median = MedianXY(PersonPointsWorld(
      ideal.depth, cv::Mat(), ideal.instance, instance, sensor_.intrinsics, camera_to_world_));
  if (std::isfinite(median.x())) {
    observation.distance = median.norm();
    const double bearing = std::atan2(median.y(), median.x());
    // 0 when the person faces the sensor, counter-clockwise seen from above.
    const double towards_sensor = bearing + std::numbers::pi;
    observation.orientation_deg = WrapDegrees(Degrees(pose.heading_rad - towards_sensor));
  }
  for (const BodyHand& hand : body.hands) {
    Hand h;
    h.side = hand.side;
    h.world = hand.world;
    h.visible = false;
    if (auto pixel = ProjectToPixel(hand.world, camera_to_world_, sensor_.intrinsics)) {
      h.pixel = *pixel;
      h.visible = HandSeen(ideal, primitives, instance, *pixel, hand.world);
    }
    observation.hands.push_back(std::move(h));
  }
  return observation;
}

}  // namespace tessera::synth
