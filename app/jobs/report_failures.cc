// Failure cases (Fig. 6): the most confident wrong test predictions and their crops.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <set>

#include "app/jobs/report_parts.h"
#include "core/evaluation/hog_baseline.h"
#include "core/util/error.h"

namespace tessera::report {
namespace {

namespace fs = std::filesystem;

constexpr int kZoom = 2;  // the 64 x 128 crops are too small to read at their own size
constexpr int kMargin = 8;
constexpr int kCaptionLine = 18;
constexpr double kCaptionScale = 0.45;
const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kInk(35, 35, 35);
const cv::Scalar kWrong(200, 30, 30);

FailureCase CaseOf(const PredictionRow& p, const DatasetContents* contents) {
  FailureCase f;
  f.attribute = p.attribute;
  f.cell = p.cell;
  f.run = p.run;
  f.sample = p.sample;
  f.person = p.person_code;
  f.label = p.label;
  f.predicted = p.predicted;
  f.score = p.score;
  if (contents != nullptr && p.sample >= 0 &&
      static_cast<size_t>(p.sample) < contents->samples.size()) {
    const DatasetSample& s = contents->samples[static_cast<size_t>(p.sample)];
    f.person = s.person;
    f.recording = s.recording;
    f.frame = s.frame;
    f.distance = s.distance;
  }
  return f;
}

bool HasCrop(const DatasetSample& s) {
  return !s.crop_rgb.empty() &&
         (cv::countNonZero(s.crop_mask) > 0 || cv::countNonZero(s.crop_depth) > 0);
}

cv::Mat Zoomed(const cv::Mat& image) {
  cv::Mat out;
  cv::resize(image, out, cv::Size(), kZoom, kZoom, cv::INTER_NEAREST);
  return out;
}

// Depth as HOG sees it (DepthCropTo8Bit: near is bright), coloured; no depth stays black.
cv::Mat DepthImage(const cv::Mat& depth_mm) {
  const cv::Mat grey = DepthCropTo8Bit(depth_mm);
  cv::Mat bgr, rgb;
  cv::applyColorMap(grey, bgr, cv::COLORMAP_TURBO);
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  rgb.setTo(cv::Scalar(0, 0, 0), depth_mm == 0);
  return rgb;
}

std::string Number(const char* prefix, double value, int decimals, const char* suffix) {
  char text[64];
  std::snprintf(text, sizeof text, "%s%.*f%s", prefix, decimals, value, suffix);
  return text;
}

std::vector<std::string> CaptionLines(const FailureCase& f) {
  std::string where = f.frame >= 0 ? "frame " + std::to_string(f.frame) : "frame unknown";
  if (std::isfinite(f.distance)) where += Number("  ", f.distance, 1, " m");
  return {f.attribute + " = " + (f.predicted == 1 ? "yes" : "no"),
          Number("score ", f.score, 2, "") + "  round " + std::to_string(f.run),
          f.person.empty() ? "person unknown" : f.person, where};
}

}  // namespace

Dataset OpenDataset(const Experiment& e) {
  Dataset d;
  const fs::path file = e.row.dataset_file;
  std::error_code ec;
  if (file.empty()) {
    d.note = "The experiment names no dataset file, so the failure sheet has no crops.";
  } else if (!fs::exists(file, ec)) {
    d.note = "The dataset file " + file.string() +
             " is missing, so the failure sheet has no crops and no frames.";
  } else {
    try {
      d.reader.emplace(DatasetReader::Open(file));
    } catch (const InputError& error) {
      d.note = "The dataset file " + file.string() + " cannot be read (" + error.what() +
               "), so the failure sheet has no crops.";
      return d;
    }
    const auto expected = e.results.value("samples", int64_t{-1});
    const auto samples = static_cast<int64_t>(d.reader->size());
    if (expected >= 0 && expected != samples) {
      d.note = "The dataset file " + file.string() + " has " + std::to_string(samples) +
               " samples where the experiment had " + std::to_string(expected) +
               ": it has changed since, so the failure sheet has no crops.";
      d.reader.reset();
    }
  }
  return d;
}

std::vector<FailureCase> RankFailures(const std::vector<PredictionRow>& predictions,
                                      const std::string& cell, size_t limit,
                                      const DatasetContents* contents) {
  std::vector<const PredictionRow*> wrong;
  for (const PredictionRow& p : predictions) {
    if (p.cell == cell && !p.train && p.predicted != p.label) wrong.push_back(&p);
  }
  std::sort(wrong.begin(), wrong.end(), [](const PredictionRow* a, const PredictionRow* b) {
    const double ca = std::abs(a->score), cb = std::abs(b->score);
    if (ca != cb) return ca > cb;
    return a->sample != b->sample ? a->sample < b->sample : a->run < b->run;
  });
  std::vector<FailureCase> cases;
  std::set<int64_t> seen;  // a sample tested in several rounds is one picture
  for (const PredictionRow* p : wrong) {
    if (limit > 0 && cases.size() >= limit) break;
    if (seen.insert(p->sample).second) cases.push_back(CaseOf(*p, contents));
  }
  return cases;
}

cv::Mat FailureTile(const DatasetSample& with_crops, const FailureCase& f) {
  const int crop_w = kCropWidth * kZoom, crop_h = kCropHeight * kZoom;
  const int caption_top = kMargin + crop_h + kMargin;
  cv::Mat tile(caption_top + 4 * kCaptionLine + kMargin, 2 * crop_w + 3 * kMargin, CV_8UC3, kWhite);
  const cv::Rect rgb_box(kMargin, kMargin, crop_w, crop_h);
  const cv::Rect depth_box(2 * kMargin + crop_w, kMargin, crop_w, crop_h);
  if (HasCrop(with_crops)) {
    Zoomed(with_crops.crop_rgb).copyTo(tile(rgb_box));
    Zoomed(DepthImage(with_crops.crop_depth)).copyTo(tile(depth_box));
  } else {
    for (const cv::Rect& box : {rgb_box, depth_box}) {
      tile(box).setTo(cv::Scalar(200, 200, 200));
      cv::putText(tile, "no crop", cv::Point(box.x + 30, box.y + crop_h / 2),
                  cv::FONT_HERSHEY_SIMPLEX, kCaptionScale, kInk, 1, cv::LINE_AA);
    }
  }
  const std::vector<std::string> lines = CaptionLines(f);
  for (size_t i = 0; i < lines.size(); ++i) {
    const int y = caption_top + kCaptionLine * static_cast<int>(i + 1) - 4;
    cv::putText(tile, lines[i], cv::Point(kMargin, y), cv::FONT_HERSHEY_SIMPLEX, kCaptionScale,
                i == 0 ? kWrong : kInk, i == 0 ? 2 : 1, cv::LINE_AA);
  }
  return tile;
}

cv::Mat FailureSheet(const std::vector<cv::Mat>& tiles, const std::string& title) {
  if (tiles.empty()) return {};
  constexpr int kColumns = 6, kTitle = 36;
  const int columns = std::min(kColumns, static_cast<int>(tiles.size()));
  const int rows = (static_cast<int>(tiles.size()) + columns - 1) / columns;
  const int w = tiles.front().cols, h = tiles.front().rows;
  cv::Mat sheet(kTitle + rows * h, columns * w, CV_8UC3, kWhite);
  cv::putText(sheet, title, cv::Point(kMargin, 24), cv::FONT_HERSHEY_SIMPLEX, 0.6, kInk, 2,
              cv::LINE_AA);
  for (size_t i = 0; i < tiles.size(); ++i) {
    const int r = static_cast<int>(i) / columns, c = static_cast<int>(i) % columns;
    tiles[i].copyTo(sheet(cv::Rect(c * w, kTitle + r * h, w, h)));
  }
  return sheet;
}

}  // namespace tessera::report

namespace tessera {

nlohmann::json FailureJson(const FailureCase& f) {
  using nlohmann::json;
  return {{"attribute", f.attribute},
          {"cell", f.cell},
          {"run", f.run},
          {"sample", f.sample},
          {"person", f.person},
          {"recording", f.recording.empty() ? json(nullptr) : json(f.recording)},
          {"frame", f.frame >= 0 ? json(f.frame) : json(nullptr)},
          {"distance", std::isfinite(f.distance) ? json(f.distance) : json(nullptr)},
          {"label", f.label},
          {"predicted", f.predicted},
          {"score", f.score}};
}

}  // namespace tessera
