#pragma once

#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace tessera {

// Charts for the evaluation report, drawn with OpenCV alone so that a headless `tessera report`
// needs neither Qt nor a display. Images are CV_8UC3 in R, G, B order, like frame_views.h.
// Values are fractions shown as percentages; NaN is a missing value and draws nothing.

// A distinct colour per series (Tableau 10, R G B), repeating after ten.
cv::Scalar SeriesColour(size_t index);

struct BarSeries {
  std::string name;
  std::vector<double> values;  // one per category
  std::vector<double> errors;  // half-length of the error bar (a std); empty or NaN: none
};

struct BarChartOptions {
  std::string title;
  std::string x_label;
  std::string y_label = "accuracy";
  double y_max = 1.0;        // top of the value axis, a fraction
  bool chance_line = false;  // dashed line at 50 %
  bool value_labels = true;  // the value above each bar, when the bar is wide enough for it
  int width = 900;
  int height = 450;
};

// Groups of bars, one group per category and one bar per series, with a legend.
cv::Mat GroupedBarChart(const std::vector<std::string>& categories,
                        const std::vector<BarSeries>& series, const BarChartOptions& options);

struct LineSeries {
  std::string name;
  std::vector<double> values;  // one per bin
};

struct DistanceChartOptions {
  std::string title;
  std::string x_label = "distance to the sensor (m)";
  std::string y_label = "accuracy";
  std::string count_label = "test frames";  // the grey bars and the right axis
  bool chance_line = true;
  int width = 900;
  int height = 450;
};

// Accuracy against distance: bins [bin_from[i], bin_from[i] + bin_width) on a linear x axis,
// one line per series, and grey bars of `counts` (one per bin, or empty for none) scaled to a
// right-hand axis, so that a bin's accuracy can be read with the evidence behind it.
cv::Mat DistanceChart(const std::vector<double>& bin_from, double bin_width,
                      const std::vector<LineSeries>& series, const std::vector<int64_t>& counts,
                      const DistanceChartOptions& options);

}  // namespace tessera
