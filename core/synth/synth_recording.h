#pragma once

#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "core/synth/body.h"
#include "core/synth/motion.h"
#include "core/synth/sensor_model.h"
#include "core/synth/synth_config.h"
#include "core/types/ground_truth.h"

namespace tessera::synth {

// One recording the generator writes: an SRL sequence of one person, or a home scene of several.
struct RecordingPlan {
  std::string name;           // folder name, e.g. "person_001_seq2" or "home_001"
  std::string sequence_kind;  // "srl_1" ... "srl_4" or "home"
  int srl_sequence = 0;       // 1-4; 0 for a home scene
  std::vector<int> persons;   // indices into the population, in the recording's person order
  SequenceTiming timing;
  uint64_t seed = 0;
};

// Every recording of a config, in output order: per person its enabled SRL sequences, then the
// home scenes (persons drawn in turn). Seeds derive from `seed` and the recording's position.
std::vector<RecordingPlan> PlanRecordings(const SynthConfig& config,
                                          const std::vector<PersonSpec>& population, uint64_t seed);

// One rendered frame with its ground truth (world frame; persons that cover no pixel are left out).
struct SynthFrame {
  long index = 0;
  double timestamp = 0.0;
  cv::Mat rgb;    // CV_8UC3 R G B
  cv::Mat depth;  // CV_32FC1 metres, NaN = no measurement
  cv::Mat mask;   // CV_16UC1, 1-based person of the recording, 0 = none (noiseless)
  std::vector<PersonObservation> persons;
};

// The fixed part of a recording (sensor mount, lighting, room, motion), drawn once from the plan's
// seed; frames are rendered independently and deterministically from (seed, frame).
class RecordingScene {
 public:
  RecordingScene(const RecordingPlan& plan, const std::vector<PersonSpec>& population,
                 const SynthConfig& config);

  const RecordingPlan& Plan() const { return plan_; }
  const SensorSpec& Sensor() const { return sensor_; }
  const SensorMount& Mount() const { return mount_; }
  const CameraToWorld& CameraPose() const { return camera_to_world_; }
  const Room& Layout() const { return layout_; }
  int Frames() const { return plan_.timing.frames; }
  const PersonSpec& Person(size_t slot) const {
    return population_[static_cast<size_t>(plan_.persons[slot])];
  }
  const BodyPose& Pose(size_t slot, int frame) const {
    return poses_[slot][static_cast<size_t>(frame)];
  }

  SynthFrame Render(int frame) const;

 private:
  PersonObservation Observe(size_t slot, const BodyPose& pose, const BodyModel& body,
                            const IdealImage& ideal, const PrimitiveList& primitives,
                            int64_t visible_pixels) const;

  RecordingPlan plan_;
  const std::vector<PersonSpec>& population_;
  SensorSpec sensor_;
  SensorMount mount_;
  CameraToWorld camera_to_world_;
  Lighting lighting_;
  Room layout_;
  PrimitiveList room_;
  std::vector<std::vector<BodyPose>> poses_;  // [slot][frame]
};

}  // namespace tessera::synth
