#include "io/synth/synth_config_json.h"

#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "core/util/error.h"

namespace tessera {
namespace {

using json = nlohmann::json;
using synth::SynthConfig;

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string Num(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

bool IsSafeIdentifier(const std::string& text) {
  if (text.empty() || text.size() > 64) return false;
  if (!(std::isalpha(static_cast<unsigned char>(text[0])) || text[0] == '_')) return false;
  for (const char c : text) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  }
  return true;
}

// Characters a person code may contain besides the number (docs/design.md, Persons: codes are used
// in file names and SQL, so nothing that needs quoting).
bool IsSafePrefix(const std::string& text) {
  if (text.size() > 32) return false;
  for (const char c : text) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) {
      return false;
    }
  }
  return true;
}

// One JSON object of the config: knows the keys it allows, so every unknown key is refused where
// it is, and every error names the file and the member path ("population.age.values").
class Section {
 public:
  Section(const json& value, std::string file, std::string path,
          std::initializer_list<const char*> keys)
      : value_(value), file_(std::move(file)), path_(std::move(path)) {
    if (!value_.is_object()) {
      throw InputError(file_, (path_.empty() ? std::string("the content") : "'" + path_ + "'") +
                                  " must be a JSON object");
    }
    const std::set<std::string> allowed(keys.begin(), keys.end());
    for (const auto& item : value_.items()) {
      if (!allowed.count(item.key())) {
        throw InputError(file_, "unknown key '" + Path(item.key()) + "'");
      }
    }
  }

  std::string Path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    throw InputError(file_, "'" + Path(key) + "' " + what);
  }
  bool Has(const char* key) const { return value_.contains(key); }
  const json& At(const char* key) const {
    if (!Has(key)) Fail(key, "is missing");
    return value_.at(key);
  }
  const std::string& file() const { return file_; }

  Section Object(const char* key, std::initializer_list<const char*> keys) const {
    return Section(At(key), file_, Path(key), keys);
  }

  double Number(const char* key, double lo, double hi) const {
    const json& v = At(key);
    if (!v.is_number() || !std::isfinite(v.get<double>())) Fail(key, "must be a number");
    CheckRange(key, v.get<double>(), lo, hi);
    return v.get<double>();
  }
  // A number that must be greater than 0 (rates, focal lengths, means).
  double Positive(const char* key, double hi = kInf) const {
    const double v = Number(key, -kInf, hi);
    if (!(v > 0.0)) Fail(key, "must be greater than 0");
    return v;
  }
  long Integer(const char* key, long lo, long hi) const {
    const json& v = At(key);
    if (!v.is_number_integer()) Fail(key, "must be an integer");
    const long n = v.get<long>();
    CheckRange(key, static_cast<double>(n), static_cast<double>(lo), static_cast<double>(hi));
    return n;
  }
  bool Bool(const char* key) const {
    const json& v = At(key);
    if (!v.is_boolean()) Fail(key, "must be true or false");
    return v.get<bool>();
  }
  std::string String(const char* key) const {
    const json& v = At(key);
    if (!v.is_string()) Fail(key, "must be a string");
    return v.get<std::string>();
  }
  const json& Array(const char* key, size_t min_size) const {
    const json& v = At(key);
    if (!v.is_array()) Fail(key, "must be an array");
    if (v.size() < min_size)
      Fail(key, "must have at least " + std::to_string(min_size) + " element(s)");
    return v;
  }

  // Optional members overwrite `out` (which holds the default) only when present.
  void Read(const char* key, double& out, double lo, double hi) const {
    if (Has(key)) out = Number(key, lo, hi);
  }
  void Read(const char* key, int& out, long lo, long hi) const {
    if (Has(key)) out = static_cast<int>(Integer(key, lo, hi));
  }
  void Read(const char* key, bool& out) const {
    if (Has(key)) out = Bool(key);
  }
  void ReadProbability(const char* key, double& out) const { Read(key, out, 0.0, 1.0); }
  void ReadPositive(const char* key, double& out, double hi = kInf) const {
    if (Has(key)) out = Positive(key, hi);
  }

 private:
  void CheckRange(const char* key, double v, double lo, double hi) const {
    if (v >= lo && v <= hi) return;
    if (hi == kInf) Fail(key, "must be at least " + Num(lo));
    if (lo == -kInf) Fail(key, "must be at most " + Num(hi));
    Fail(key, "must be between " + Num(lo) + " and " + Num(hi));
  }

  const json& value_;
  std::string file_;
  std::string path_;
};

