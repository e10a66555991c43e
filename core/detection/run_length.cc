#include "core/detection/run_length.h"

#include <cstring>
#include <stdexcept>

namespace tessera::detection {
namespace {

void PutVarint(std::vector<uint8_t>& out, uint64_t value) {
  while (value >= 0x80) {
    out.push_back(static_cast<uint8_t>(value | 0x80));
    value >>= 7;
  }
  out.push_back(static_cast<uint8_t>(value));
}

uint64_t GetVarint(const std::vector<uint8_t>& in, size_t& pos) {
  uint64_t value = 0;
  for (int shift = 0; shift < 64; shift += 7) {
    if (pos >= in.size()) throw std::invalid_argument("run-length mask: truncated");
    const uint8_t byte = in[pos++];
    value |= static_cast<uint64_t>(byte & 0x7f) << shift;
    if ((byte & 0x80) == 0) return value;
  }
  throw std::invalid_argument("run-length mask: a number is too long");
}

// The first pixel from `p` on that is not `set` (set = non-0), or `end`: a silhouette's rows are
// a few long runs, found a word at a time rather than a pixel at a time.
const uint8_t* RunEnd(const uint8_t* p, const uint8_t* end, bool set) {
  if (set) {
    const void* zero = std::memchr(p, 0, static_cast<size_t>(end - p));
    return zero ? static_cast<const uint8_t*>(zero) : end;
  }
  for (uint64_t word = 0; end - p >= 8; p += 8) {
    std::memcpy(&word, p, 8);
    if (word != 0) break;
  }
  while (p < end && *p == 0) ++p;
  return p;
}

}  // namespace

std::vector<uint8_t> EncodeRunLength(const cv::Mat& mask) {
  return EncodeRunLength(mask, mask.size(), cv::Point(0, 0));
}

std::vector<uint8_t> EncodeRunLength(const cv::Mat& box_mask, const cv::Size& image,
                                     const cv::Point& origin) {
  if (box_mask.type() != CV_8UC1)
    throw std::invalid_argument("EncodeRunLength: mask is not CV_8UC1");
  const cv::Rect r = cv::Rect(origin, box_mask.size()) & cv::Rect(cv::Point(0, 0), image);
  std::vector<uint8_t> out;
  PutVarint(out, static_cast<uint64_t>(image.width));
  PutVarint(out, static_cast<uint64_t>(image.height));
  bool set = false;
  // The pixels before the box's first row and left of its first column are all 0.
  uint64_t run = static_cast<uint64_t>(r.y) * static_cast<uint64_t>(image.width);
  const auto outside = static_cast<uint64_t>(image.width - r.width);  // per row, right + left
  run += static_cast<uint64_t>(r.x);
  for (int v = r.y; v < r.y + r.height; ++v) {
    const uint8_t* p = box_mask.ptr<uint8_t>(v - origin.y) + (r.x - origin.x);
    const uint8_t* const end = p + r.width;
    while (true) {
      const uint8_t* q = RunEnd(p, end, set);
      run += static_cast<uint64_t>(q - p);
      if (q == end) break;
      PutVarint(out, run);
      set = !set;
      run = 0;
      p = q;
    }
    if (v + 1 == r.y + r.height || outside == 0) continue;
    // Zeros to the next row's first box pixel: a run of set pixels ends here.
    if (set) {
      PutVarint(out, run);
      set = false;
      run = 0;
    }
    run += outside;
  }
  if (set) PutVarint(out, run);
  return out;
}

cv::Mat DecodeRunLength(const std::vector<uint8_t>& encoded) {
  size_t pos = 0;
  const uint64_t width = GetVarint(encoded, pos);
  const uint64_t height = GetVarint(encoded, pos);
  if (width == 0 || height == 0 || width > 65535 || height > 65535)
    throw std::invalid_argument("run-length mask: bad image size");
  cv::Mat mask(static_cast<int>(height), static_cast<int>(width), CV_8UC1, cv::Scalar(0));
  const uint64_t total = width * height;
  uint64_t at = 0;
  bool set = false;
  uint8_t* data = mask.ptr<uint8_t>(0);
  while (pos < encoded.size()) {
    const uint64_t run = GetVarint(encoded, pos);
    if (run > total - at) throw std::invalid_argument("run-length mask: runs beyond the image");
    if (set) std::fill(data + at, data + at + run, uint8_t{255});
    at += run;
    set = !set;
  }
  return mask;
}

}  // namespace tessera::detection
