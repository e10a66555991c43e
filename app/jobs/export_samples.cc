#include "app/jobs/export_samples.h"

#include <cmath>

#include "app/jobs/person_region.h"
#include "core/geometry/person_sample.h"
#include "core/util/error.h"
#include "io/files/output_file.h"
#include "io/files/temporary_files.h"
#include "io/pcd/pcd_file.h"
#include "io/readers/recording.h"
#include "io/synth/synth_output.h"

namespace tessera {
namespace fs = std::filesystem;

namespace {

double OrNaN(const std::optional<double>& value) {
  return value ? *value : std::numeric_limits<double>::quiet_NaN();
}

DatasetSample MetadataOf(const ExportFrame& frame, const DetectionRow& d) {
  DatasetSample s;
  s.person = d.person_code;
  s.recording_id = frame.recording->id;
  s.recording = frame.recording->name;
  s.sequence_kind = frame.recording->sequence_kind;
  s.sequence = frame.frame.entry.sequence.value_or(-1);
  if (s.sequence < 0 && s.sequence_kind.size() == 5 && s.sequence_kind.rfind("srl_", 0) == 0)
    s.sequence = s.sequence_kind[4] - '0';
  s.frame = frame.frame.entry.index;
  s.detection_id = d.id;
  s.timestamp = frame.frame.entry.timestamp;
  s.distance = OrNaN(d.observation.distance);
  s.bearing_deg = OrNaN(d.bearing_deg);
  s.orientation_deg = OrNaN(d.observation.orientation_deg);
  s.visible_fraction = OrNaN(d.observation.visible_fraction);
  s.source = d.source;
  return s;
}

std::vector<DatasetSample> SamplesOfCrop(const ExportFrame& frame) {
  const RecordingRow& recording = *frame.recording;
  const PointCloud cloud = ReadPcd(recording.root / frame.frame.entry.cloud);
  std::vector<DatasetSample> samples;
  for (const DetectionRow& d : frame.detections) {
    DatasetSample s = MetadataOf(frame, d);
    // Keep the finite points only: an SRL crop is unorganized but may carry NaN rows.
    for (size_t i = 0; i < cloud.size(); ++i) {
      const float* p = &cloud.xyz[3 * i];
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) continue;
      s.cloud.xyz.insert(s.cloud.xyz.end(), p, p + 3);
      if (cloud.HasColour())
        s.cloud.rgb.insert(s.cloud.rgb.end(), &cloud.rgb[3 * i], &cloud.rgb[3 * i] + 3);
    }
    s.cloud.width = static_cast<int>(s.cloud.size());
    s.cloud.height = 1;
    const HogCrops empty = MakeHogCrops({}, {}, {}, {}, kCropWidth, kCropHeight);
    s.crop_rgb = empty.rgb;
    s.crop_depth = empty.depth;
    s.crop_mask = empty.mask;
    samples.push_back(std::move(s));
  }
  return samples;
}

}  // namespace

std::vector<DatasetSample> SamplesOfFrame(const ExportFrame& frame, const ExportOptions& options) {
  const RecordingRow& recording = *frame.recording;
  if (recording.frames_are_crops) return SamplesOfCrop(frame);
  Frame decoded = LoadFrame(recording.Source(), frame.frame.entry);
  const Intrinsics& intrinsics = decoded.intrinsics;
  const CameraToWorld& pose = *recording.camera_to_world;
  if (options.blur_faces && !decoded.rgb.empty()) {
    // Before anything is cut out, so the cloud's colours are blurred as well as the crops.
    for (const DetectionRow& d : frame.detections)
      BlurRectangle(decoded.rgb, HeadRectangle(RegionOf(d), intrinsics, pose));
  }
  std::vector<DatasetSample> samples;
  for (const DetectionRow& d : frame.detections) {
    DatasetSample s = MetadataOf(frame, d);
    PersonCutOut cut = CutOutPerson(decoded.depth, decoded.rgb, decoded.mask, RegionOf(d),
                                    intrinsics, pose, options.cut_out);
    HogCrops crops =
        MakeHogCrops(decoded.rgb, decoded.depth, cut.pixels, cut.box, kCropWidth, kCropHeight);
    s.from_mask = cut.from_mask;
    s.box = cut.box;
    s.cloud = std::move(cut.crop);
    s.crop_rgb = std::move(crops.rgb);
    s.crop_depth = std::move(crops.depth);
    s.crop_mask = std::move(crops.mask);
    samples.push_back(std::move(s));
  }
  return samples;
}

