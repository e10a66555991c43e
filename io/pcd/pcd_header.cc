#include <algorithm>
#include <array>
#include <charconv>
#include <climits>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "core/util/error.h"
#include "io/pcd/pcd_layout.h"

namespace tessera {
namespace pcd_detail {
namespace {

namespace fs = std::filesystem;

// A header longer than this is not a header: stops reading a large non-PCD file line by line.
constexpr std::uintmax_t kMaxHeaderBytes = 1 << 20;
// PCL keeps widths and heights in 32 bits.
constexpr int64_t kMaxPoints = int64_t{1} << 32;

constexpr std::array<const char*, 10> kKeys = {"VERSION", "FIELDS", "SIZE",      "TYPE",   "COUNT",
                                               "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};

using Tokens = std::vector<std::string>;

Tokens Split(const std::string& line) {
  Tokens tokens;
  std::istringstream in(line);
  for (std::string token; in >> token;) tokens.push_back(token);
  return tokens;
}

// Binary junk in an error message would garble the one-line error.
std::string Printable(const std::string& text) {
  std::string out = text.substr(0, 40);
  for (char& c : out) {
    if (c < 32 || c > 126) c = '?';
  }
  return text.size() > 40 ? out + "..." : out;
}

struct RawHeader {
  std::map<std::string, Tokens> values;  // key -> the tokens after it
  std::uintmax_t data_offset = 0;
};

// PCL's header parser does not stop at DATA: it goes on while lines look like header lines, so a
// second DATA or POINTS line after the first would make PCL read a body other than the one
// checked here (found by fuzzing: a small file PCL then decompressed into 1.7 GB;
// docs/RELIABILITY.md, Fuzzing). Such a file is refused. Binary data right after DATA is read as
// PCL reads it, as text lines: skipped while empty or starting with '#', then the first line that
// is no header line ends the header.
void CheckNoHeaderAfterData(const fs::path& path, std::istream& in) {
  static constexpr std::array<const char*, 11> kPclKeys = {
      "VERSION", "FIELDS", "COLUMNS",   "SIZE",   "TYPE", "COUNT",
      "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
  // Token by token, not line by line: binary data may hold no newline for megabytes.
  for (int c = in.get(); c != std::char_traits<char>::eof(); c = in.get()) {
    if (c == ' ' || c == '\t' || c == '\r' || c == '\n') continue;
    if (c == '#') {
      in.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
      continue;
    }
    std::string token(1, static_cast<char>(c));
    while (token.size() < 16 && (c = in.peek()) != std::char_traits<char>::eof() && c != ' ' &&
           c != '\t' && c != '\r' && c != '\n') {
      token += static_cast<char>(in.get());
    }
    for (const char* key : kPclKeys) {
      if (token.rfind(key, 0) == 0) {
        throw InputError(path, "malformed PCD header: a " + std::string(key) +
                                   " line after DATA (PCL would read it as the header)");
      }
    }
    return;
  }
}

RawHeader ReadRawHeader(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot be opened");
  RawHeader raw;
  std::uintmax_t offset = 0;
  for (std::string line; std::getline(in, line);) {
    offset += line.size() + 1;
    if (offset > kMaxHeaderBytes) throw InputError(path, "not a PCD file (no DATA line)");
    const Tokens tokens = Split(line);
    if (tokens.empty() || tokens[0][0] == '#') continue;
    const std::string& key = tokens[0];
    if (std::find(kKeys.begin(), kKeys.end(), key) == kKeys.end()) {
      throw InputError(path, "not a PCD file (unexpected header line '" + Printable(line) + "')");
    }
    if (raw.values.count(key) != 0) throw InputError(path, "malformed PCD header: two " + key);
    raw.values[key] = Tokens(tokens.begin() + 1, tokens.end());
    if (key == "DATA") {
      raw.data_offset = offset;
      CheckNoHeaderAfterData(path, in);
      return raw;
    }
  }
  throw InputError(path, offset == 0 ? "is empty" : "not a PCD file (no DATA line)");
}

int64_t ParseNumber(const fs::path& path, const std::string& key, const std::string& token) {
  int64_t value = 0;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (ec != std::errc() || ptr != end || value < 0) {
    throw InputError(path, "malformed PCD header: " + key + " value '" + Printable(token) + "'");
  }
  return value;
}

// The value of a single-number key, or `fallback` when the header does not have it.
int64_t SingleNumber(const fs::path& path, const RawHeader& raw, const std::string& key,
                     int64_t fallback) {
  const auto it = raw.values.find(key);
  if (it == raw.values.end()) return fallback;
  if (it->second.size() != 1) throw InputError(path, "malformed PCD header: " + key);
  return ParseNumber(path, key, it->second[0]);
}

const Tokens& PerField(const fs::path& path, const RawHeader& raw, const std::string& key,
                       size_t fields) {
  const auto it = raw.values.find(key);
  if (it == raw.values.end()) throw InputError(path, "malformed PCD header: no " + key);
  if (it->second.size() != fields) {
    throw InputError(path, "malformed PCD header: " + key + " has " +
                               std::to_string(it->second.size()) + " entries for " +
                               std::to_string(fields) + " fields");
  }
  return it->second;
}

std::vector<PcdField> ParseFields(const fs::path& path, const RawHeader& raw) {
  const auto names = raw.values.find("FIELDS");
  if (names == raw.values.end() || names->second.empty()) {
    throw InputError(path, "malformed PCD header: no FIELDS");
  }
  const size_t n = names->second.size();
  const Tokens& sizes = PerField(path, raw, "SIZE", n);
  const Tokens& types = PerField(path, raw, "TYPE", n);
  const Tokens counts =
      raw.values.count("COUNT") != 0 ? PerField(path, raw, "COUNT", n) : Tokens(n, "1");
  std::vector<PcdField> fields(n);
  for (size_t i = 0; i < n; ++i) {
    PcdField& field = fields[i];
    field.name = names->second[i];
    field.size = static_cast<int>(std::min<int64_t>(ParseNumber(path, "SIZE", sizes[i]), 99));
    field.count =
        static_cast<int>(std::min<int64_t>(ParseNumber(path, "COUNT", counts[i]), 1 << 20));
    field.type = types[i].size() == 1 ? types[i][0] : '?';
    const bool size_ok = field.size == 1 || field.size == 2 || field.size == 4 || field.size == 8;
    const bool type_ok = field.type == 'I' || field.type == 'U' ||
                         (field.type == 'F' && (field.size == 4 || field.size == 8));
    if (!size_ok || !type_ok || field.count < 1) {
      throw InputError(path, "malformed PCD header: field " + field.name + " has SIZE " + sizes[i] +
                                 " TYPE " + types[i] + " COUNT " + counts[i]);
    }
  }
  return fields;
}

PcdEncoding ParseEncoding(const fs::path& path, const RawHeader& raw) {
  const Tokens& data = raw.values.at("DATA");
  const std::string name = data.empty() ? "" : data[0];
  if (name == "ascii") return PcdEncoding::kAscii;
  if (name == "binary") return PcdEncoding::kBinary;
  if (name == "binary_compressed") return PcdEncoding::kBinaryCompressed;
  throw InputError(path, "malformed PCD header: unknown DATA '" + Printable(name) + "'");
}

// Fills width, height and points the way PCL does for old headers without WIDTH/HEIGHT.
void ParseSize(const fs::path& path, const RawHeader& raw, PcdHeader& header) {
  const int64_t width = SingleNumber(path, raw, "WIDTH", -1);
  // PCL reads "WIDTH 0 HEIGHT 0" as an empty unorganized cloud.
  const int64_t height =
      std::max<int64_t>(SingleNumber(path, raw, "HEIGHT", 1), width == 0 ? 1 : 0);
  if (width > INT_MAX || height > INT_MAX)
    throw InputError(path, "malformed PCD header: too large");
  const int64_t points = SingleNumber(path, raw, "POINTS", width < 0 ? -1 : width * height);
  if (points < 0) throw InputError(path, "malformed PCD header: neither WIDTH nor POINTS");
  const int64_t w = width < 0 ? points : width;
  if (height == 0 || w > INT_MAX || w * height != points || points > kMaxPoints) {
    throw InputError(path, "malformed PCD header: WIDTH " + std::to_string(w) + " x HEIGHT " +
                               std::to_string(height) + " does not match POINTS " +
                               std::to_string(points));
  }
  header.width = static_cast<int>(w);
  header.height = static_cast<int>(height);
  header.points = points;
}

void CheckFieldsWeNeed(const fs::path& path, const std::vector<PcdField>& fields) {
  for (const char* name : {"x", "y", "z"}) {
    const auto it = std::find_if(fields.begin(), fields.end(),
                                 [&](const PcdField& f) { return f.name == name; });
    if (it == fields.end()) throw InputError(path, "has no x, y, z fields");
    if (it->type != 'F' || it->count != 1) {
      throw InputError(path, std::string("field ") + name + " is not a single float");
    }
  }
  for (const PcdField& f : fields) {
    if ((f.name == "rgb" || f.name == "rgba") && (f.size != 4 || f.count != 1)) {
      throw InputError(path, "field " + f.name + " is not 4 bytes (packed colour)");
    }
  }
}

std::uintmax_t Available(const PcdLayout& layout) {
  return layout.file_size > layout.data_offset ? layout.file_size - layout.data_offset : 0;
}

// PCL maps the file and trusts the header, so a short file must be refused here.
void CheckDataSize(const fs::path& path, const PcdLayout& layout) {
  const std::uintmax_t need =
      static_cast<std::uintmax_t>(layout.header.points) * layout.PointBytes();
  const std::uintmax_t have = Available(layout);
  if (layout.header.encoding == PcdEncoding::kBinary && have < need) {
    throw InputError(path, "truncated: " + std::to_string(layout.header.points) + " points need " +
                               std::to_string(need) + " bytes of data, the file holds " +
                               std::to_string(have));
  }
  if (layout.header.encoding != PcdEncoding::kBinaryCompressed || layout.header.points == 0) return;
  std::array<uint32_t, 2> sizes{};  // compressed, uncompressed
  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(layout.data_offset));
  if (have < sizeof(sizes) || !in.read(reinterpret_cast<char*>(sizes.data()), sizeof(sizes))) {
    throw InputError(path, "truncated: no compressed data after the header");
  }
  if (sizes[1] != need) {
    throw InputError(path, "corrupt: the compressed block holds " + std::to_string(sizes[1]) +
                               " bytes, the header declares " + std::to_string(need));
  }
  // LZF turns at most 3 bytes into 264 (a back reference), so a block that claims more than 88
  // times its size cannot be real; without this, PCL allocates whatever it claims.
  if (static_cast<std::uintmax_t>(sizes[1]) > 88 * static_cast<std::uintmax_t>(sizes[0]) + 264) {
    throw InputError(path, "corrupt: " + std::to_string(sizes[0]) +
                               " compressed bytes cannot hold " + std::to_string(sizes[1]));
  }
  if (have - sizeof(sizes) < sizes[0]) {
    throw InputError(path, "truncated: the compressed block needs " + std::to_string(sizes[0]) +
                               " bytes, the file holds " + std::to_string(have - sizeof(sizes)));
  }
}

}  // namespace

std::uintmax_t PcdLayout::PointBytes() const {
  std::uintmax_t bytes = 0;
  for (const PcdField& f : fields)
    bytes += static_cast<std::uintmax_t>(f.size) * static_cast<std::uintmax_t>(f.count);
  return bytes;
}

PcdLayout ReadPcdLayout(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path, "does not exist or is not a file");
  const RawHeader raw = ReadRawHeader(path);
  PcdLayout layout;
  layout.fields = ParseFields(path, raw);
  for (const PcdField& f : layout.fields) layout.header.fields.push_back(f.name);
  layout.header.encoding = ParseEncoding(path, raw);
  ParseSize(path, raw, layout.header);
  CheckFieldsWeNeed(path, layout.fields);
  layout.data_offset = raw.data_offset;
  layout.file_size = fs::file_size(path, ec);
  if (ec) throw InputError(path, "cannot be read: " + ec.message());
  CheckDataSize(path, layout);
  return layout;
}

}  // namespace pcd_detail

bool PcdHeader::HasColour() const {
  return std::any_of(fields.begin(), fields.end(),
                     [](const std::string& f) { return f == "rgb" || f == "rgba"; });
}

PcdHeader ReadPcdHeader(const std::filesystem::path& path) {
  return pcd_detail::ReadPcdLayout(path).header;
}

}  // namespace tessera
