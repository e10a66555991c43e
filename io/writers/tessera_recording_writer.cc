#include "io/writers/tessera_recording_writer.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "core/util/error.h"
#include "io/files/output_file.h"
#include "io/image/png_file.h"
#include "io/readers/tessera_ground_truth.h"

namespace tessera {
namespace fs = std::filesystem;
using nlohmann::json;
namespace {

constexpr int kFormatVersion = 1;
constexpr int kPngLevel = 1;

json Vector(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

json HeaderJson(const TesseraRecordingHeader& h) {
  const Intrinsics& k = h.intrinsics;
  json persons = json::array();
  for (const auto& p : h.persons) {
    json person = {{"code", p.code}};
    if (!p.subject.empty()) person["subject"] = p.subject;
    if (!p.attributes.empty()) person["attributes"] = p.attributes;
    persons.push_back(person);
  }
  json j = {{"format_version", kFormatVersion},
            {"dataset", h.dataset},
            {"name", h.name},
            {"sensor", h.sensor},
            {"intrinsics",
             {{"width", k.width},
              {"height", k.height},
              {"fx", k.fx},
              {"fy", k.fy},
              {"cx", k.cx},
              {"cy", k.cy}}},
            {"depth_unit", "mm"},
            {"sequence_kind", h.sequence_kind},
            {"persons", persons}};
  if (!h.objects.empty()) {
    json objects = json::array();
    for (const SceneObject& o : h.objects) {
      objects.push_back({{"kind", o.kind},
                         {"position", {o.position.x(), o.position.y()}},
                         {"half_extent", {o.half_extent.x(), o.half_extent.y()}},
                         {"yaw_deg", o.yaw_deg},
                         {"height", o.height}});
    }
    j["objects"] = objects;
  }
  if (h.camera_to_world) {
    json rows = json::array();
    for (int r = 0; r < 4; ++r) {
      const auto& m = *h.camera_to_world;
      rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
    }
    j["camera_to_world"] = rows;
  }
  return j;
}

int PersonNumber(const TesseraRecordingHeader& h, const std::string& code) {
  for (size_t i = 0; i < h.persons.size(); ++i) {
    if (h.persons[i].code == code) return static_cast<int>(i) + 1;
  }
  throw std::invalid_argument("person '" + code + "' is not in the recording header");
}

json ObservationJson(const TesseraRecordingHeader& h, const PersonObservation& o) {
  json j = {{"person", PersonNumber(h, o.person_code)}, {"code", o.person_code}};
  if (!o.track.empty()) j["track"] = o.track;
  if (o.box) j["box"] = {o.box->x0, o.box->y0, o.box->x1, o.box->y1};
  if (o.head_top_world) j["head_top"] = Vector(*o.head_top_world);
  if (o.centroid_world) j["centroid"] = Vector(*o.centroid_world);
  if (o.visible_fraction) j["visible_fraction"] = *o.visible_fraction;
  if (o.head_visible_fraction) j["head_visible_fraction"] = *o.head_visible_fraction;
  if (!o.posture.empty()) j["posture"] = o.posture;
  if (o.distance) j["distance"] = *o.distance;
  if (o.orientation_deg) j["orientation_deg"] = *o.orientation_deg;
  if (!o.hands.empty()) {
    json hands = json::array();
    for (const auto& hand : o.hands) {
      json jh = {{"side", hand.side}};
      if (hand.world) jh["world"] = Vector(*hand.world);
      if (hand.pixel) jh["pixel"] = {hand.pixel->x(), hand.pixel->y()};
      if (hand.visible) jh["visible"] = *hand.visible;
      hands.push_back(jh);
    }
    j["hands"] = hands;
  }
  return j;
}

}  // namespace

TesseraRecordingWriter::TesseraRecordingWriter(fs::path folder, TesseraRecordingHeader header)
    : folder_(std::move(folder)), header_(std::move(header)) {
  std::error_code ec;
  if (fs::exists(folder_, ec)) throw InputError(folder_, "exists already");
  CheckOutputPath(folder_);
  partial_ = folder_.string() + ".partial";
  fs::remove_all(partial_, ec);
  for (const char* sub : {"rgb", "depth", "masks"}) fs::create_directories(partial_ / sub);
  ground_truth_.open(partial_ / "ground_truth.jsonl");
  if (!ground_truth_) throw InputError(partial_, "cannot write ground_truth.jsonl");
}

TesseraRecordingWriter::~TesseraRecordingWriter() {
  if (finished_) return;
  ground_truth_.close();
  std::error_code ec;
  fs::remove_all(partial_, ec);
}

void TesseraRecordingWriter::AddFrame(long index, double timestamp, const cv::Mat& rgb,
                                      const cv::Mat& depth, const cv::Mat& mask,
                                      const std::vector<PersonObservation>& persons) {
  const std::string name = tessera_format::FrameFileName(index);
  // libpng's fast mode: OpenCV's encoder costs more than rendering a synthetic frame.
  if (!rgb.empty()) WritePng(partial_ / "rgb" / name, rgb, kPngLevel);
  WritePng(partial_ / "depth" / name, EncodeDepth(depth, 1000.0), kPngLevel);
  if (!mask.empty()) WritePng(partial_ / "masks" / name, mask, kPngLevel);
  json observed = json::array();
  for (const auto& p : persons) observed.push_back(ObservationJson(header_, p));
  ground_truth_ << json{{"frame", index}, {"timestamp", timestamp}, {"persons", observed}}.dump()
                << "\n";
  if (!ground_truth_)
    throw InputError(partial_ / "ground_truth.jsonl", "cannot write (disk full?)");
}

void TesseraRecordingWriter::Finish() {
  ground_truth_.close();
  if (!ground_truth_)
    throw InputError(partial_ / "ground_truth.jsonl", "cannot write (disk full?)");
  // A folder left empty would tell the reader that every frame has such files.
  std::error_code ec;
  for (const char* sub : {"rgb", "masks"}) {
    if (fs::is_empty(partial_ / sub, ec)) fs::remove(partial_ / sub, ec);
  }
  WriteTextFile(partial_ / "recording.json", HeaderJson(header_).dump(2) + "\n");
  fs::rename(partial_, folder_);
  finished_ = true;
}

}  // namespace tessera
