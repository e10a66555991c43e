#include "io/pcl/srl_files.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "core/util/error.h"
#include "io/readers/reader_util.h"

namespace tessera::srl {
namespace {

namespace fs = std::filesystem;

using Tokens = std::vector<std::string>;

std::ifstream Open(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot be opened");
  return in;
}

Tokens Split(const std::string& line) {
  Tokens tokens;
  std::istringstream in(line);
  for (std::string token; in >> token;) tokens.push_back(token);
  return tokens;
}

[[noreturn]] void Fail(const fs::path& path, int line, const std::string& what) {
  throw InputError(readers::LineWhere(path, line), what);  // file:N, as every reader says it
}

// NaN (in any case, as C and Python print it) is an unknown value.
std::optional<double> ParseValue(const fs::path& path, int line, const std::string& token) {
  std::string lower = token;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lower == "nan" || lower == "-nan") return std::nullopt;
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec != std::errc() || ptr != token.data() + token.size() || !std::isfinite(value)) {
    Fail(path, line, "'" + token + "' is not a number");
  }
  return value;
}

int ParseFlag(const fs::path& path, int line, const std::string& column, const std::string& token) {
  if (token == "0") return 0;
  if (token == "1") return 1;
  Fail(path, line, column + " is '" + token + "', not 0 or 1");
}

int ParseId(const fs::path& path, int line, const std::string& token) {
  int id = 0;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), id);
  if (ec != std::errc() || ptr != token.data() + token.size() || id < 0) {
    Fail(path, line, "id '" + token + "' is not a non-negative integer");
  }
  return id;
}

// groundtruth.txt columns that Tessera keeps, by index, with Tessera's attribute names.
constexpr std::array<std::pair<size_t, const char*>, 6> kFlagColumns = {{{5, "jacket"},
                                                                         {9, "long_sleeves"},
                                                                         {10, "long_hair"},
                                                                         {11, "long_trousers"},
                                                                         {4, "glasses"},
                                                                         {6, "hat"}}};
constexpr size_t kGroundtruthColumns = 12;

GroundtruthRow ParseGroundtruthRow(const fs::path& path, int line, const Tokens& tokens) {
  if (tokens.size() != kGroundtruthColumns) {
    Fail(path, line,
         "has " + std::to_string(tokens.size()) + " columns, expected " +
             std::to_string(kGroundtruthColumns));
  }
  GroundtruthRow row;
  row.id = ParseId(path, line, tokens[0]);
  if (tokens[1] != "male" && tokens[1] != "female") {
    Fail(path, line, "gender is '" + tokens[1] + "', not male or female");
  }
  row.attributes.emplace_back("gender", tokens[1] == "male" ? 1 : 0);
  for (const auto& [column, name] : kFlagColumns) {
    row.attributes.emplace_back(name, ParseFlag(path, line, name, tokens[column]));
  }
  return row;
}

}  // namespace

std::optional<CloudName> ParseCloudName(const std::string& file_name) {
  // No file name is longer (NAME_MAX), and std::regex recurses per character matched.
  if (file_name.size() > 255) return std::nullopt;
  static const std::regex kPattern(R"(person_(\d+)_(\d+)_(\d+)_cloud\.pcd)");
  std::smatch match;
  if (!std::regex_match(file_name, match, kPattern)) return std::nullopt;
  try {
    return CloudName{std::stoi(match[1]), std::stoi(match[2]), std::stoi(match[3])};
  } catch (const std::out_of_range&) {
    return std::nullopt;
  }
}

std::string PersonCode(int person) {
  char code[32];
  std::snprintf(code, sizeof(code), "person_%03d", person);
  return code;
}

CropPose ReadPose(const fs::path& path) {
  std::ifstream in = Open(path);
  CropPose pose;
  const std::map<std::string, std::optional<double>*> slots = {
      {"position_x", &pose.position_x}, {"position_y", &pose.position_y},
      {"velocity_x", &pose.velocity_x}, {"velocity_y", &pose.velocity_y},
      {"theta_deg", &pose.theta_deg},   {"sensor_distance", &pose.sensor_distance}};
  std::set<std::string> seen;
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    const Tokens tokens = Split(line);
    if (tokens.empty()) continue;
    const auto slot = slots.find(tokens[0]);
    if (tokens.size() != 2 || slot == slots.end()) {
      Fail(path, number,
           "expected '<name> <value>' with name one of position_x, position_y, "
           "velocity_x, velocity_y, theta_deg, sensor_distance");
    }
    if (!seen.insert(tokens[0]).second) Fail(path, number, tokens[0] + " appears twice");
    *slot->second = ParseValue(path, number, tokens[1]);
  }
  if (seen.size() != slots.size()) {
    throw InputError(path, "has " + std::to_string(seen.size()) + " of the 6 pose values");
  }
  return pose;
}

std::vector<GroundtruthRow> ReadGroundtruth(const fs::path& path) {
  std::ifstream in = Open(path);
  std::vector<GroundtruthRow> rows;
  std::set<int> ids;
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    const Tokens tokens = Split(line.substr(0, line.find('#')));
    if (tokens.empty()) continue;
    GroundtruthRow row = ParseGroundtruthRow(path, number, tokens);
    if (!ids.insert(row.id).second) Fail(path, number, "id " + tokens[0] + " appears twice");
    rows.push_back(std::move(row));
  }
  if (rows.empty()) throw InputError(path, "holds no persons");
  return rows;
}

}  // namespace tessera::srl
