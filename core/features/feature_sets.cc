#include "core/features/feature_sets.h"

#include <numeric>
#include <stdexcept>

namespace tessera {
namespace {

std::vector<int> Range(int first, int last) {  // [first, last], 1-based feature numbers
  std::vector<int> out(static_cast<size_t>(last - first + 1));
  std::iota(out.begin(), out.end(), first - 1);
  return out;
}

std::vector<int> Join(std::vector<int> a, const std::vector<int>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

}  // namespace

const std::vector<FeatureSetInfo>& FeatureSets() {
  static const std::vector<FeatureSetInfo> sets = {
      {FeatureSet::kBaseline, "baseline", "geometry f1-f9 (Table I), no scaling", false,
       Range(1, 9)},
      {FeatureSet::kExtents, "extents", "f1-f12 (+ extents), no scaling", false, Range(1, 12)},
      {FeatureSet::kScaling, "scaling", "f1-f12 with the III-D z scaling", true, Range(1, 12)},
      {FeatureSet::kRgb, "rgb", "scaling + RGB mean and deviation f13-f18", true,
       Join(Range(1, 12), Range(13, 18))},
      {FeatureSet::kHsv, "hsv", "scaling + HSV mean and deviation f19-f24", true,
       Join(Range(1, 12), Range(19, 24))},
      {FeatureSet::kYcbcr, "ycbcr", "scaling + Y'CbCr mean and deviation f25-f30", true,
       Join(Range(1, 12), Range(25, 30))},
      {FeatureSet::kAll, "all", "all 30 features with scaling", true, Range(1, 30)},
  };
  return sets;
}

const FeatureSetInfo& FeatureSetOf(FeatureSet set) {
  return FeatureSets()[static_cast<size_t>(set)];
}

const FeatureSetInfo& FeatureSetNamed(std::string_view name) {
  std::string names;
  for (const FeatureSetInfo& info : FeatureSets()) {
    if (name == info.name) return info;
    names += names.empty() ? "" : ", ";
    names += info.name;
  }
  throw std::invalid_argument("unknown feature set '" + std::string(name) + "' (one of " + names +
                              ")");
}

}  // namespace tessera
