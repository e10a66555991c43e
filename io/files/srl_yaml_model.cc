// Reading the SRL reference implementation's models with OpenCV's own YAML reader (the format is
// OpenCV 2's FileStorage); what each key means is in docs/srl_models.md.

#include "io/files/srl_yaml_model.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/util/error.h"

namespace tessera {
namespace fs = std::filesystem;
namespace {

std::string FirstLine(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot be opened");
  std::string line;
  std::getline(in, line);
  if (line.size() > 60) line = line.substr(0, 60) + "...";
  return line;
}

// The first line after the %YAML directive that is not empty, a comment or a document start.
std::string FirstContentLine(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::getline(in, line);  // the directive
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("---", 0) == 0) continue;
    return line.size() > 60 ? line.substr(0, 60) + "..." : line;
  }
  return "";
}

// OpenCV writes a model file as a mapping, each key at the start of a line. OpenCV 4.6's parser
// loops forever on some other files, e.g. a sequence at the top whose later item is less indented
// than the first ("  - 1", then "- --"; found by the model_file fuzz target), so a file that does
// not open with a key never reaches it.
bool StartsWithKey(const std::string& line) {
  return line.empty() ||
         !(line[0] == ' ' || line[0] == '\t' || line[0] == '-' || line[0] == '[' || line[0] == '{');
}

class Reader {
 public:
  explicit Reader(fs::path path) : path_(std::move(path)) {}

  [[noreturn]] void Fail(const std::string& what) const {
    throw InputError(path_, "not an SRL reference model: " + what);
  }

  cv::FileNode Need(const cv::FileNode& parent, const char* key, const std::string& where) const {
    const cv::FileNode n = parent[key];
    if (n.empty() && !n.isInt() && !n.isReal()) Fail(where + "has no " + key);
    return n;
  }

  double Number(const cv::FileNode& parent, const char* key, const std::string& where) const {
    const cv::FileNode n = Need(parent, key, where);
    if (!n.isInt() && !n.isReal()) Fail(where + key + " is not a number");
    return static_cast<double>(n);
  }

  float Float(const cv::FileNode& parent, const char* key, const std::string& where) const {
    const double v = Number(parent, key, where);
    // Infinity stays infinity; a finite value is read as the reference reads it, into a float.
    if (std::abs(v) > static_cast<double>(std::numeric_limits<float>::max()) && std::isfinite(v))
      Fail(where + key + " does not fit a float");
    return static_cast<float>(v);
  }

  int Int(const cv::FileNode& parent, const char* key, const std::string& where) const {
    const cv::FileNode n = Need(parent, key, where);
    if (!n.isInt()) Fail(where + key + " is not an integer");
    return static_cast<int>(n);
  }

  void Volumes(const cv::FileStorage& file, SrlModel& m) const {
    const cv::FileNode volumes = file["tessellation_volumes"];
    if (!volumes.isSeq() || volumes.size() == 0)
      Fail("tessellation_volumes is not a list of boxes");
    for (size_t i = 0; i < volumes.size(); ++i) {
      const std::string where = "tessellation_volumes[" + std::to_string(i) + "]: ";
      const cv::FileNode lo = Need(volumes[static_cast<int>(i)], "minCoords", where);
      const cv::FileNode hi = Need(volumes[static_cast<int>(i)], "maxCoords", where);
      m.volumes.push_back({Float(lo, "x", where), Float(lo, "y", where), Float(lo, "z", where),
                           Float(hi, "x", where), Float(hi, "y", where), Float(hi, "z", where), 0});
    }
    const cv::FileNode active = file["active_features_per_volume"];
    if (!active.isSeq() || active.size() != volumes.size())
      Fail("active_features_per_volume does not have one list per volume");
    for (size_t v = 0; v < active.size(); ++v) {
      const cv::FileNode list = active[static_cast<int>(v)];
      for (size_t k = 0; k < list.size(); ++k) {
        const cv::FileNode id = list[static_cast<int>(k)];
        const int f = id.isInt() ? static_cast<int>(id) : -1;
        if (f < 0 || f >= kSrlFeatureCount)
          Fail("active_features_per_volume[" + std::to_string(v) +
               "] names a feature beyond 0..18");
        m.volumes[v].active |= 1u << f;
      }
    }
  }

