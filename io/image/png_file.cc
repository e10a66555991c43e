#include "io/image/png_file.h"

#include <png.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include "core/util/error.h"
#include "io/image/image_header.h"

namespace tessera {
namespace {

struct PngErrorState {
  char message[256] = {};
};

void OnPngError(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngErrorState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof state->message, "%s", message);
  png_longjmp(png, 1);
}

// libpng warns about harmless ancillary chunks; the image is still good, and stderr stays clean.
void OnPngWarning(png_structp /*png*/, png_const_charp /*message*/) {}

// libpng reports errors by longjmp, which skips destructors: the functions that call into it
// (Begin, ReadRows) hold only plain C data, and everything with a destructor lives in the callers.
struct PngReader {
  png_structp png = nullptr;
  png_infop info = nullptr;
  PngErrorState state;

  ~PngReader() {
    if (png != nullptr) png_destroy_read_struct(&png, info != nullptr ? &info : nullptr, nullptr);
  }
};

int ChannelsOf(png_structp png, png_infop info) {
  // Palette images decode to colour; what matters to the checks is what a decoder hands back.
  if (png_get_color_type(png, info) == PNG_COLOR_TYPE_PALETTE) return 3;
  return png_get_channels(png, info);
}

bool Begin(std::FILE* file, PngReader& reader, ImageHeader& header, bool decode) {
  reader.png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, &reader.state, OnPngError, OnPngWarning);
  if (reader.png == nullptr) return false;
  reader.info = png_create_info_struct(reader.png);
  if (reader.info == nullptr) return false;
  if (setjmp(png_jmpbuf(reader.png))) return false;
  png_init_io(reader.png, file);
  png_set_sig_bytes(reader.png, 8);
  png_read_info(reader.png, reader.info);
  if (decode) {
    png_set_expand(reader.png);  // palette -> RGB, 1/2/4-bit grey -> 8 bits, tRNS -> alpha
    if (png_get_bit_depth(reader.png, reader.info) == 16)
      png_set_swap(reader.png);  // to host order
    png_read_update_info(reader.png, reader.info);
    header.channels = png_get_channels(reader.png, reader.info);
  } else {
    header.channels = ChannelsOf(reader.png, reader.info);
  }
  header.width = static_cast<int>(png_get_image_width(reader.png, reader.info));
  header.height = static_cast<int>(png_get_image_height(reader.png, reader.info));
  header.bit_depth = png_get_bit_depth(reader.png, reader.info);
  return true;
}

bool ReadRows(PngReader& reader, png_bytepp rows) {
  if (setjmp(png_jmpbuf(reader.png))) return false;
  png_read_image(reader.png, rows);
  png_read_end(reader.png, nullptr);
  return true;
}