// [min, max] in [lo, hi].
std::pair<double, double> ReadInterval(const Section& s, const char* key, double lo, double hi,
                                       const std::string& unit) {
  const json& v = s.At(key);
  const std::string shape =
      "must be [min, max] with " + Num(lo) + " <= min <= max <= " + Num(hi) + unit;
  if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number()) s.Fail(key, shape);
  const double a = v[0].get<double>();
  const double b = v[1].get<double>();
  if (!(std::isfinite(a) && std::isfinite(b) && lo <= a && a <= b && b <= hi)) s.Fail(key, shape);
  return {a, b};
}

// ---------------------------------------------------------------------------------------------
// population

synth::AttributeTable ReadAttributeTable(const Section& population) {
  const Section s = population.Object("attributes", {"names", "cells"});
  synth::AttributeTable table;
  const json& names = s.Array("names", 1);
  std::set<std::string> seen;
  for (size_t i = 0; i < names.size(); ++i) {
    const std::string key = "names[" + std::to_string(i) + "]";
    if (!names[i].is_string() || !IsSafeIdentifier(names[i].get<std::string>())) {
      s.Fail(key, "must be an identifier (letters, digits, '_', not starting with a digit)");
    }
    if (!seen.insert(names[i].get<std::string>()).second) s.Fail(key, "repeats an attribute name");
    table.attributes.push_back(names[i].get<std::string>());
  }
  const json& cells = s.Array("cells", 1);
  std::set<std::string> patterns;
  double total = 0.0;
  for (size_t i = 0; i < cells.size(); ++i) {
    const Section cell(cells[i], s.file(), s.Path("cells[" + std::to_string(i) + "]"),
                       {"pattern", "count"});
    const std::string pattern = cell.String("pattern");
    if (pattern.size() != table.attributes.size() ||
        pattern.find_first_not_of("01") != std::string::npos) {
      cell.Fail("pattern", "must be " + std::to_string(table.attributes.size()) +
                               " characters '0' or '1', one per name");
    }
    if (!patterns.insert(pattern).second) cell.Fail("pattern", "repeats an earlier cell");
    const double count = cell.Number("count", 0.0, kInf);
    total += count;
    table.cells.push_back({pattern, count});
  }
  if (!(total > 0.0)) s.Fail("cells", "must have counts summing to more than 0");
  return table;
}

synth::Measure ReadMeasure(const Section& sex, const char* key) {
  const Section s = sex.Object(key, {"mean", "sd"});
  synth::Measure m;
  m.mean = s.Positive("mean", 5.0);
  m.sd = s.Number("sd", 0.0, 1.0);
  return m;
}

synth::Anthropometry ReadSex(const Section& anthropometry, const char* key, double correlation) {
  const Section s =
      anthropometry.Object(key, {"stature", "shoulder_width", "hip_width", "chest_depth",
                                 "chest_circumference", "waist_circumference"});
  synth::Anthropometry a;
  a.stature = ReadMeasure(s, "stature");
  a.shoulder_width = ReadMeasure(s, "shoulder_width");
  a.hip_width = ReadMeasure(s, "hip_width");
  a.chest_depth = ReadMeasure(s, "chest_depth");
  a.chest_circumference = ReadMeasure(s, "chest_circumference");
  a.waist_circumference = ReadMeasure(s, "waist_circumference");
  a.stature_correlation = correlation;
  return a;
}

void ReadAnthropometry(const Section& population, synth::PopulationOptions& p) {
  const Section s = population.Object("anthropometry", {"male", "female", "stature_correlation"});
  double correlation = p.male.stature_correlation;
  s.Read("stature_correlation", correlation, 0.0, 1.0);
  p.male = ReadSex(s, "male", correlation);
  p.female = ReadSex(s, "female", correlation);
}

void ReadAmbiguity(const Section& population, synth::Ambiguity& a) {
  if (!population.Has("ambiguity")) return;
  const Section s = population.Object(
      "ambiguity",
      {"medium_hair", "three_quarter_trousers", "three_quarter_sleeves", "cardigan", "long_skirt"});
  s.ReadProbability("medium_hair", a.medium_hair);
  s.ReadProbability("three_quarter_trousers", a.three_quarter_trousers);
  s.ReadProbability("three_quarter_sleeves", a.three_quarter_sleeves);
  s.ReadProbability("cardigan", a.cardigan);
  s.ReadProbability("long_skirt", a.long_skirt);
}