  void FeatureNames(const cv::FileStorage& file) const {
    const cv::FileNode names = file["feature_names"];
    const auto expected = SrlFeatureNames();
    bool same = names.isSeq() && names.size() == expected.size();
    for (size_t i = 0; same && i < expected.size(); ++i)
      same = static_cast<std::string>(names[static_cast<int>(i)]) == expected[i];
    if (!same) Fail("feature_names is not the reference implementation's list of 19 features");
  }

  // Variable k of the boost is the k-th (volume, feature) pair, volumes in order and each
  // volume's features ascending; feature_vector_entries, where present, must say the same.
  std::vector<std::pair<uint32_t, int>> Variables(const cv::FileStorage& file,
                                                  const SrlModel& m) const {
    std::vector<std::pair<uint32_t, int>> variables;
    std::vector<int> position;
    for (uint32_t v = 0; v < m.volumes.size(); ++v) {
      int k = 0;
      for (int f = 0; f < kSrlFeatureCount; ++f) {
        if (!((m.volumes[v].active >> f) & 1u)) continue;
        variables.emplace_back(v, f);
        position.push_back(k++);
      }
    }
    const cv::FileNode length = file["feature_vector_length"];
    if (!length.empty() && static_cast<int>(length) != static_cast<int>(variables.size()))
      Fail("feature_vector_length is not the number of the volumes' features");
    const cv::FileNode entries = file["feature_vector_entries"];
    if (!entries.empty()) {
      if (entries.size() != variables.size())
        Fail("feature_vector_entries does not have one entry per variable");
      for (size_t k = 0; k < variables.size(); ++k) {
        const cv::FileNode e = entries[static_cast<int>(k)];
        const std::string where = "feature_vector_entries[" + std::to_string(k) + "]: ";
        if (Int(e, "overallVolumeIndex", where) != static_cast<int>(variables[k].first) ||
            Int(e, "featureIndex", where) != position[k])
          Fail(where + "does not match the volumes' active features");
      }
    }
    return variables;
  }

  void Trees(const cv::FileStorage& file, SrlModel& m) const {
    const cv::FileNode boost = file["classifier"];
    if (!boost.isMap()) Fail("it has no classifier");
    const std::string type = static_cast<std::string>(boost["boosting_type"]);
    if (type != "RealAdaboost") Fail("boosting_type " + type + " (only RealAdaboost is read)");
    const cv::FileNode cat_map = boost["cat_map"]["data"];
    if (cat_map.size() != 2 || static_cast<int>(cat_map[0]) != 0 ||
        static_cast<int>(cat_map[1]) != 1)
      Fail("its classes are not 0 and 1 (cat_map)");
    const std::vector<std::pair<uint32_t, int>> variables = Variables(file, m);
    if (Int(boost, "var_count", "classifier: ") != static_cast<int>(variables.size()))
      Fail("classifier: var_count is not the number of the volumes' features");
    const cv::FileNode trees = Need(boost, "trees", "classifier: ");
    if (Int(boost, "ntrees", "classifier: ") != static_cast<int>(trees.size()))
      Fail("classifier: ntrees is not the number of trees");
    for (size_t i = 0; i < trees.size(); ++i) {
      const std::string where = "classifier: tree " + std::to_string(i) + ": ";
      const cv::FileNode nodes = Need(trees[static_cast<int>(i)], "nodes", where);
      // Pre-order: the root with its split, then its left and right leaves.
      if (nodes.size() != 3 || !nodes[1]["splits"].empty() || !nodes[2]["splits"].empty() ||
          nodes[0]["splits"].size() != 1)
        Fail(where + "is not a single split with two leaves (only stumps are read)");
      const cv::FileNode split = nodes[0]["splits"][0];
      if (!split["le"].isReal() && !split["le"].isInt())
        Fail(where + "its split is not of the form value <= threshold");
      const int var = Int(split, "var", where);
      if (var < 0 || static_cast<size_t>(var) >= variables.size())
        Fail(where + "var " + std::to_string(var) + " is beyond the variables");
      SrlTree t;
      t.volume = variables[static_cast<size_t>(var)].first;
      t.feature = variables[static_cast<size_t>(var)].second;
      t.threshold = Float(split, "le", where);
      t.left = Number(nodes[1], "value", where);
      t.right = Number(nodes[2], "value", where);
      t.left_samples = Int(nodes[1], "sample_count", where);
      t.right_samples = Int(nodes[2], "sample_count", where);
      t.missing_goes_left = t.left_samples > t.right_samples;
      m.trees.push_back(t);
    }
  }