struct FileCloser {
  void operator()(std::FILE* file) const { std::fclose(file); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

File OpenPng(const std::filesystem::path& path) {
  File file(std::fopen(path.c_str(), "rb"));
  if (!file) {
    const int error = errno;
    throw InputError(path, error == ENOENT ? std::string("file is missing")
                                           : "cannot open: " + std::string(std::strerror(error)));
  }
  png_byte signature[8] = {};
  if (std::fread(signature, 1, sizeof signature, file.get()) != sizeof signature ||
      png_sig_cmp(signature, 0, sizeof signature) != 0) {
    throw InputError(path, "not a PNG file");
  }
  return file;
}

std::string Reason(const PngErrorState& state) {
  return state.message[0] != '\0' ? ": " + std::string(state.message) : "";
}

std::string Reason(const PngReader& reader) { return Reason(reader.state); }

struct PngWriter {
  png_structp png = nullptr;
  png_infop info = nullptr;
  PngErrorState state;

  ~PngWriter() {
    if (png != nullptr) png_destroy_write_struct(&png, info != nullptr ? &info : nullptr);
  }
};

struct PngLayout {
  int width = 0;
  int height = 0;
  int bit_depth = 8;
  int colour_type = PNG_COLOR_TYPE_GRAY;
  int filter = PNG_FILTER_SUB;
  int level = 1;
  int strategy = Z_DEFAULT_STRATEGY;
};

// Like the reader: only plain C data lives here, as libpng's longjmp skips destructors.
bool WriteRows(std::FILE* file, PngWriter& writer, const PngLayout& layout, png_bytepp rows) {
  writer.png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, &writer.state, OnPngError, OnPngWarning);
  if (writer.png == nullptr) return false;
  writer.info = png_create_info_struct(writer.png);
  if (writer.info == nullptr) return false;
  if (setjmp(png_jmpbuf(writer.png))) return false;
  png_init_io(writer.png, file);
  png_set_IHDR(writer.png, writer.info, static_cast<png_uint_32>(layout.width),
               static_cast<png_uint_32>(layout.height), layout.bit_depth, layout.colour_type,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_filter(writer.png, PNG_FILTER_TYPE_BASE, layout.filter);
  png_set_compression_level(writer.png, layout.level);
  png_set_compression_strategy(writer.png, layout.strategy);
  png_write_info(writer.png, writer.info);
  if (layout.bit_depth == 16) png_set_swap(writer.png);  // from host order
  png_write_image(writer.png, rows);
  png_write_end(writer.png, nullptr);
  return true;
}

PngLayout LayoutOf(const std::filesystem::path& path, const cv::Mat& image, int level) {
  PngLayout layout;
  layout.width = image.cols;
  layout.height = image.rows;
  layout.level = std::clamp(level, 0, 9);
  // Measured on synthetic frames (bench/synth_bench.cc): the left neighbour predicts colour best
  // and the row above depth and masks; sensor noise leaves LZ77 little to match, so level 1 uses
  // run-length matching only, at ~1.7x the speed of zlib's level 1 for the same size.
  layout.filter = PNG_FILTER_UP;
  if (layout.level == 0) layout.filter = PNG_FILTER_NONE;
  if (layout.level == 1) layout.strategy = Z_RLE;
  switch (image.type()) {
    case CV_8UC1:
      break;
    case CV_8UC3:
      layout.colour_type = PNG_COLOR_TYPE_RGB;
      if (layout.level > 0) layout.filter = PNG_FILTER_SUB;
      break;
    case CV_16UC1:
      layout.bit_depth = 16;
      break;
    default:
      throw InputError(path, "cannot write a PNG of OpenCV type " + std::to_string(image.type()) +
                                 " (8-bit grey or colour, or 16-bit grey)");
  }
  return layout;
}

}  // namespace

void WritePng(const std::filesystem::path& path, const cv::Mat& image, int compression_level) {
  const PngLayout layout = LayoutOf(path, image, compression_level);
  if (image.empty()) throw InputError(path, "cannot write an empty image");
  File file(std::fopen(path.c_str(), "wb"));
  if (!file) {
    throw InputError(path, "cannot create: " + std::string(std::strerror(errno)));
  }
  std::vector<png_bytep> rows(static_cast<size_t>(image.rows));
  for (int v = 0; v < image.rows; ++v) {
    rows[static_cast<size_t>(v)] = const_cast<png_bytep>(image.ptr<png_byte>(v));
  }
  PngWriter writer;
  if (!WriteRows(file.get(), writer, layout, rows.data())) {
    file.reset();
    std::error_code ignored;
    std::filesystem::remove(path, ignored);  // no truncated PNG left behind
    throw InputError(path, "cannot write PNG" + Reason(writer.state));
  }
  if (std::fclose(file.release()) != 0) {
    throw InputError(path, "cannot write: " + std::string(std::strerror(errno)));
  }
}

ImageHeader ReadPngHeader(const std::filesystem::path& path) {
  const File file = OpenPng(path);
  PngReader reader;
  ImageHeader header;
  if (!Begin(file.get(), reader, header, false)) {
    throw InputError(path, "corrupt PNG header" + Reason(reader));
  }
  return header;
}

cv::Mat ReadPng(const std::filesystem::path& path) {
  const File file = OpenPng(path);
  PngReader reader;
  ImageHeader header;
  if (!Begin(file.get(), reader, header, true)) {
    throw InputError(path, "corrupt PNG header" + Reason(reader));
  }
  const int depth = header.bit_depth == 16 ? CV_16U : CV_8U;
  cv::Mat image(header.height, header.width, CV_MAKETYPE(depth, header.channels));
  std::vector<png_bytep> rows(static_cast<size_t>(header.height));
  for (int v = 0; v < header.height; ++v) rows[static_cast<size_t>(v)] = image.ptr<png_byte>(v);
  if (!ReadRows(reader, rows.data())) {
    throw InputError(path, "corrupt PNG data" + Reason(reader));
  }
  return image;
}

}  // namespace tessera