// Weights of a draw: numbers of at least 0 that sum to more than 0 (the age counts, skin tones).
std::vector<double> ReadWeights(const Section& s, const std::string& key, const json& array) {
  std::vector<double> weights;
  double total = 0.0;
  for (size_t i = 0; i < array.size(); ++i) {
    const json& w = array[i];
    if (!w.is_number() || !(w.get<double>() >= 0.0) || !std::isfinite(w.get<double>())) {
      s.Fail(key + "[" + std::to_string(i) + "]", "must be a number of at least 0");
    }
    weights.push_back(w.get<double>());
    total += weights.back();
  }
  if (!(total > 0.0)) s.Fail(key, "must sum to more than 0");
  return weights;
}

void ReadAges(const Section& population, synth::PopulationOptions& p) {
  const Section s = population.Object("age", {"values", "counts"});
  const json& values = s.Array("values", 1);
  const json& counts = s.Array("counts", 1);
  if (counts.size() != values.size()) s.Fail("counts", "must have as many elements as 'values'");
  std::set<int> seen;
  for (size_t i = 0; i < values.size(); ++i) {
    const std::string index = "[" + std::to_string(i) + "]";
    if (!values[i].is_number_integer() || values[i].get<long>() < 0 ||
        values[i].get<long>() > 120) {
      s.Fail("values" + index, "must be a whole number of years between 0 and 120");
    }
    if (!seen.insert(values[i].get<int>()).second) s.Fail("values" + index, "repeats an age");
    p.age_values.push_back(values[i].get<int>());
  }
  p.age_weights = ReadWeights(s, "counts", counts);
}

// Ten weights, one per Monk Skin Tone swatch (population.h).
void ReadSkinTones(const Section& population, synth::PopulationOptions& p) {
  if (!population.Has("skin_tones")) return;
  const json& weights = population.Array("skin_tones", 10);
  if (weights.size() != 10) {
    population.Fail("skin_tones", "must hold 10 weights, one per Monk tone");
  }
  p.skin_tones = ReadWeights(population, "skin_tones", weights);
}

// {female, male} -> array index 0 female, 1 male (population.h).
void ReadPerSex(const Section& population, const char* key, std::array<double, 2>& out) {
  if (!population.Has(key)) return;
  const Section s = population.Object(key, {"female", "male"});
  out[0] = s.Number("female", 0.0, 1.0);
  out[1] = s.Number("male", 0.0, 1.0);
}

synth::PopulationOptions ReadPopulation(const Section& root) {
  const Section s =
      root.Object("population",
                  {"persons", "subjects", "code_prefix", "attributes", "anthropometry", "ambiguity",
                   "age", "glasses", "hat", "skin_tones", "black_hair", "skin_like_clothes"});
  synth::PopulationOptions p;
  p.persons = static_cast<int>(s.Integer("persons", 1, 9999));
  p.subjects = p.persons;
  s.Read("subjects", p.subjects, 1, p.persons);
  if (2 * p.subjects < p.persons) {
    s.Fail("subjects", "must be at least half of 'persons' (a subject is recorded at most twice)");
  }
  if (s.Has("code_prefix")) {
    p.code_prefix = s.String("code_prefix");
    if (!IsSafePrefix(p.code_prefix)) {
      s.Fail("code_prefix", "may hold only letters, digits, '_', '-' and '.' (at most 32)");
    }
  }
  p.table = ReadAttributeTable(s);
  ReadAnthropometry(s, p);
  ReadAmbiguity(s, p.ambiguity);
  ReadAges(s, p);
  ReadPerSex(s, "glasses", p.glasses);
  ReadPerSex(s, "hat", p.hat);
  ReadSkinTones(s, p);
  s.ReadProbability("black_hair", p.black_hair);
  s.ReadProbability("skin_like_clothes", p.skin_like_clothes);
  return p;
}

// ---------------------------------------------------------------------------------------------
// annotators, sensor, mount, sequences, home

synth::AnnotatorOptions ReadAnnotators(const Section& root) {
  synth::AnnotatorOptions a;
  if (!root.Has("annotators")) return a;
  const Section s = root.Object("annotators", {"names", "clear_error", "clear_unsure",
                                               "ambiguous_error", "ambiguous_unsure"});
  if (s.Has("names")) {
    const json& names = s.Array("names", 1);
    a.names.clear();
    std::set<std::string> seen;
    for (size_t i = 0; i < names.size(); ++i) {
      const std::string key = "names[" + std::to_string(i) + "]";
      if (!names[i].is_string() || names[i].get<std::string>().empty()) {
        s.Fail(key, "must be a non-empty string");
      }
      if (!seen.insert(names[i].get<std::string>()).second)
        s.Fail(key, "repeats an annotator name");
      a.names.push_back(names[i].get<std::string>());
    }
  }
  s.ReadProbability("clear_error", a.clear_error);
  s.ReadProbability("clear_unsure", a.clear_unsure);
  s.ReadProbability("ambiguous_error", a.ambiguous_error);
  s.ReadProbability("ambiguous_unsure", a.ambiguous_unsure);
  if (a.clear_error + a.clear_unsure > 1.0)
    s.Fail("clear_error", "plus 'clear_unsure' must be at most 1");
  if (a.ambiguous_error + a.ambiguous_unsure > 1.0) {
    s.Fail("ambiguous_error", "plus 'ambiguous_unsure' must be at most 1");
  }
  return a;
}

