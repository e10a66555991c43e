// CheckFrameFiles and LoadFrame share their checks: from headers at import (no pixels, so 20,000
// files take a fraction of a second) and again on the decoded pixels at load, with the same
// message for the same fault.
#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

#include "core/geometry/backprojection.h"
#include "core/util/error.h"
#include "io/image/image_header.h"
#include "io/image/png_file.h"
#include "io/pcd/pcd_file.h"
#include "io/readers/recording.h"

namespace tessera {
namespace fs = std::filesystem;
namespace {

struct ImageSize {
  int width = 0;
  int height = 0;
};

std::string SizeText(ImageSize size) {
  return std::to_string(size.width) + "x" + std::to_string(size.height);
}

void CheckDepthFormat(const fs::path& path, int channels, int bit_depth) {
  if (channels == 1 && bit_depth == 8) {
    throw InputError(path, "depth image is 8-bit; depth must be 16-bit (uint16, 0 = missing)");
  }
  if (channels != 1 || bit_depth != 16) {
    throw InputError(path, "depth image has " + std::to_string(channels) + " channel(s) of " +
                               std::to_string(bit_depth) +
                               " bits; depth must be one 16-bit channel (uint16, 0 = missing)");
  }
}

void CheckColourFormat(const fs::path& path, int channels, int bit_depth) {
  if ((channels != 1 && channels != 3 && channels != 4) || (bit_depth != 8 && bit_depth != 16)) {
    throw InputError(path, "RGB image has " + std::to_string(channels) + " channel(s) of " +
                               std::to_string(bit_depth) + " bits; expected 8-bit colour");
  }
}

void CheckMaskFormat(const fs::path& path, int channels, int bit_depth) {
  if (channels != 1 || (bit_depth != 8 && bit_depth != 16)) {
    throw InputError(path, "mask has " + std::to_string(channels) + " channel(s) of " +
                               std::to_string(bit_depth) + " bits; expected one 16-bit channel");
  }
}

void CheckSameSize(const fs::path& path, const char* what, ImageSize size, ImageSize depth) {
  if (size.width != depth.width || size.height != depth.height) {
    throw InputError(path, std::string(what) + " is " + SizeText(size) +
                               " but the frame's depth image is " + SizeText(depth));
  }
}

void CheckIntrinsicsSize(const fs::path& path, ImageSize depth, const FrameSource& source) {
  const auto& k = source.intrinsics;
  if (!k || k->width <= 0 || k->height <= 0) return;
  if (k->width != depth.width || k->height != depth.height) {
    throw InputError(path, "depth is " + SizeText(depth) +
                               " but the recording's intrinsics are for " +
                               SizeText({k->width, k->height}));
  }
}

void RequireFrameData(const FrameSource& source, const FrameEntry& entry) {
  if (entry.depth.empty() && entry.cloud.empty()) {
    throw InputError(source.root, "frame " + std::to_string(entry.index) +
                                      " has neither a depth image nor a cloud");
  }
}

fs::path CloudPath(const FrameSource& source, const FrameEntry& entry) {
  return source.root / entry.cloud;
}

ImageSize CheckCloudHeader(const fs::path& path) {
  const PcdHeader header = ReadPcdHeader(path);
  if (!header.IsOrganized()) {
    throw InputError(path, "is not an organized cloud, so it cannot be a frame");
  }
  return {header.width, header.height};
}

// --- decoding -------------------------------------------------------------------------------

struct DecodedImage {
  cv::Mat pixels;
  bool bgr = false;  // colour channels in OpenCV's B, G, R order (rather than the file's R, G, B)
};

// PNGs through libpng (silent on corrupt files, see png_file.h), TIFFs through OpenCV.
DecodedImage ReadUnchanged(const fs::path& path) {
  if (!IsTiffName(path)) return {ReadPng(path), false};
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path, "file is missing");
  DecodedImage image{cv::Mat(), true};
  try {
    image.pixels = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& error) {
    throw InputError(path, "cannot decode the image: " + error.msg);
  }
  if (image.pixels.empty()) {
    throw InputError(path, "cannot decode the image (corrupt or not an image)");
  }
  return image;
}

int BitsOf(const cv::Mat& image) {
  return image.depth() == CV_16U ? 16 : image.depth() == CV_8U ? 8 : 32;
}

cv::Mat DecodeDepth(const fs::path& path, double depth_scale) {
  const cv::Mat raw = ReadUnchanged(path).pixels;
  CheckDepthFormat(path, raw.channels(), BitsOf(raw));
  cv::Mat depth(raw.size(), CV_32FC1);
  constexpr float kMissing = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < raw.rows; ++v) {
    const auto* in = raw.ptr<uint16_t>(v);
    auto* out = depth.ptr<float>(v);
    for (int u = 0; u < raw.cols; ++u) {
      // In double, so that 5000 TUM units are exactly 1 m.
      out[u] = in[u] == 0 ? kMissing : static_cast<float>(in[u] * depth_scale);
    }
  }
  return depth;
}

