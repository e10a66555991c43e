#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/types/camera.h"
#include "core/types/frame.h"
#include "core/types/ground_truth.h"
#include "core/types/point_cloud.h"

namespace tessera {

// The recording formats of docs/design.md; their names are what `--format` takes.
enum class RecordingFormat { kTum, kCad60, kSrl, kPcd, kGrabber, kTessera };
const char* ToString(RecordingFormat format);
// Throws InputError naming `where` for an unknown name.
RecordingFormat ParseRecordingFormat(const std::string& name,
                                     const std::string& where = "--format");

// A person as a recording declares it (SRL and Tessera folders; CAD-60 has one per subject folder).
struct RecordingPerson {
  std::string code;     // e.g. person_093
  std::string subject;  // the human behind the person; empty = the person's own code
};

// A label that comes with the dataset (SRL groundtruth.txt): stands like an adjudication.
struct ReferenceLabel {
  std::string person_code;
  std::string attribute;  // Tessera's attribute name (gender, long_hair, ...)
  int value = 0;          // 1 yes, 0 no
};

// A synthetic person's true attribute (Tessera folders written by the generator).
struct TrueAttribute {
  std::string person_code;
  std::string attribute;
  int value = 0;
};

// A pre-segmented person crop (SRL layout) with its pose file, in the crop frame of docs/design.md.
struct CropPose {
  std::optional<double> position_x, position_y, velocity_x, velocity_y;
  std::optional<double> theta_deg, sensor_distance;
};

// One line of an official SRL split list: `<path to person_XXX_S_F_cloud.pcd> <0/1>`.
struct SplitEntry {
  std::string file_name;    // file name only: the lists hold paths of the authors' machines
  std::string person_code;  // person_XXX
  int sequence = 0;         // S
  int frame = 0;            // F
  int label = 0;            // 0 or 1
};

// An official SRL split list (e.g. example_long_hair_fold2000_train.txt), as its header gives it.
struct SplitList {
  std::string name;                 // file name without .txt
  std::string category;             // the attribute of "# Category: long_hair", or empty
  std::optional<long> seed;         // "Random seed: 2000"
  std::vector<std::string> header;  // the `#` lines without the '#', as written
  std::vector<SplitEntry> entries;
};

// What the import needs of one frame without decoding it. Paths are relative to the recording
// root (docs/design.md: the root can be moved).
struct FrameEntry {
  long index = 0;
  double timestamp = 0.0;
  std::optional<int> sequence;  // SRL sequence 1-4 (S of the file name), when the format has it
  std::filesystem::path rgb;    // empty when absent
  std::filesystem::path depth;  // image file of the depth, or empty
  std::filesystem::path mask;
  std::filesystem::path cloud;             // PCD file, or empty
  std::vector<PersonObservation> persons;  // ground truth visible in this frame
  std::optional<CropPose> crop_pose;       // SRL crops only
};

// Everything about a recording that is known without decoding images: the frame index, the sensor
// and the labels. Building it reads the format's index files (and for some formats file headers).
struct RecordingIndex {
  RecordingFormat format = RecordingFormat::kTessera;
  std::filesystem::path root;  // absolute
  std::string name;            // default display name (folder name)
  // The collection the persons belong to: recordings of one dataset share person codes (one person
  // across sequences); codes of another dataset that collide are refused unless prefixed.
  std::string dataset;
  std::string sensor;                            // e.g. "kinect_v1", "tum_freiburg1", "unknown"
  std::optional<Intrinsics> intrinsics;          // absent for SRL crops
  std::optional<CameraToWorld> camera_to_world;  // when the format stores it
  std::string sequence_kind;                     // e.g. "srl_1", "walk", "home", "" when unknown
  bool frames_are_crops = false;                 // SRL: each entry is a person crop, not a frame
  std::vector<RecordingPerson> persons;
  std::vector<ReferenceLabel> reference_labels;
  std::string reference_source;  // name of the labels' source, e.g. "srl_groundtruth"
  std::vector<TrueAttribute> true_attributes;
  std::vector<SplitList> split_lists;  // SRL: the official split lists found in the folder
  std::vector<FrameEntry> frames;
  std::vector<SceneObject> objects;   // furniture and distractors (synthetic scenes)
  double depth_scale = 0.001;         // metres per unit of the depth images
  std::vector<std::string> warnings;  // things skipped that the user should hear of
};

// Options a reader may need; absent values take the format's defaults.
struct ReaderOptions {
  std::optional<Intrinsics> intrinsics;  // overrides what the recording says (TUM: calibration)
  std::string tum_camera;                // "freiburg1" | "freiburg2" | "freiburg3" | "" (guess)
  double tum_max_pair_gap_s = 0.02;      // rgb/depth pairs further apart are dropped
};

// Detects the format of `path` from the files it holds; throws InputError when none fits.
RecordingFormat DetectRecordingFormat(const std::filesystem::path& path);

// The recordings a path names for `tessera import`: the path itself when it is a file or a
// recording folder (an SRL layout and a PCD folder keep that meaning); for a `tessera synth`
// output its recordings/ (not its srl/ layout, the same persons again); for any other folder each
// immediate subfolder that is a recording, sorted. A folder holding none is returned as it is, so
// that format detection names the problem.
std::vector<std::filesystem::path> RecordingsIn(const std::filesystem::path& path);

// Builds the index of the recording at `path` (a folder, or a single PCD file) read as `format`.
// Reads only index files and names, never pixels, so it is cheap for 10,000 frames. Throws
// InputError naming the file that is missing or malformed.
RecordingIndex IndexRecording(const std::filesystem::path& path, RecordingFormat format,
                              const ReaderOptions& options = {});

// What decoding a frame needs of its recording; the project database stores exactly this, so a
// frame can be loaded again after import (or after `tessera relink`) without re-indexing.
struct FrameSource {
  RecordingFormat format = RecordingFormat::kTessera;
  std::filesystem::path root;
  std::optional<Intrinsics> intrinsics;
  double depth_scale = 0.001;     // metres per unit of the depth image
  bool frames_are_crops = false;  // entries are pre-segmented person clouds, not frames
};
FrameSource SourceOf(const RecordingIndex& index);

// Checks the frame's files without decoding pixels (PNG/TIFF headers: existence, size, bit depth,
// RGB and depth of equal size, PCD header), so an import refuses bad files before writing.
void CheckFrameFiles(const FrameSource& source, const FrameEntry& entry);

// Decodes one frame: RGB in R, G, B order, depth in metres with NaN for missing, mask. A frame
// stored only as an organized PCD gets its depth from the cloud's z. Not for crop recordings.
Frame LoadFrame(const FrameSource& source, const FrameEntry& entry);

// The frame's colour image alone (R, G, B), for views that show no depth (the Studio's gallery):
// half of LoadFrame's decoding. Empty when the frame has no colour image of its own (a PCD
// frame's colours are in its cloud: use LoadFrame).
cv::Mat LoadRgb(const FrameSource& source, const FrameEntry& entry);

}  // namespace tessera