void ReadIntrinsics(const Section& sensor, Intrinsics& k) {
  if (!sensor.Has("intrinsics")) return;
  const Section s = sensor.Object("intrinsics", {"width", "height", "fx", "fy", "cx", "cy"});
  s.Read("width", k.width, 16, 8192);
  s.Read("height", k.height, 16, 8192);
  s.ReadPositive("fx", k.fx, 1e5);
  s.ReadPositive("fy", k.fy, 1e5);
  // A new size without a principal point keeps the image centred, not the preset's centre.
  k.cx = (k.width - 1) / 2.0;
  k.cy = (k.height - 1) / 2.0;
  s.Read("cx", k.cx, 0.0, k.width);
  s.Read("cy", k.cy, 0.0, k.height);
  if (k.cx > k.width || k.cy > k.height) {
    s.Fail(k.cx > k.width ? "cx" : "cy", "must lie inside the image");
  }
}

synth::SensorSpec ReadSensor(const Section& root) {
  if (!root.Has("sensor")) return synth::KinectV2();
  const Section s = root.Object(
      "sensor", {"preset", "intrinsics", "min_range", "max_range", "axial_a", "axial_b", "axial_z0",
                 "lateral_sigma_px", "disparity_quantisation", "disparity_q", "grazing_cutoff_deg",
                 "dark_ir_threshold", "flying_pixel_rate", "colour_noise"});
  const std::string preset = s.Has("preset") ? s.String("preset") : "kinect_v2";
  if (preset != "kinect_v2" && preset != "kinect_v1") {
    s.Fail("preset", "must be \"kinect_v2\" or \"kinect_v1\"");
  }
  synth::SensorSpec spec = preset == "kinect_v1" ? synth::KinectV1() : synth::KinectV2();
  ReadIntrinsics(s, spec.intrinsics);
  s.Read("min_range", spec.min_range, 0.05, 20.0);
  s.Read("max_range", spec.max_range, 0.1, 20.0);
  if (spec.max_range <= spec.min_range) s.Fail("max_range", "must be greater than 'min_range'");
  s.Read("axial_a", spec.axial_a, 0.0, 0.5);
  s.Read("axial_b", spec.axial_b, 0.0, 0.5);
  s.Read("axial_z0", spec.axial_z0, 0.0, 20.0);
  s.Read("lateral_sigma_px", spec.lateral_sigma_px, 0.0, 20.0);
  s.Read("disparity_quantisation", spec.disparity_quantisation);
  s.Read("disparity_q", spec.disparity_q, 0.0, 1.0);
  s.Read("grazing_cutoff_deg", spec.grazing_cutoff_deg, 10.0, 90.0);  // ramps over 10 deg before
  s.ReadProbability("dark_ir_threshold", spec.dark_ir_threshold);
  s.ReadProbability("flying_pixel_rate", spec.flying_pixel_rate);
  s.Read("colour_noise", spec.colour_noise, 0.0, 255.0);
  return spec;
}

synth::MountRange ReadMount(const Section& root) {
  synth::MountRange m;
  if (!root.Has("mount")) return m;
  const Section s = root.Object("mount", {"height", "pitch_deg", "roll_max_deg"});
  if (s.Has("height"))
    std::tie(m.height_min, m.height_max) = ReadInterval(s, "height", 0.3, 3.0, " m");
  if (s.Has("pitch_deg")) {
    std::tie(m.pitch_min_deg, m.pitch_max_deg) =
        ReadInterval(s, "pitch_deg", -45.0, 45.0, " degrees");
  }
  s.Read("roll_max_deg", m.roll_max_deg, 0.0, 45.0);
  return m;
}

constexpr long kMaxFrames = 100000;

synth::SequenceOptions ReadSequence(const Section& sequences, const char* key,
                                    synth::SequenceOptions q) {
  if (!sequences.Has(key)) return q;
  const Section s = sequences.Object(key, {"enabled", "frames", "rate_hz", "step"});
  s.Read("enabled", q.enabled);
  s.Read("frames", q.frames, 1, kMaxFrames);
  s.ReadPositive("rate_hz", q.rate_hz, 1000.0);
  s.Read("step", q.step, 1, 1000);
  return q;
}