// Tessera's colour is R, G, B (docs/design.md); this is the one place where channel order is
// settled.
int ToRgbCode(int channels, bool bgr) {
  switch (channels) {
    case 1:
      return cv::COLOR_GRAY2RGB;
    case 3:
      return bgr ? cv::COLOR_BGR2RGB : -1;
    default:
      return bgr ? cv::COLOR_BGRA2RGB : cv::COLOR_RGBA2RGB;
  }
}

cv::Mat DecodeRgb(const fs::path& path) {
  DecodedImage image = ReadUnchanged(path);
  cv::Mat& raw = image.pixels;
  CheckColourFormat(path, raw.channels(), BitsOf(raw));
  if (raw.depth() == CV_16U) raw.convertTo(raw, CV_8U, 1.0 / 257.0);
  const int code = ToRgbCode(raw.channels(), image.bgr);
  if (code < 0) return raw;
  cv::Mat rgb;
  cv::cvtColor(raw, rgb, code);
  return rgb;
}

cv::Mat DecodeMask(const fs::path& path) {
  cv::Mat raw = ReadUnchanged(path).pixels;
  CheckMaskFormat(path, raw.channels(), BitsOf(raw));
  if (raw.depth() == CV_8U) raw.convertTo(raw, CV_16U);
  return raw;
}

ImageSize SizeOf(const cv::Mat& image) { return {image.cols, image.rows}; }

void LoadFromCloud(const fs::path& path, bool need_rgb, Frame& frame) {
  const PointCloud cloud = ReadPcd(path);
  if (!cloud.IsOrganized())
    throw InputError(path, "is not an organized cloud, so it cannot be a frame");
  frame.depth = DepthOfOrganizedCloud(cloud);
  if (need_rgb) frame.rgb = RgbOfOrganizedCloud(cloud);
}

}  // namespace

void CheckFrameFiles(const FrameSource& source, const FrameEntry& entry) {
  if (source.frames_are_crops) {
    // Person crops (SRL, single unorganized PCDs): clouds with no images.
    if (!entry.cloud.empty()) ReadPcdHeader(CloudPath(source, entry));
    return;
  }
  RequireFrameData(source, entry);
  ImageSize depth;
  fs::path depth_path;
  if (!entry.depth.empty()) {
    depth_path = source.root / entry.depth;
    const ImageHeader header = ReadImageHeader(depth_path);
    CheckDepthFormat(depth_path, header.channels, header.bit_depth);
    depth = {header.width, header.height};
  } else {
    depth_path = CloudPath(source, entry);
    depth = CheckCloudHeader(depth_path);
  }
  CheckIntrinsicsSize(depth_path, depth, source);
  if (!entry.rgb.empty()) {
    const fs::path path = source.root / entry.rgb;
    const ImageHeader header = ReadImageHeader(path);
    CheckColourFormat(path, header.channels, header.bit_depth);
    CheckSameSize(path, "RGB image", {header.width, header.height}, depth);
  }
  if (!entry.mask.empty()) {
    const fs::path path = source.root / entry.mask;
    const ImageHeader header = ReadImageHeader(path);
    CheckMaskFormat(path, header.channels, header.bit_depth);
    CheckSameSize(path, "mask", {header.width, header.height}, depth);
  }
}

cv::Mat LoadRgb(const FrameSource& source, const FrameEntry& entry) {
  if (entry.rgb.empty()) return {};
  return DecodeRgb(source.root / entry.rgb);
}

Frame LoadFrame(const FrameSource& source, const FrameEntry& entry) {
  if (source.frames_are_crops) {
    throw std::invalid_argument("LoadFrame: the recording holds person crops, not frames");
  }
  RequireFrameData(source, entry);
  Frame frame;
  frame.index = entry.index;
  frame.timestamp = entry.timestamp;
  fs::path depth_path;
  if (!entry.depth.empty()) {
    depth_path = source.root / entry.depth;
    frame.depth = DecodeDepth(depth_path, source.depth_scale);
  } else {
    depth_path = CloudPath(source, entry);
    LoadFromCloud(depth_path, entry.rgb.empty(), frame);
  }
  CheckIntrinsicsSize(depth_path, SizeOf(frame.depth), source);
  if (!entry.rgb.empty()) {
    const fs::path path = source.root / entry.rgb;
    frame.rgb = DecodeRgb(path);
    CheckSameSize(path, "RGB image", SizeOf(frame.rgb), SizeOf(frame.depth));
  }
  if (!entry.mask.empty()) {
    const fs::path path = source.root / entry.mask;
    frame.mask = DecodeMask(path);
    CheckSameSize(path, "mask", SizeOf(frame.mask), SizeOf(frame.depth));
  }
  frame.intrinsics = source.intrinsics.value_or(Intrinsics{});
  if (frame.intrinsics.width <= 0 || frame.intrinsics.height <= 0) {
    frame.intrinsics.width = frame.depth.cols;
    frame.intrinsics.height = frame.depth.rows;
  }
  return frame;
}

}  // namespace tessera
