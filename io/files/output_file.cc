#include "io/files/output_file.h"

#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <system_error>

#include "core/util/error.h"
#include "io/files/temporary_files.h"

namespace tessera {
namespace fs = std::filesystem;

void WriteTextFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw InputError(path, "cannot write (disk full?)");
}

void MakeFolders(const fs::path& folder) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw InputError(folder, "cannot create the folder: " + ec.message());
}

void CheckOutputPath(const fs::path& path) {
  if (path.empty()) throw InputError("output", "no output file given");
  const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    throw InputError(path, "the folder " + folder.string() + " does not exist");
  }
  if (fs::is_directory(path, ec)) throw InputError(path, "is a folder, not a file");
}

void WriteAtomically(const fs::path& path, const std::function<void(const fs::path&)>& write) {
  CheckOutputPath(path);
  RemoveStaleTemporaries(path);
  const fs::path temp = TemporarySibling(path, "partial", path.extension().string());
  try {
    write(temp);
    fs::rename(temp, path);
  } catch (...) {
    std::error_code ec;
    fs::remove(temp, ec);
    throw;
  }
}

cv::Mat EncodeDepth(const cv::Mat& metres, double units_per_metre) {
  cv::Mat out(metres.size(), CV_16UC1);
  for (int v = 0; v < metres.rows; ++v) {
    for (int u = 0; u < metres.cols; ++u) {
      const double z = static_cast<double>(metres.at<float>(v, u));
      const double units = std::isfinite(z) && z > 0.0 ? std::round(z * units_per_metre) : 0.0;
      out.at<uint16_t>(v, u) = units > 65535.0 ? 0 : static_cast<uint16_t>(units);
    }
  }
  return out;
}

void WriteImage(const fs::path& path, const cv::Mat& image) {
  // A new buffer: converting into a header that shares the caller's pixels would swap them too.
  cv::Mat out;
  if (image.type() == CV_8UC3) {
    cv::cvtColor(image, out, cv::COLOR_RGB2BGR);
  } else {
    out = image;
  }
  bool ok = false;
  try {
    ok = cv::imwrite(path.string(), out);
  } catch (const cv::Exception& e) {
    throw InputError(path, std::string("cannot write the image: ") + e.what());
  }
  if (!ok) throw InputError(path, "cannot write the image (unknown extension or no space?)");
}

std::string ReadTextFile(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw InputError(path, std::filesystem::exists(path, error) ? "is not a file" : "no such file");
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) throw InputError(path, "cannot be read");
  return text.str();
}

}  // namespace tessera
