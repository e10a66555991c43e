#include "io/pcl/cloud_formats.h"

#include <cctype>
#include <charconv>
#include <chrono>
#include <fstream>
#include <sstream>

#include "core/geometry/backprojection.h"
#include "core/util/error.h"
#include "io/pcd/pcd_file.h"

namespace tessera::cloud_formats {
namespace {

namespace fs = std::filesystem;

bool AllDigits(std::string_view text) {
  if (text.empty()) return false;
  for (const char c : text) {
    if (std::isdigit(static_cast<unsigned char>(c)) == 0) return false;
  }
  return true;
}

int Digits(std::string_view text) {
  int value = 0;
  std::from_chars(text.data(), text.data() + text.size(), value);
  return value;
}

std::string ReadSmallFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot be opened");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The text between <section> and </section>, or the whole document when there is no such section.
std::string_view Section(std::string_view xml, const std::string& name) {
  const size_t begin = xml.find("<" + name + ">");
  const size_t end = xml.find("</" + name + ">");
  if (begin == std::string_view::npos || end == std::string_view::npos || end < begin) return xml;
  return xml.substr(begin, end - begin);
}

// A tiny reader for the flat <tag>number</tag> files PCL's grabber writes; no XML library needed.
std::optional<double> TagValue(std::string_view xml, const std::string& tag) {
  const std::string open = "<" + tag + ">";
  const size_t begin = xml.find(open);
  if (begin == std::string_view::npos) return std::nullopt;
  const size_t start = begin + open.size();
  const size_t end = xml.find('<', start);
  std::string_view text = xml.substr(start, end == std::string_view::npos ? 0 : end - start);
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front())) != 0) {
    text.remove_prefix(1);
  }
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())) != 0) {
    text.remove_suffix(1);
  }
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size()) return std::nullopt;
  return value;
}

double RequiredTag(const fs::path& path, std::string_view xml, const std::string& tag) {
  const auto value = TagValue(xml, tag);
  if (!value || !(*value > 0.0)) throw InputError(path, "no valid <" + tag + "> in <depth>");
  return *value;
}

Intrinsics WithSize(Intrinsics intrinsics, int width, int height) {
  if (intrinsics.width <= 0) intrinsics.width = width;
  if (intrinsics.height <= 0) intrinsics.height = height;
  return intrinsics;
}

}  // namespace

std::optional<double> ParseGrabberStamp(std::string_view stamp) {
  // YYYYMMDDTHHMMSS, then an optional fraction of a second.
  if (stamp.size() < 15 || stamp[8] != 'T') return std::nullopt;
  const std::string_view date = stamp.substr(0, 8);
  const std::string_view time = stamp.substr(9, 6);
  const std::string_view rest = stamp.substr(15);
  if (!AllDigits(date) || !AllDigits(time)) return std::nullopt;
  if (!rest.empty() && (rest[0] != '.' || !AllDigits(rest.substr(1)))) return std::nullopt;
  using namespace std::chrono;
  const year_month_day day{year{Digits(date.substr(0, 4))},
                           month{static_cast<unsigned>(Digits(date.substr(4, 2)))},
                           std::chrono::day{static_cast<unsigned>(Digits(date.substr(6, 2)))}};
  const int h = Digits(time.substr(0, 2));
  const int m = Digits(time.substr(2, 2));
  const int s = Digits(time.substr(4, 2));
  if (!day.ok() || h > 23 || m > 59 || s > 60) return std::nullopt;
  double fraction = 0.0;
  if (rest.size() > 1) {
    const std::string text = "0" + std::string(rest);  // "0.814212"
    std::from_chars(text.data(), text.data() + text.size(), fraction);
  }
  const auto days = sys_days{day}.time_since_epoch().count();
  return static_cast<double>(days) * 86400.0 + h * 3600.0 + m * 60.0 + s + fraction;
}

std::string StampOfFileName(const std::string& file_name) {
  constexpr std::string_view kPrefix = "frame_";
  if (file_name.rfind(kPrefix, 0) != 0) return {};
  std::string stem = fs::path(file_name).stem().string().substr(kPrefix.size());
  for (const char* suffix : {"_depth", "_rgb"}) {
    const std::string_view s = suffix;
    if (stem.size() > s.size() && stem.compare(stem.size() - s.size(), s.size(), s) == 0) {
      stem.resize(stem.size() - s.size());
    }
  }
  return ParseGrabberStamp(stem) ? stem : std::string();
}

GrabberXml ReadGrabberXml(const fs::path& path) {
  const std::string text = ReadSmallFile(path);
  const std::string_view depth = Section(text, "depth");
  GrabberXml xml;
  xml.fx = RequiredTag(path, depth, "focal_length_x");
  xml.fy = RequiredTag(path, depth, "focal_length_y");
  xml.cx = RequiredTag(path, depth, "principal_point_x");
  xml.cy = RequiredTag(path, depth, "principal_point_y");
  if (const auto factor = TagValue(depth, "z_multiplication_factor")) {
    if (!(*factor > 0.0)) throw InputError(path, "z_multiplication_factor must be positive");
    xml.depth_scale = *factor;
  }
  return xml;
}

Intrinsics ResolveIntrinsics(const IntrinsicsSources& sources, std::vector<std::string>& warnings) {
  if (sources.options != nullptr && sources.options->intrinsics) {
    return WithSize(*sources.options->intrinsics, sources.width, sources.height);
  }
  if (!sources.xml.empty()) {
    const GrabberXml xml = ReadGrabberXml(sources.xml);
    return Intrinsics{sources.width, sources.height, xml.fx, xml.fy, xml.cx, xml.cy};
  }
  if (!sources.first_cloud.empty()) {
    if (const auto fitted = EstimateIntrinsics(ReadPcd(sources.first_cloud))) return *fitted;
  }
  warnings.push_back(
      "no intrinsics in the recording: using the Kinect v1 default (fx = fy = 525 "
      "at 640 pixels, centre pixel); pass the intrinsics explicitly if they are known");
  return KinectV1Intrinsics(sources.width, sources.height);
}

}  // namespace tessera::cloud_formats