namespace {

// The attributes groundtruth.txt has columns for (the rest of the project's are not written).
bool IsSrlColumn(const std::string& attribute) {
  for (const char* name : {"gender", "long_hair", "long_sleeves", "long_trousers", "jacket"})
    if (attribute == name) return true;
  return false;
}

CropPose PoseOf(const DatasetSample& sample, const std::optional<Eigen::Vector3d>& centroid) {
  CropPose pose;
  if (centroid) {
    pose.position_x = centroid->x();
    pose.position_y = centroid->y();
  }
  if (std::isfinite(sample.orientation_deg)) pose.theta_deg = sample.orientation_deg;
  if (std::isfinite(sample.distance)) pose.sensor_distance = sample.distance;
  return pose;
}

}  // namespace

void ExportSrlLayout(const ExportOptions& options, const ExportPlan& plan,
                     const std::vector<DatasetPerson>& persons,
                     const std::vector<AttributeLabels>& labels, ProgressSink& progress,
                     std::stop_token stop, ExportResult& result) {
  const fs::path partial =
      ClaimPartialFolder(options.out, options.discard_partial, "--discard-partial");
  std::error_code ec;
  std::map<std::string, int> number;  // SRL numbers persons from 1 in code order
  for (const DatasetPerson& p : persons)
    number.emplace(p.code, static_cast<int>(number.size()) + 1);
  std::map<int64_t, std::optional<Eigen::Vector3d>> centroids;
  for (const ExportFrame& f : plan.frames)
    for (const DetectionRow& d : f.detections) centroids[d.id] = d.observation.centroid_world;
  try {
    const SrlLayoutWriter writer(partial);
    std::map<std::pair<int, int>, int> frames;  // (person, sequence) -> frames written
    DecodeInOrder(plan, options, progress, stop, result, [&](const DatasetSample& sample) {
      const int person = number.at(sample.person);
      const int sequence = sample.sequence > 0 ? sample.sequence : 1;
      const int frame = ++frames[{person, sequence}];
      writer.AddCrop(person, sequence, frame, sample.cloud,
                     PoseOf(sample, centroids.at(sample.detection_id)));
      ++result.samples;
      result.points += static_cast<int64_t>(sample.cloud.size());
    });
    // groundtruth.txt holds 0/1 flags only: a person with an undecided label is left out of it
    // (its clouds are still written) and named in persons.txt.
    std::vector<SrlGroundtruthRow> rows;
    std::string listing = "# number code subject labels (" + std::to_string(labels.size()) +
                          " attributes; -1 too few votes, -2 tie)\n";
    for (const DatasetPerson& p : persons) {
      SrlGroundtruthRow row{number.at(p.code), 0, {}};
      bool decided = true;
      listing += std::to_string(row.number) + " " + p.code + " " + p.subject;
      for (size_t a = 0; a < labels.size(); ++a) {
        listing += " " + labels[a].attribute + "=" + std::to_string(p.labels[a]);
        if (p.labels[a] < 0 && IsSrlColumn(labels[a].attribute)) decided = false;
        row.labels[labels[a].attribute] = p.labels[a];
      }
      listing += "\n";
      if (decided) rows.push_back(std::move(row));
    }
    writer.WriteGroundtruth(rows);
    WriteTextFile(partial / "persons.txt", listing);
    FinishPartialFolder(partial, options.out);
  } catch (...) {
    fs::remove_all(partial, ec);
    throw;
  }
}

}  // namespace tessera
