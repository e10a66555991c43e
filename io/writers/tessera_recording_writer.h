#pragma once

#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/types/camera.h"
#include "core/types/ground_truth.h"

namespace tessera {

// What recording.json says of a Tessera recording folder (schemas/tessera_recording.md).
struct TesseraPerson {
  std::string code;
  std::string subject;                    // empty: the person's own code
  std::map<std::string, int> attributes;  // true attributes of synthetic people, 0 or 1
};

struct TesseraRecordingHeader {
  std::string dataset;  // persons of one dataset share codes across recordings
  std::string name;
  std::string sensor;
  Intrinsics intrinsics;
  std::optional<CameraToWorld> camera_to_world;
  std::string sequence_kind;
  std::vector<TesseraPerson> persons;
  std::vector<SceneObject> objects;  // furniture and distractors of a synthetic scene
};

// Writes a Tessera recording folder frame by frame. Everything goes to `<folder>.partial` and is
// renamed to `folder` by Finish(), so an interrupted writer never leaves a folder that imports as
// complete. InputError when `folder` exists already or its parent is missing.
class TesseraRecordingWriter {
 public:
  TesseraRecordingWriter(std::filesystem::path folder, TesseraRecordingHeader header);
  ~TesseraRecordingWriter();  // removes the partial folder unless Finish() ran

  // rgb: CV_8UC3 R G B (or empty); depth: CV_32FC1 metres, NaN = missing (stored as uint16 mm);
  // mask: CV_16UC1, 1-based person index (or empty). `persons` carry codes of the header's persons.
  void AddFrame(long index, double timestamp, const cv::Mat& rgb, const cv::Mat& depth,
                const cv::Mat& mask, const std::vector<PersonObservation>& persons);
  void Finish();

 private:
  std::filesystem::path folder_;
  std::filesystem::path partial_;
  TesseraRecordingHeader header_;
  std::ofstream ground_truth_;
  bool finished_ = false;
};

}  // namespace tessera