 private:
  fs::path path_;
};

std::string AttributeOfCategory(std::string category) {
  const std::string suffix = "_new";
  if (category.size() > suffix.size() &&
      category.compare(category.size() - suffix.size(), suffix.size(), suffix) == 0)
    category.resize(category.size() - suffix.size());
  return category;
}

}  // namespace

bool LooksLikeOpenCvYaml(std::string_view text) { return text.substr(0, 5) == "%YAML"; }

AttributeModel ReadSrlYamlModel(const fs::path& path) {
  const std::string first = FirstLine(path);
  const Reader reader(path);
  if (!LooksLikeOpenCvYaml(first)) {
    if (first.find("\",\"") != std::string::npos || first.find(',') != std::string::npos)
      reader.Fail("it is a CSV table (first line: " + first + ")");
    reader.Fail("it does not begin with %YAML");
  }
  if (const std::string line = FirstContentLine(path); !StartsWithKey(line)) {
    reader.Fail("it is not a mapping of keys as OpenCV writes (first entry: " + line + ")");
  }
  cv::FileStorage file;
  try {
    file.open(path.string(), cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    reader.Fail("OpenCV cannot read it as YAML (" + e.err + ")");
  } catch (const std::exception& e) {
    // OpenCV's parser lets std::length_error out of some damaged files (found by fuzzing,
    // docs/RELIABILITY.md, Fuzzing).
    reader.Fail(std::string("OpenCV cannot read it as YAML (") + e.what() + ")");
  }
  if (!file.isOpened()) reader.Fail("OpenCV cannot read it as YAML");
  AttributeModel model;
  SrlModel m;
  try {
    reader.FeatureNames(file);
    reader.Volumes(file, m);
    m.min_points = reader.Int(file.root(), "min_points", "");
    m.scale_z_to = file["scale_z_to"].empty() ? 0.0f : reader.Float(file.root(), "scale_z_to", "");
    if (!file["crop_z_min"].empty()) m.crop_z_min = reader.Float(file.root(), "crop_z_min", "");
    if (!file["crop_z_max"].empty()) m.crop_z_max = reader.Float(file.root(), "crop_z_max", "");
    reader.Trees(file, m);
    CheckSrlModel(m);
  } catch (const cv::Exception& e) {
    reader.Fail(e.err);
  } catch (const std::invalid_argument& e) {
    reader.Fail(e.what());
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    reader.Fail(std::string("OpenCV cannot read it (") + e.what() + ")");
  }
  const std::string category = static_cast<std::string>(file["category"]);
  model.attribute = AttributeOfCategory(category.empty() ? path.stem().string() : category);
  model.provenance_json = nlohmann::json{{"converted_from", path.filename().string()},
                                         {"category", category},
                                         {"semantics", "the SRL reference implementation's"}}
                              .dump();
  model.reference = std::move(m);
  return model;
}

}  // namespace tessera
