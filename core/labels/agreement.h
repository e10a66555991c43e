#pragma once

#include <optional>
#include <vector>

namespace tessera {

// Inter-annotator agreement on nominal ratings. Categories are small non-negative integers
// (for attribute votes: 1 yes, 0 no); kMissing marks a unit a rater did not rate. Each returns
// nullopt when the statistic is undefined (no pairable ratings, or chance agreement is 1).
inline constexpr int kMissing = -1;

// Fleiss' kappa (Fleiss 1971). counts[i][k] = raters who put subject i in category k; every
// subject has the same number of raters, at least 2.
std::optional<double> FleissKappa(const std::vector<std::vector<int>>& counts);

// Krippendorff's alpha for nominal data (Krippendorff 2011, "Computing Krippendorff's
// Alpha-Reliability"). ratings[u][c] = category coder c gave unit u, or kMissing; units with fewer
// than two ratings are not pairable and drop out.
std::optional<double> KrippendorffAlphaNominal(const std::vector<std::vector<int>>& ratings);

// Cohen's kappa of two raters over the units both rated (pairs with a kMissing side are skipped).
std::optional<double> CohenKappa(const std::vector<int>& a, const std::vector<int>& b);

}  // namespace tessera
