#include "core/detection/fourier_features.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tessera::detection {
namespace {

using Pairs = std::vector<std::pair<double, double>>;

}  // namespace

std::vector<double> ResampleProfile(Pairs pairs, double height, int samples) {
  // Decreasing d: from the head top downwards.
  std::sort(pairs.begin(), pairs.end(),
            [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<double> out(static_cast<size_t>(samples));
  size_t j = 0;
  for (int k = 0; k < samples; ++k) {
    const double d = samples > 1 ? -height * k / (samples - 1) : 0.0;
    while (j + 1 < pairs.size() && pairs[j + 1].first >= d) ++j;
    const auto& a = pairs[j];
    double value = a.second;
    if (j + 1 < pairs.size() && d < a.first) {
      const auto& b = pairs[j + 1];
      const double t = (a.first - d) / std::max(a.first - b.first, 1e-9);
      value = a.second + std::clamp(t, 0.0, 1.0) * (b.second - a.second);
    }
    out[static_cast<size_t>(k)] = value;
  }
  return out;
}

CandidateProfiles ComputeProfiles(const DepthGrid& grid, const DepthSlices& slices,
                                  const HeadCandidate& c, const FeatureOptions& options) {
  const uint8_t label = static_cast<uint8_t>(c.slice + 1);
  const double b = options.section_height;
  int last_v = grid.height - 1;
  if (const auto p = grid.Project(c.head_top - Eigen::Vector3d(0, 0, b)))
    last_v = std::min(last_v, static_cast<int>(std::ceil(p->y())));
  const double centre = 0.5 * (c.left_u + c.right_u);
  const int window =
      static_cast<int>(std::ceil(options.width_window * grid.PixelsPerMetreU(c.depth)));
  const int w0 = std::max(0, static_cast<int>(centre) - window);
  const int w1 = std::min(grid.width - 1, static_cast<int>(centre) + window);
  const AcrossSight across(c.head_top);
  const double top_z = c.head_top.z();
  Pairs frontal, width;
  for (int v = c.top_v; v <= last_v; ++v) {
    const size_t row = grid.Index(0, v);
    double sum_x = 0.0, sum_z = 0.0;
    int n = 0;
    for (int u = c.left_u; u <= c.right_u; ++u) {
      if (slices.label[row + static_cast<size_t>(u)] != label) continue;
      sum_x += grid.X(row + static_cast<size_t>(u));
      sum_z += grid.Z(row + static_cast<size_t>(u));
      ++n;
    }
    if (n > 0) frontal.emplace_back(sum_z / n - top_z, sum_x / n);
    int first = -1, last = -1, m = 0;
    double row_z = 0.0;
    for (int u = w0; u <= w1; ++u) {
      if (slices.label[row + static_cast<size_t>(u)] != label) continue;
      if (first < 0) first = u;
      last = u;
      row_z += grid.Z(row + static_cast<size_t>(u));
      ++m;
    }
    if (m > 0) {
      const size_t l = row + static_cast<size_t>(first), r = row + static_cast<size_t>(last);
      width.emplace_back(row_z / m - top_z, std::abs(across.Lateral(grid.X(l), grid.Y(l)) -
                                                     across.Lateral(grid.X(r), grid.Y(r))));
    }
  }
  CandidateProfiles out;
  if (static_cast<int>(frontal.size()) < options.min_rows ||
      static_cast<int>(width.size()) < options.min_rows)
    return out;
  out.frontal = ResampleProfile(std::move(frontal), b, options.samples);
  out.width = ResampleProfile(std::move(width), b, options.samples);
  return out;
}

std::vector<double> FourierCoefficients(const std::vector<double>& f, int count,
                                        CoefficientForm form) {
  const size_t n = f.size();
  std::vector<double> out;
  for (int k = 1; k <= count; ++k) {
    double re = 0.0, im = 0.0;
    for (size_t i = 0; i < n; ++i) {
      const double angle =
          -2.0 * std::numbers::pi * k * static_cast<double>(i) / static_cast<double>(n);
      re += f[i] * std::cos(angle);
      im += f[i] * std::sin(angle);
    }
    re /= static_cast<double>(n);
    im /= static_cast<double>(n);
    if (form == CoefficientForm::kMagnitude) {
      out.push_back(std::hypot(re, im));
    } else {
      out.push_back(re);
      out.push_back(im);
    }
  }
  return out;
}

int FeatureDimension(const FeatureOptions& options) {
  const int per = options.coefficients * (options.form == CoefficientForm::kComplex ? 2 : 1);
  return options.kind == FeatureKind::kBoth ? 2 * per : per;
}

std::vector<float> FeatureVector(const CandidateProfiles& profiles, const FeatureOptions& options) {
  std::vector<float> out;
  auto append = [&](const std::vector<double>& f) {
    for (double v : FourierCoefficients(f, options.coefficients, options.form))
      out.push_back(static_cast<float>(v));
  };
  if (options.kind != FeatureKind::kWidth) append(profiles.frontal);
  if (options.kind != FeatureKind::kFrontal) append(profiles.width);
  return out;
}

}  // namespace tessera::detection