std::array<synth::SequenceOptions, 4> ReadSequences(const Section& root) {
  std::array<synth::SequenceOptions, 4> out = synth::DefaultSrlSequences();
  if (!root.Has("sequences")) return out;
  const Section s = root.Object("sequences", {"1", "2", "3", "4"});
  const char* keys[] = {"1", "2", "3", "4"};
  for (size_t i = 0; i < 4; ++i) out[i] = ReadSequence(s, keys[i], out[i]);
  return out;
}

synth::HomeSceneOptions ReadHome(const Section& root, int persons) {
  synth::HomeSceneOptions h;
  if (!root.Has("home")) return h;
  const Section s = root.Object(
      "home", {"recordings", "persons_per_recording", "frames", "rate_hz", "step", "distractors"});
  s.Read("recordings", h.recordings, 0, 1000);
  s.Read("persons_per_recording", h.persons_per_recording, 1, 10);
  if (h.recordings > 0 && h.persons_per_recording > persons) {
    s.Fail("persons_per_recording",
           "must be at most 'population.persons' (" + std::to_string(persons) + ")");
  }
  s.Read("frames", h.frames, 1, kMaxFrames);
  s.ReadPositive("rate_hz", h.rate_hz, 1000.0);
  s.Read("step", h.step, 1, 1000);
  s.Read("distractors", h.distractors, 0, 50);
  return h;
}

// ---------------------------------------------------------------------------------------------
// top level

void ReadSources(const Section& root) {
  if (!root.Has("sources")) return;
  const json& sources = root.Array("sources", 0);
  for (size_t i = 0; i < sources.size(); ++i) {
    if (!sources[i].is_string())
      root.Fail("sources[" + std::to_string(i) + "]", "must be a string");
  }
}

uint64_t ReadSeed(const Section& root, uint64_t fallback) {
  if (!root.Has("seed")) return fallback;
  const json& v = root.At("seed");
  // nlohmann stores every non-negative integer literal as unsigned.
  if (!v.is_number_unsigned()) {
    root.Fail("seed", "must be a whole number of at least 0");
  }
  return v.get<uint64_t>();
}

std::string ReadText(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) throw InputError(path, "no such file");
  if (std::filesystem::is_directory(path, error)) throw InputError(path, "is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot be opened for reading");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

json ParseConfig(const std::string& text, const std::filesystem::path& path) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& error) {
    // Drop nlohmann's "[json.exception.parse_error.101] " tag; keep "parse error at line L, ...".
    std::string what = error.what();
    if (const size_t tag = what.find("] "); tag != std::string::npos) what = what.substr(tag + 2);
    throw InputError(path, "not valid JSON: " + what);
  } catch (const json::exception&) {
    throw InputError(path, "not valid JSON: a number out of range");  // docs/RELIABILITY.md
  }
}

}  // namespace

synth::SynthConfig ReadSynthConfig(const std::filesystem::path& path) {
  const json document = ParseConfig(ReadText(path), path);
  const Section root(
      document, path.string(), "",
      {"dataset", "description", "seed", "sources", "population", "annotators", "sensor", "mount",
       "sequences", "distractors", "srl_lighting", "home", "srl_layout"});
  SynthConfig config;
  config.dataset = root.String("dataset");
  if (!IsSafePrefix(config.dataset) || config.dataset.empty()) {
    root.Fail("dataset",
              "must be a non-empty name of letters, digits, '_', '-' and '.' (at most 32)");
  }
  if (root.Has("description")) config.description = root.String("description");
  config.seed = ReadSeed(root, config.seed);
  ReadSources(root);
  config.population = ReadPopulation(root);
  config.annotators = ReadAnnotators(root);
  config.sensor = ReadSensor(root);
  config.mount = ReadMount(root);
  config.srl_sequences = ReadSequences(root);
  root.Read("distractors", config.distractors, 0, 50);
  if (root.Has("srl_lighting")) {
    const std::string lighting = root.String("srl_lighting");
    if (lighting != "room" && lighting != "controlled") {
      root.Fail("srl_lighting", "must be 'room' or 'controlled'");
    }
    config.srl_lighting = lighting == "controlled" ? SynthConfig::SrlLighting::kControlled
                                                   : SynthConfig::SrlLighting::kRoom;
  }
  config.home = ReadHome(root, config.population.persons);
  root.Read("srl_layout", config.srl_layout);
  return config;
}

}  // namespace tessera
