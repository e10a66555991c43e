#include "io/synth/synth_output.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "core/labels/label_rule.h"
#include "core/util/error.h"
#include "io/files/output_file.h"
#include "io/pcd/pcd_file.h"

namespace tessera {
namespace fs = std::filesystem;
namespace {

const char* SexName(synth::Sex sex) { return sex == synth::Sex::kMale ? "male" : "female"; }

const char* HairName(synth::HairStyle style) {
  switch (style) {
    case synth::HairStyle::kBald:
      return "bald";
    case synth::HairStyle::kShort:
      return "short";
    case synth::HairStyle::kMedium:
      return "medium";
    case synth::HairStyle::kLong:
      return "long";
    case synth::HairStyle::kPonytail:
      return "ponytail";
  }
  return "unknown";
}

const char* LowerName(synth::LowerGarment lower) {
  switch (lower) {
    case synth::LowerGarment::kLongTrousers:
      return "long_trousers";
    case synth::LowerGarment::kThreeQuarterTrousers:
      return "three_quarter_trousers";
    case synth::LowerGarment::kShorts:
      return "shorts";
    case synth::LowerGarment::kSkirt:
      return "skirt";
    case synth::LowerGarment::kLongSkirt:
      return "long_skirt";
  }
  return "unknown";
}

const char* OuterName(synth::OuterLayer outer) {
  switch (outer) {
    case synth::OuterLayer::kNone:
      return "none";
    case synth::OuterLayer::kJacket:
      return "jacket";
    case synth::OuterLayer::kCardigan:
      return "cardigan";
  }
  return "unknown";
}

const char* PatternName(synth::Pattern pattern) {
  switch (pattern) {
    case synth::Pattern::kPlain:
      return "plain";
    case synth::Pattern::kHorizontalStripes:
      return "horizontal_stripes";
    case synth::Pattern::kVerticalStripes:
      return "vertical_stripes";
    case synth::Pattern::kChecks:
      return "checks";
    case synth::Pattern::kPrint:
      return "print";
    case synth::Pattern::kBlocks:
      return "blocks";
  }
  return "unknown";
}

// Albedo is linear; the file shows what a viewer would call the colour (sRGB, #rrggbb).
std::string SrgbHex(const Eigen::Vector3f& linear) {
  char text[8];
  int c[3];
  for (int i = 0; i < 3; ++i) {
    const double l = std::clamp(static_cast<double>(linear[i]), 0.0, 1.0);
    const double s = l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055;
    c[i] = static_cast<int>(std::lround(s * 255.0));
  }
  std::snprintf(text, sizeof(text), "#%02x%02x%02x", c[0], c[1], c[2]);
  return text;
}

nlohmann::json PersonJson(const synth::PersonSpec& p) {
  const synth::Appearance& a = p.appearance;
  nlohmann::json body = {{"stature", p.shape.stature},
                         {"shoulder_width", p.shape.shoulder_width},
                         {"hip_width", p.shape.hip_width},
                         {"chest_depth", p.shape.chest_depth},
                         {"chest_circumference", p.shape.chest_circumference},
                         {"waist_circumference", p.shape.waist_circumference}};
  const nlohmann::json stance = {{"feet_apart", p.stance.feet_apart},
                                 {"toe_out_deg", p.stance.toe_out * 180.0 / std::numbers::pi}};
  nlohmann::json look = {{"hair_style", HairName(a.hair_style)},
                         {"hair_length", a.hair_length},
                         {"sleeve_length", a.sleeve_length},
                         {"lower", LowerName(a.lower)},
                         {"trouser_length", a.trouser_length},
                         {"outer", OuterName(a.outer_layer)},
                         {"glasses", a.glasses},
                         {"hat", a.hat},
                         {"colours",
                          {{"skin", SrgbHex(a.skin.albedo)},
                           {"hair", SrgbHex(a.hair.albedo)},
                           {"top", SrgbHex(a.top.albedo)},
                           {"bottom", SrgbHex(a.bottom.albedo)},
                           {"outer", SrgbHex(a.outer.albedo)},
                           {"shoes", SrgbHex(a.shoes.albedo)}}},
                         {"patterns",
                          {{"top", PatternName(a.top.pattern.kind)},
                           {"bottom", PatternName(a.bottom.pattern.kind)},
                           {"outer", PatternName(a.outer.pattern.kind)}}},
                         {"hair_ir_reflectance", a.hair.ir_reflectance}};
  return {{"code", p.code},
          {"subject", p.subject},
          {"sex", SexName(p.sex)},
          {"age", p.age},
          {"body", body},
          {"stance", stance},
          {"appearance", look},
          {"attributes", p.attributes},
          {"ambiguous", p.ambiguous}};
}

std::string PersonFolderName(int number) {
  char name[32];
  std::snprintf(name, sizeof(name), "person_%03d", number);
  return name;
}

std::string PoseValue(const std::optional<double>& value) {
  if (!value || !std::isfinite(*value)) return "NaN";
  char text[32];
  std::snprintf(text, sizeof(text), "%.6f", *value);
  return text;
}

int Attribute(const std::map<std::string, int>& attributes, const std::string& name) {
  const auto it = attributes.find(name);
  return it == attributes.end() ? 0 : it->second;
}

// One line of groundtruth.txt in the real file's column order.
// One line of groundtruth.txt in the 12 columns of the real file; absent attributes are 0.
std::string GroundtruthLine(int id, const std::map<std::string, int>& labels, int age, bool glasses,
                            bool hat) {
  std::ostringstream line;
  line << id << '\t' << (Attribute(labels, "gender") == 1 ? "male" : "female") << '\t' << age
       << "   0   " << (glasses ? 1 : 0) << "   " << Attribute(labels, "jacket") << "   "
       << (hat ? 1 : 0) << "   0   0   " << Attribute(labels, "long_sleeves") << "   "
       << Attribute(labels, "long_hair") << "   " << Attribute(labels, "long_trousers") << '\n';
  return line.str();
}

std::string GroundtruthLine(int id, const synth::PersonSpec& p,
                            const std::map<std::string, int>& labels) {
  return GroundtruthLine(id, labels, p.age, p.appearance.glasses, p.appearance.hat);
}

constexpr const char* kGroundtruthHeader =
    "# id\n#   gender\n#           age\n#                unused\n#                    has_glasses\n"
    "#                        has_jacket\n#                            has_hat\n"
    "#                                unused\n#                                    unused\n"
    "#                                        has_long_sleeves\n"
    "#                                            has_long_hair\n"
    "#                                                has_long_trousers\n";

}  // namespace

void WritePersonsJson(const fs::path& path, const std::vector<synth::PersonSpec>& persons) {
  nlohmann::json list = nlohmann::json::array();
  for (const synth::PersonSpec& p : persons) list.push_back(PersonJson(p));
  WriteTextFile(path, nlohmann::json{{"persons", list}}.dump(2) + "\n");
}

void WriteVotesCsv(const fs::path& path, const std::vector<synth::SimulatedVote>& votes) {
  std::string text = "annotator,person,attribute,value\n";
  for (const synth::SimulatedVote& v : votes) {
    text += v.annotator + ',' + v.person + ',' + v.attribute + ',' + v.value + '\n';
  }
  WriteTextFile(path, text);
}

PersonLabels MajorityLabels(const std::vector<synth::PersonSpec>& persons,
                            const std::vector<synth::SimulatedVote>& votes) {
  std::map<std::string, std::map<std::string, std::pair<int, int>>> counts;  // yes, no
  for (const synth::SimulatedVote& v : votes) {
    auto& c = counts[v.person][v.attribute];
    if (v.value == "yes") ++c.first;
    if (v.value == "no") ++c.second;
  }
  PersonLabels labels;
  for (const synth::PersonSpec& p : persons) {
    for (const auto& [attribute, truth] : p.attributes) {
      const auto [yes, no] = counts[p.code][attribute];
      const int label = MajorityLabel(yes, no);
      labels[p.code][attribute] = label < 0 ? truth : label;  // settled by looking, as adjudicated
    }
  }
  return labels;
}

SrlLayoutWriter::SrlLayoutWriter(fs::path root) : root_(std::move(root)) {
  MakeFolders(root_ / "kinect2" / "clouds");
}

void SrlLayoutWriter::AddCrop(int person_number, int sequence, int frame, const PointCloud& crop,
                              const CropPose& pose) const {
  const std::string person = PersonFolderName(person_number);
  const fs::path folder = root_ / "kinect2" / "clouds" / person;
  MakeFolders(folder);
  const std::string stem = person + "_" + std::to_string(sequence) + "_" + std::to_string(frame);
  WritePcd(folder / (stem + "_cloud.pcd"), crop, PcdEncoding::kBinary);
  WriteTextFile(folder / (stem + "_pose.txt"),
                "position_x " + PoseValue(pose.position_x) + "\nposition_y " +
                    PoseValue(pose.position_y) + "\nvelocity_x " + PoseValue(pose.velocity_x) +
                    "\nvelocity_y " + PoseValue(pose.velocity_y) + "\ntheta_deg " +
                    PoseValue(pose.theta_deg) + "\nsensor_distance " +
                    PoseValue(pose.sensor_distance) + "\n");
}

void SrlLayoutWriter::WriteGroundtruth(const std::vector<synth::PersonSpec>& persons,
                                       const PersonLabels& labels) const {
  std::string majority = kGroundtruthHeader;
  std::string truth =
      "# the true attributes of the synthetic persons (groundtruth.txt holds the\n"
      "# majority of the simulated annotators' votes, as the real file does)\n";
  truth += kGroundtruthHeader;
  for (size_t i = 0; i < persons.size(); ++i) {
    const int id = static_cast<int>(i) + 1;
    const auto it = labels.find(persons[i].code);
    majority +=
        GroundtruthLine(id, persons[i], it == labels.end() ? persons[i].attributes : it->second);
    truth += GroundtruthLine(id, persons[i], persons[i].attributes);
  }
  WriteTextFile(root_ / "groundtruth.txt", majority);
  WriteTextFile(root_ / "groundtruth_true.txt", truth);
}

void SrlLayoutWriter::WriteGroundtruth(const std::vector<SrlGroundtruthRow>& rows) const {
  std::string text = kGroundtruthHeader;
  for (const SrlGroundtruthRow& row : rows)
    text += GroundtruthLine(row.number, row.labels, row.age, false, false);
  WriteTextFile(root_ / "groundtruth.txt", text);
}

}  // namespace tessera
