#include "core/detection/detector_model.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/detection/fourier_features.h"
#include "core/util/json_checks.h"

namespace tessera::detection {
namespace {

using namespace json_checks;

constexpr double kHuge = 1e6;

// Every numeric option once, with its group and name in the model file and its valid range:
// the writer and the reader walk the same list, so neither can forget one.
template <typename Options, typename Visit>
void VisitOptions(Options& o, Visit&& visit) {
  auto& c = o.candidates;
  visit("candidates", "grid_step", c.grid_step, 1, 8);
  visit("candidates", "fill_radius", c.fill_radius, 0, 8);
  visit("candidates", "slice_thickness", c.slice_thickness, 0.01, 1.0);
  visit("candidates", "max_range", c.max_range, 0.5, 50.0);
  visit("candidates", "floor_margin", c.floor_margin, -1.0, 1.0);
  visit("candidates", "max_height", c.max_height, 0.5, 10.0);
  visit("candidates", "valley_ratio", c.valley_ratio, 0.0, 1.0);
  visit("candidates", "head_height", c.head_height, 0.05, 1.0);
  visit("candidates", "head_width_min", c.head_width_min, 0.0, 1.0);
  visit("candidates", "head_width_max", c.head_width_max, 0.01, 2.0);
  visit("candidates", "maximum_half_width", c.maximum_half_width, 0.0, 1.0);
  visit("candidates", "maximum_depth_window", c.maximum_depth_window, 0.0, 10.0);
  visit("candidates", "border_gap", c.border_gap, 0.0, 1.0);
  visit("candidates", "border_depth_step", c.border_depth_step, 0.0, 10.0);
  visit("candidates", "above_max_fill", c.above_max_fill, 0.0, 1.0);
  visit("candidates", "side_max_fill", c.side_max_fill, 0.0, 1.0);
  visit("candidates", "side_max_fill_raised", c.side_max_fill_raised, 0.0, 1.0);
  visit("candidates", "side_height", c.side_height, 0.0, 5.0);
  visit("candidates", "below_min_fill", c.below_min_fill, 0.0, 1.0);
  auto& f = o.features;
  visit("features", "section_height", f.section_height, 0.05, 2.0);
  visit("features", "samples", f.samples, 8, 1024);
  visit("features", "coefficients", f.coefficients, 1, 64);
  visit("features", "width_window", f.width_window, 0.05, 5.0);
  visit("features", "min_rows", f.min_rows, 1, 1024);
  auto& s = o.silhouette;
  visit("silhouette", "neighbour_distance", s.neighbour_distance, 0.0, 1.0);
  visit("silhouette", "neighbour_distance_per_m2", s.neighbour_distance_per_m2, 0.0, 1.0);
  visit("silhouette", "head_distance", s.head_distance, 0.1, 10.0);
  visit("silhouette", "depth_behind", s.depth_behind, 0.0, 10.0);
  visit("silhouette", "depth_in_front", s.depth_in_front, 0.0, 10.0);
  visit("silhouette", "lateral_extent", s.lateral_extent, 0.0, 10.0);
  visit("silhouette", "above_head", s.above_head, 0.0, 10.0);
  auto& h = o.hands;
  visit("hands", "alpha", h.alpha, 0.0, kHuge);
  visit("hands", "beta", h.beta, 0.0, kHuge);
  visit("hands", "hue_bins", h.hue_bins, 1, 360);
  visit("hands", "saturation_bins", h.saturation_bins, 1, 100);
  visit("hands", "min_value", h.min_value, 0.0, 1.0);
  visit("hands", "skin_share", h.skin_share, 0.0, 1.0);
  visit("hands", "suppression_radius", h.suppression_radius, 0.0, 5.0);
  visit("hands", "arm_length", h.arm_length, 0.0, 5.0);
  visit("hands", "min_confidence", h.min_confidence, -kHuge, kHuge);
  visit("hands", "min_height", h.min_height, -10.0, 10.0);
  visit("hands", "hand_search", h.hand_search, 0.0, 5.0);
  visit("hands", "hand_radius", h.hand_radius, 0.0, 5.0);
  visit("hands", "hairline_depth", h.hairline_depth, 0.0, 1.0);
  visit("hands", "frontal_width_ratio", h.frontal_width_ratio, 0.0, 100.0);
  visit("hands", "shoulder_depth", h.shoulder_depth, 0.0, 2.0);
  visit("detection", "merge_radius", o.merge_radius, 0.0, 10.0);
  visit("detection", "threshold", o.threshold, -kHuge, kHuge);
}

Json OptionsJson(const DetectorOptions& options) {
  Json j = Json::object();
  VisitOptions(options, [&](const char* group, const char* name, const auto& value, double,
                            double) { j[group][name] = value; });
  j["features"]["kind"] = FeatureKindName(options.features.kind);
  j["features"]["form"] = CoefficientFormName(options.features.form);
  j["detection"]["find_hands"] = options.find_hands;
  j["hands"]["second_min_confidence"] = options.hands.second_min_confidence;
  return j;
}

void ReadOptions(const Json& j, DetectorOptions& o) {
  if (!j.is_object()) Fail("options", "expected an object");
  for (const char* group : {"candidates", "features", "silhouette", "hands", "detection"})
    if (!j.contains(group) || !j.at(group).is_object())
      Fail("options", std::string("missing object ") + group);
  VisitOptions(o, [&](const char* group, const char* name, auto& value, double lo, double hi) {
    const Json& g = j.at(group);
    const std::string path = std::string("options.") + group;
    if (!g.contains(name)) Fail(path, std::string("missing field ") + name);
    if constexpr (std::is_same_v<std::decay_t<decltype(value)>, int>) {
      value = static_cast<int>(
          Integer(g, path, name, static_cast<int64_t>(lo), static_cast<int64_t>(hi)));
    } else {
      value = Number(g, path, name);
      if (value < lo || value > hi)
        Fail(path + "." + name, "out of range " + std::to_string(lo) + ".." + std::to_string(hi));
    }
  });
  const Json& f = j.at("features");
  try {
    o.features.kind = ParseFeatureKind(String(f, "options.features", "kind"));
  } catch (const std::invalid_argument& e) {
    Fail("options.features.kind", e.what());
  }
  const std::string form = String(f, "options.features", "form");
  if (form == "complex") {
    o.features.form = CoefficientForm::kComplex;
  } else if (form == "magnitude") {
    o.features.form = CoefficientForm::kMagnitude;
  } else {
    Fail("options.features.form", "expected complex or magnitude, not " + form);
  }
  o.find_hands = Bool(j.at("detection").at("find_hands"), "options.detection.find_hands");
  // Added after the first model files: their second hand had the first one's threshold.
  const Json& hands = j.at("hands");
  o.hands.second_min_confidence = hands.contains("second_min_confidence")
                                      ? Number(hands, "options.hands", "second_min_confidence")
                                      : o.hands.min_confidence;
}

Json FloatArray(const std::vector<float>& v) {
  Json a = Json::array();
  for (float x : v) a.push_back(x);
  return a;
}

std::vector<float> ReadFloats(const Json& a, const std::string& path, size_t expected) {
  if (!a.is_array() || a.size() != expected)
    Fail(path, "expected " + std::to_string(expected) + " numbers");
  std::vector<float> out;
  for (size_t i = 0; i < a.size(); ++i) {
    if (!a[i].is_number() || !std::isfinite(a[i].get<double>()))
      Fail(Item(path, i), "not a finite number");
    out.push_back(a[i].get<float>());
  }
  return out;
}

Json SvmJson(const RbfSvm& svm) {
  Json vectors = Json::array();
  for (size_t k = 0; k < svm.SupportVectors(); ++k) {
    const auto d = static_cast<size_t>(svm.dimension);
    vectors.push_back(FloatArray({svm.support.begin() + static_cast<std::ptrdiff_t>(k * d),
                                  svm.support.begin() + static_cast<std::ptrdiff_t>((k + 1) * d)}));
  }
  return {{"dimension", svm.dimension},
          {"gamma", svm.gamma},
          {"rho", svm.rho},
          {"mean", FloatArray(svm.mean)},
          {"scale", FloatArray(svm.scale)},
          {"support_vectors", vectors},
          {"alpha", svm.alpha}};
}

RbfSvm ReadSvm(const Json& j, int expected_dimension) {
  Object(j, "svm", {"dimension", "gamma", "rho", "mean", "scale", "support_vectors", "alpha"});
  RbfSvm svm;
  svm.dimension = static_cast<int>(Integer(j, "svm", "dimension", 1, 4096));
  if (svm.dimension != expected_dimension)
    Fail("svm.dimension", std::to_string(svm.dimension) + " does not match the features (" +
                              std::to_string(expected_dimension) + ")");
  svm.gamma = Number(j, "svm", "gamma");
  if (!(svm.gamma > 0.0)) Fail("svm.gamma", "must be positive");
  svm.rho = Number(j, "svm", "rho");
  const auto d = static_cast<size_t>(svm.dimension);
  svm.mean = ReadFloats(j.at("mean"), "svm.mean", d);
  svm.scale = ReadFloats(j.at("scale"), "svm.scale", d);
  const Json& vectors = j.at("support_vectors");
  const Json& alpha = j.at("alpha");
  if (!vectors.is_array() || vectors.empty())
    Fail("svm.support_vectors", "expected a non-empty array");
  if (!alpha.is_array() || alpha.size() != vectors.size())
    Fail("svm.alpha", "expected one number per support vector");
  for (size_t k = 0; k < vectors.size(); ++k) {
    const std::vector<float> v = ReadFloats(vectors[k], Item("svm.support_vectors", k), d);
    svm.support.insert(svm.support.end(), v.begin(), v.end());
    if (!alpha[k].is_number() || !std::isfinite(alpha[k].get<double>()))
      Fail(Item("svm.alpha", k), "not a finite number");
    svm.alpha.push_back(alpha[k].get<double>());
  }
  return svm;
}

}  // namespace

const char* FeatureKindName(FeatureKind kind) {
  switch (kind) {
    case FeatureKind::kFrontal:
      return "frontal";
    case FeatureKind::kWidth:
      return "width";
    case FeatureKind::kBoth:
      return "both";
  }
  return "frontal";
}

FeatureKind ParseFeatureKind(const std::string& name) {
  if (name == "frontal") return FeatureKind::kFrontal;
  if (name == "width") return FeatureKind::kWidth;
  if (name == "both") return FeatureKind::kBoth;
  throw std::invalid_argument("'" + name + "' is not frontal, width or both");
}

const char* CoefficientFormName(CoefficientForm form) {
  return form == CoefficientForm::kComplex ? "complex" : "magnitude";
}

std::string DetectorModelToJson(const DetectorModel& model) {
  Json j = {{"format", kDetectorModelFormat},
            {"format_version", kDetectorModelVersion},
            {"options", OptionsJson(model.options)},
            {"svm", SvmJson(model.svm)},
            {"training", Json::parse(model.training_json)},
            {"provenance", Json::parse(model.provenance_json)}};
  return j.dump(1) + "\n";
}

DetectorModel DetectorModelFromJson(std::string_view text) {
  const Json root = Parse(text);
  CheckFormatAndVersion(root, "detector model", kDetectorModelFormat, "format_version",
                        kDetectorModelVersion);
  Object(root, "detector model",
         {"format", "format_version", "options", "svm", "training", "provenance"});
  DetectorModel model;
  ReadOptions(root.at("options"), model.options);
  model.svm = ReadSvm(root.at("svm"), FeatureDimension(model.options.features));
  for (const char* field : {"training", "provenance"})
    if (!root.at(field).is_object()) Fail(field, "expected an object");
  model.training_json = root.at("training").dump();
  model.provenance_json = root.at("provenance").dump();
  return model;
}

}  // namespace tessera::detection
