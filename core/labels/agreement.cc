#include "core/labels/agreement.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace tessera {
namespace {

// Chance agreement this close to 1 leaves the statistics' denominators at rounding noise.
constexpr double kDegenerate = 1e-12;

int Categories(const std::vector<std::vector<int>>& table) {
  int top = -1;
  for (const auto& row : table) {
    for (const int v : row) top = std::max(top, v);
  }
  return top + 1;
}

}  // namespace

std::optional<double> FleissKappa(const std::vector<std::vector<int>>& counts) {
  if (counts.empty()) return std::nullopt;
  const size_t k = counts[0].size();
  int raters = 0;
  for (const int c : counts[0]) raters += c;
  if (raters < 2) return std::nullopt;
  std::vector<double> totals(k, 0.0);
  double agreement = 0.0;
  for (const auto& row : counts) {
    if (row.size() != k) throw std::invalid_argument("FleissKappa: rows of different widths");
    int n = 0;
    double pairs = 0.0;
    for (size_t j = 0; j < k; ++j) {
      n += row[j];
      totals[j] += row[j];
      pairs += static_cast<double>(row[j]) * (row[j] - 1);
    }
    if (n != raters) throw std::invalid_argument("FleissKappa: subjects with different raters");
    agreement += pairs / (static_cast<double>(raters) * (raters - 1));
  }
  const double subjects = static_cast<double>(counts.size());
  const double observed = agreement / subjects;
  double chance = 0.0;
  for (const double t : totals) {
    const double p = t / (subjects * raters);
    chance += p * p;
  }
  if (1.0 - chance < kDegenerate) return std::nullopt;
  return (observed - chance) / (1.0 - chance);
}

std::optional<double> KrippendorffAlphaNominal(const std::vector<std::vector<int>>& ratings) {
  const int categories = Categories(ratings);
  if (categories <= 0) return std::nullopt;
  // Coincidence matrix: each ordered pair of values within a unit counts 1 / (m_u - 1).
  std::vector<double> coincidence(static_cast<size_t>(categories * categories), 0.0);
  for (const auto& unit : ratings) {
    std::vector<int> values;
    for (const int v : unit) {
      if (v != kMissing) values.push_back(v);
    }
    const size_t m = values.size();
    if (m < 2) continue;
    for (size_t i = 0; i < m; ++i) {
      for (size_t j = 0; j < m; ++j) {
        if (i == j) continue;
        coincidence[static_cast<size_t>(values[i] * categories + values[j])] +=
            1.0 / static_cast<double>(m - 1);
      }
    }
  }
  std::vector<double> marginal(static_cast<size_t>(categories), 0.0);
  double n = 0.0, disagreement = 0.0;
  for (int c = 0; c < categories; ++c) {
    for (int k = 0; k < categories; ++k) {
      const double o = coincidence[static_cast<size_t>(c * categories + k)];
      marginal[static_cast<size_t>(c)] += o;
      n += o;
      if (c != k) disagreement += o;
    }
  }
  if (n < 2.0) return std::nullopt;
  double expected = 0.0;
  for (int c = 0; c < categories; ++c) {
    for (int k = 0; k < categories; ++k) {
      if (c != k) expected += marginal[static_cast<size_t>(c)] * marginal[static_cast<size_t>(k)];
    }
  }
  if (expected < kDegenerate) return std::nullopt;
  return 1.0 - (n - 1.0) * disagreement / expected;
}

std::optional<double> CohenKappa(const std::vector<int>& a, const std::vector<int>& b) {
  if (a.size() != b.size()) throw std::invalid_argument("CohenKappa: ratings of different lengths");
  std::map<int, double> first, second;
  double n = 0.0, agree = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i] == kMissing || b[i] == kMissing) continue;
    ++first[a[i]];
    ++second[b[i]];
    ++n;
    if (a[i] == b[i]) ++agree;
  }
  if (n == 0.0) return std::nullopt;
  double chance = 0.0;
  for (const auto& [category, count] : first) {
    const auto it = second.find(category);
    if (it != second.end()) chance += (count / n) * (it->second / n);
  }
  if (1.0 - chance < kDegenerate) return std::nullopt;
  return (agree / n - chance) / (1.0 - chance);
}

}  // namespace tessera
