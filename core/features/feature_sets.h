#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace tessera {

// The feature sets of Fig. 3 of the first paper, plus `all` (the 30 features with scaling, for
// the speed targets). Each names the features it uses and whether the III-D z scaling runs first.
enum class FeatureSet { kBaseline, kExtents, kScaling, kRgb, kHsv, kYcbcr, kAll };

struct FeatureSetInfo {
  FeatureSet set;
  const char* name;         // `--features` value: baseline, extents, scaling, rgb, hsv, ycbcr, all
  const char* description;  // one line, for help and reports
  bool scaled;              // III-D z scaling before the crop to B
  std::vector<int> features;  // 0-based feature indices (f1 is 0), ascending
};

const std::vector<FeatureSetInfo>& FeatureSets();  // in the order above
const FeatureSetInfo& FeatureSetOf(FeatureSet set);
// Throws std::invalid_argument listing the valid names.
const FeatureSetInfo& FeatureSetNamed(std::string_view name);

}  // namespace tessera
