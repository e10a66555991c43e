#include "app/jobs/paper_figures.h"

#include <array>
#include <string_view>

#include "core/evaluation/protocol.h"

namespace tessera::report {
namespace {

struct Row {
  std::string_view attribute;
  std::array<double, 7> values;  // in %, in the order of the columns
};

// Fig. 3 of the first paper: [1], +Extents, +Scaling, +RGB, +HSV, +Y'CbCr, HOG on sequence 1.
constexpr std::array<std::string_view, 7> kFig3Keys = {
    "ours/baseline/seq1", "ours/extents/seq1", "ours/scaling/seq1", "ours/rgb/seq1",
    "ours/hsv/seq1",      "ours/ycbcr/seq1",   "hog/seq1"};
constexpr std::array<Row, 6> kFig3 = {{
    {"gender", {89.4, 89.0, 91.7, 90.2, 90.1, 91.3, 85.2}},
    {"long_trousers", {73.9, 72.6, 73.9, 80.8, 85.0, 85.7, 70.6}},
    {"long_sleeves", {63.9, 65.2, 63.6, 65.5, 71.6, 73.2, 69.8}},
    {"long_hair", {85.1, 84.0, 87.7, 86.8, 87.1, 86.2, 83.4}},
    {"jacket", {62.8, 63.8, 61.4, 61.8, 57.4, 59.9, 56.5}},
    {"random_label", {50.7, 47.8, 50.5, 50.5, 51.6, 50.6, 49.7}},
}};

// Fig. 4: HOG, [1] and Ours (extents, Y'CbCr, scaling) on (1), (1)-(3), (1)-(4) and d > 0.8 m,
// in the order of kFig4Subsets.
struct Table {
  std::string_view attribute;
  std::array<std::array<double, 4>, 3> methods;  // in %, HOG, [1], Ours
};
constexpr std::array<std::string_view, 3> kFig4Methods = {"hog/", "ours/baseline/", "ours/ycbcr/"};
constexpr std::array<Table, 5> kFig4 = {{
    {"gender", {{{78.0, 76.9, 77.0, 77.4}, {89.8, 83.7, 82.6, 85.1}, {90.4, 87.0, 86.3, 87.7}}}},
    {"long_trousers",
     {{{65.0, 60.0, 59.4, 60.7}, {69.4, 66.0, 64.1, 67.0}, {83.6, 78.0, 76.2, 79.9}}}},
    {"long_sleeves",
     {{{63.2, 60.8, 60.7, 61.9}, {62.3, 61.8, 61.0, 61.8}, {76.9, 73.8, 72.8, 74.3}}}},
    {"long_hair", {{{74.3, 72.6, 72.7, 73.3}, {83.7, 77.9, 77.2, 79.3}, {87.2, 83.3, 82.9, 83.9}}}},
    {"jacket", {{{56.7, 56.5, 56.8, 57.0}, {62.8, 62.3, 61.5, 62.1}, {60.8, 59.3, 59.0, 59.1}}}},
}};

std::optional<double> Fig3Value(const std::string& attribute, const std::string& key) {
  for (const Row& row : kFig3) {
    if (row.attribute != attribute) continue;
    for (size_t c = 0; c < kFig3Keys.size(); ++c) {
      if (kFig3Keys[c] == key) return row.values[c] / 100.0;
    }
  }
  return std::nullopt;
}

std::optional<double> Fig4Value(const std::string& attribute, const std::string& key) {
  for (const Table& table : kFig4) {
    if (table.attribute != attribute) continue;
    for (size_t m = 0; m < kFig4Methods.size(); ++m) {
      for (size_t s = 0; s < kFig4Subsets.size(); ++s) {
        if (key == std::string(kFig4Methods[m]) + SubsetKey(kFig4Subsets[s])) {
          return table.methods[m][s] / 100.0;
        }
      }
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<double> PaperAccuracy(PaperFigure figure, const std::string& attribute,
                                    const std::string& cell_key) {
  return figure == PaperFigure::kFig3 ? Fig3Value(attribute, cell_key)
                                      : Fig4Value(attribute, cell_key);
}

}  // namespace tessera::report
