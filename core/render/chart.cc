#include "core/render/chart.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <optional>

namespace tessera {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kInk(35, 35, 35);
const cv::Scalar kAxis(110, 110, 110);
const cv::Scalar kGrid(228, 228, 228);
const cv::Scalar kCountBar(212, 212, 212);
constexpr double kTextScale = 0.45;
constexpr double kTitleScale = 0.65;

cv::Size TextSize(const std::string& text, double scale, int thickness = 1) {
  int baseline = 0;
  return cv::getTextSize(text, kFont, scale, thickness, &baseline);
}

void Text(cv::Mat& image, const std::string& text, cv::Point origin, double scale,
          const cv::Scalar& colour, int thickness = 1) {
  cv::putText(image, text, origin, kFont, scale, colour, thickness, cv::LINE_AA);
}

void CentredText(cv::Mat& image, const std::string& text, int centre_x, int baseline_y,
                 double scale, const cv::Scalar& colour, int thickness = 1) {
  const int width = TextSize(text, scale, thickness).width;
  Text(image, text, cv::Point(centre_x - width / 2, baseline_y), scale, colour, thickness);
}

// putText cannot rotate: draw on a strip and turn it, for the value axes' labels.
void VerticalText(cv::Mat& image, const std::string& text, cv::Point centre, double scale,
                  const cv::Scalar& colour) {
  if (text.empty()) return;
  const cv::Size size = TextSize(text, scale);
  cv::Mat strip(size.height + 8, size.width + 4, image.type(), kWhite);
  Text(strip, text, cv::Point(2, size.height + 2), scale, colour);
  cv::Mat turned;
  cv::rotate(strip, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect target(centre.x - turned.cols / 2, centre.y - turned.rows / 2, turned.cols,
                        turned.rows);
  const cv::Rect clipped = target & cv::Rect(0, 0, image.cols, image.rows);
  if (clipped.empty()) return;
  turned(cv::Rect(clipped.x - target.x, clipped.y - target.y, clipped.width, clipped.height))
      .copyTo(image(clipped));
}

void DashedLine(cv::Mat& image, cv::Point from, cv::Point to, const cv::Scalar& colour) {
  constexpr int kDash = 8, kGap = 6;
  const double length = std::hypot(to.x - from.x, to.y - from.y);
  if (length <= 0.0) return;
  const double dx = (to.x - from.x) / length, dy = (to.y - from.y) / length;
  for (double s = 0.0; s < length; s += kDash + kGap) {
    const double e = std::min(length, s + kDash);
    cv::line(image,
             cv::Point(from.x + static_cast<int>(std::lround(dx * s)),
                       from.y + static_cast<int>(std::lround(dy * s))),
             cv::Point(from.x + static_cast<int>(std::lround(dx * e)),
                       from.y + static_cast<int>(std::lround(dy * e))),
             colour, 1, cv::LINE_AA);
  }
}

std::string Number(double value, int decimals, bool percent_sign = false) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f%s", decimals, value, percent_sign ? "%" : "");
  return text;
}

// A tick step of 1, 2, 2.5 or 5 times a power of ten giving about `ticks` intervals.
double NiceStep(double range, int ticks) {
  if (!(range > 0.0)) return 1.0;
  const double raw = range / ticks;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0}) {
    if (m * power >= raw) return m * power;
  }
  return 10.0 * power;
}

// Splits a long label at the underscore or space nearest its middle.
std::vector<std::string> WrapLabel(const std::string& text, int width, double scale) {
  if (TextSize(text, scale).width <= width) return {text};
  size_t best = std::string::npos;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '_' && text[i] != ' ') continue;
    const auto distance = [&](size_t at) {
      return std::abs(static_cast<long>(at) - static_cast<long>(text.size() / 2));
    };
    if (best == std::string::npos || distance(i) < distance(best)) best = i;
  }
  if (best == std::string::npos) return {text};
  return {text.substr(0, best), text.substr(best + 1)};
}

struct LegendEntry {
  std::string name;
  cv::Scalar colour;
  bool line = false;  // a line sample instead of a filled box
};

// Entries left to right, wrapping at `right`; returns the y below the last row.
int DrawLegend(cv::Mat& image, const std::vector<LegendEntry>& entries, int top, int left,
               int right) {
  constexpr int kRow = 20, kSwatch = 16, kSpacing = 18;
  int x = left, y = top;
  for (const LegendEntry& e : entries) {
    const int width = kSwatch + 5 + TextSize(e.name, kTextScale).width;
    if (x > left && x + width > right) {
      x = left;
      y += kRow;
    }
    const int mid = y + kRow / 2;
    if (e.line) {
      cv::line(image, cv::Point(x, mid), cv::Point(x + kSwatch, mid), e.colour, 2, cv::LINE_AA);
      cv::circle(image, cv::Point(x + kSwatch / 2, mid), 3, e.colour, cv::FILLED, cv::LINE_AA);
    } else {
      cv::rectangle(image, cv::Rect(x, mid - 5, kSwatch, 10), e.colour, cv::FILLED);
    }
    Text(image, e.name, cv::Point(x + kSwatch + 5, mid + 5), kTextScale, kInk);
    x += width + kSpacing;
  }
  return entries.empty() ? top : y + kRow;
}

int ValueY(const cv::Rect& plot, double value, double y_max) {
  const double t = std::clamp(value / y_max, 0.0, 1.0);
  return plot.y + plot.height - static_cast<int>(std::lround(t * plot.height));
}

// Grid lines and percentage ticks on the left, the axis label turned beside them.
void DrawValueAxis(cv::Mat& image, const cv::Rect& plot, double y_max, const std::string& label) {
  const double step = NiceStep(y_max, 5);
  for (int k = 0; k * step <= y_max * (1.0 + 1e-9); ++k) {
    const double v = k * step;
    const int y = ValueY(plot, v, y_max);
    cv::line(image, cv::Point(plot.x, y), cv::Point(plot.x + plot.width, y), kGrid, 1);
    const std::string text = Number(v * 100.0, step * 100.0 < 1.0 ? 1 : 0, true);
    const cv::Size size = TextSize(text, kTextScale);
    Text(image, text, cv::Point(plot.x - 6 - size.width, y + size.height / 2), kTextScale, kInk);
  }
  VerticalText(image, label, cv::Point(14, plot.y + plot.height / 2), kTextScale, kInk);
}

void DrawChanceLine(cv::Mat& image, const cv::Rect& plot, double y_max) {
  if (0.5 > y_max) return;
  const int y = ValueY(plot, 0.5, y_max);
  DashedLine(image, cv::Point(plot.x, y), cv::Point(plot.x + plot.width, y), kAxis);
  const std::string text = "chance";
  Text(image, text, cv::Point(plot.x + plot.width - TextSize(text, 0.4).width - 2, y - 4), 0.4,
       kAxis);
}

void DrawFrame(cv::Mat& image, const cv::Rect& plot) {
  const cv::Point bottom_left(plot.x, plot.y + plot.height);
  cv::line(image, cv::Point(plot.x, plot.y), bottom_left, kAxis, 1);
  cv::line(image, bottom_left, cv::Point(plot.x + plot.width, plot.y + plot.height), kAxis, 1);
}

// The title at the top and the legend under it; returns the y where the plot may start.
int DrawHeader(cv::Mat& image, const std::string& title, const std::vector<LegendEntry>& legend,
               int left, int right) {
  int y = 10;
  if (!title.empty()) {
    const int height = TextSize(title, kTitleScale, 2).height;
    CentredText(image, title, image.cols / 2, y + height, kTitleScale, kInk, 2);
    y += height + 12;
  }
  return DrawLegend(image, legend, y, left, right) + 16;  // room for value labels above the top
}

double Value(const std::vector<double>& values, size_t i) {
  return i < values.size() ? values[i] : std::nan("");
}

void DrawErrorBar(cv::Mat& image, const cv::Rect& plot, double y_max, int centre_x, int half_cap,
                  double value, double error) {
  const int top = ValueY(plot, value + error, y_max);
  const int bottom = ValueY(plot, value - error, y_max);
  cv::line(image, cv::Point(centre_x, top), cv::Point(centre_x, bottom), kInk, 1, cv::LINE_AA);
  cv::line(image, cv::Point(centre_x - half_cap, top), cv::Point(centre_x + half_cap, top), kInk,
           1);
  cv::line(image, cv::Point(centre_x - half_cap, bottom), cv::Point(centre_x + half_cap, bottom),
           kInk, 1);
}

void DrawValueLabel(cv::Mat& image, double value, int centre_x, int above_y, int bar_width) {
  constexpr double kScale = 0.38;
  for (bool percent_sign : {true, false}) {
    const std::string text = Number(value * 100.0, 0, percent_sign);
    if (TextSize(text, kScale).width <= bar_width) {
      CentredText(image, text, centre_x, above_y - 4, kScale, kInk);
      return;
    }
  }
}

struct BarGeometry {
  double group_width = 0.0;
  double bar_width = 0.0;
  double inset = 0.0;  // from a group's left edge to its first bar
};

void DrawBar(cv::Mat& image, const cv::Rect& plot, const BarChartOptions& options,
             const BarGeometry& g, size_t category, size_t s, const BarSeries& series) {
  const double value = Value(series.values, category);
  if (!std::isfinite(value)) return;
  const double left = plot.x + g.group_width * static_cast<double>(category) + g.inset +
                      g.bar_width * static_cast<double>(s);
  const int x0 = static_cast<int>(std::lround(left)) + (g.bar_width > 4.0 ? 1 : 0);
  const int x1 = static_cast<int>(std::lround(left + g.bar_width)) - 1;
  const int top = ValueY(plot, value, options.y_max);
  const int bottom = plot.y + plot.height;
  if (top < bottom) {
    cv::rectangle(image, cv::Point(x0, top), cv::Point(std::max(x0, x1), bottom - 1),
                  SeriesColour(s), cv::FILLED);
  }
  const int centre = (x0 + x1) / 2;
  int label_y = top;
  const double error = Value(series.errors, category);
  if (std::isfinite(error) && error > 0.0) {
    DrawErrorBar(image, plot, options.y_max, centre, std::max(2, (x1 - x0) / 4), value, error);
    label_y = std::min(label_y, ValueY(plot, value + error, options.y_max));
  }
  if (options.value_labels) DrawValueLabel(image, value, centre, label_y, x1 - x0 + 2);
}

void DrawCategoryLabels(cv::Mat& image, const cv::Rect& plot,
                        const std::vector<std::string>& categories, double group_width) {
  const int room = static_cast<int>(group_width) - 4;
  double scale = kTextScale;
  const auto widest = [&](double s) {
    int w = 0;
    for (const std::string& c : categories) {
      for (const std::string& line : WrapLabel(c, room, s)) {
        w = std::max(w, TextSize(line, s).width);
      }
    }
    return w;
  };
  while (scale > 0.3 && widest(scale) > room) scale -= 0.025;
  for (size_t c = 0; c < categories.size(); ++c) {
    const int centre =
        plot.x + static_cast<int>(std::lround(group_width * (static_cast<double>(c) + 0.5)));
    int y = plot.y + plot.height + 18;
    for (const std::string& line : WrapLabel(categories[c], room, scale)) {
      CentredText(image, line, centre, y, scale, kInk);
      y += 16;
    }
  }
}

}  // namespace

cv::Scalar SeriesColour(size_t index) {
  static const std::array<cv::Scalar, 10> kPalette = {
      cv::Scalar(78, 121, 167),  cv::Scalar(242, 142, 43),  cv::Scalar(89, 161, 79),
      cv::Scalar(225, 87, 89),   cv::Scalar(118, 183, 178), cv::Scalar(237, 201, 72),
      cv::Scalar(176, 122, 161), cv::Scalar(255, 157, 167), cv::Scalar(156, 117, 95),
      cv::Scalar(186, 176, 172)};
  return kPalette[index % kPalette.size()];
}

cv::Mat GroupedBarChart(const std::vector<std::string>& categories,
                        const std::vector<BarSeries>& series, const BarChartOptions& options) {
  cv::Mat image(options.height, options.width, CV_8UC3, kWhite);
  constexpr int kLeft = 72, kRight = 20, kBottom = 70;
  std::vector<LegendEntry> legend;
  for (size_t s = 0; s < series.size(); ++s) legend.push_back({series[s].name, SeriesColour(s)});
  if (series.size() < 2) legend.clear();  // a lone series is named by the title
  const int top = DrawHeader(image, options.title, legend, kLeft, options.width - kRight);
  const cv::Rect plot(kLeft, top, options.width - kLeft - kRight,
                      std::max(20, options.height - top - kBottom));
  const double y_max = options.y_max > 0.0 ? options.y_max : 1.0;
  DrawValueAxis(image, plot, y_max, options.y_label);
  BarGeometry g;
  g.group_width = categories.empty() ? 0.0 : plot.width / static_cast<double>(categories.size());
  const double inner = g.group_width * 0.8;
  g.inset = (g.group_width - inner) / 2.0;
  g.bar_width = series.empty() ? 0.0 : inner / static_cast<double>(series.size());
  BarChartOptions o = options;
  o.y_max = y_max;
  for (size_t c = 0; c < categories.size(); ++c) {
    for (size_t s = 0; s < series.size(); ++s) DrawBar(image, plot, o, g, c, s, series[s]);
  }
  if (options.chance_line) DrawChanceLine(image, plot, y_max);
  DrawFrame(image, plot);
  DrawCategoryLabels(image, plot, categories, g.group_width);
  CentredText(image, options.x_label, plot.x + plot.width / 2, options.height - 8, kTextScale,
              kInk);
  return image;
}

namespace {

struct DistanceAxis {
  cv::Rect plot;
  double x_min = 0.0, x_max = 1.0;
  int X(double x) const {
    return plot.x + static_cast<int>(std::lround((x - x_min) / (x_max - x_min) * plot.width));
  }
};

void DrawCountBars(cv::Mat& image, const DistanceAxis& axis, const std::vector<double>& from,
                   double bin_width, const std::vector<int64_t>& counts, double count_top) {
  const cv::Rect& plot = axis.plot;
  for (size_t i = 0; i < from.size() && i < counts.size(); ++i) {
    if (counts[i] <= 0) continue;
    const double t = static_cast<double>(counts[i]) / count_top;
    const int top = plot.y + plot.height - static_cast<int>(std::lround(t * plot.height));
    cv::rectangle(image, cv::Point(axis.X(from[i]) + 2, top),
                  cv::Point(axis.X(from[i] + bin_width) - 2, plot.y + plot.height - 1), kCountBar,
                  cv::FILLED);
  }
}

double CountStep(int64_t count_max) {
  return std::max(1.0, NiceStep(static_cast<double>(count_max), 4));
}

// The right axis ends on a whole tick above the largest count, so no bar reaches the legend.
double CountTop(int64_t count_max) {
  const double step = CountStep(count_max);
  return std::max(step, std::ceil(static_cast<double>(count_max) / step) * step);
}

void DrawCountAxis(cv::Mat& image, const cv::Rect& plot, int64_t count_max,
                   const std::string& label) {
  const double step = CountStep(count_max), top = CountTop(count_max);
  const int right = plot.x + plot.width;
  for (int k = 0; k * step <= top + 1e-9; ++k) {
    const double v = k * step;
    const int y = plot.y + plot.height - static_cast<int>(std::lround(v / top * plot.height));
    cv::line(image, cv::Point(right, y), cv::Point(right + 4, y), kAxis, 1);
    Text(image, Number(v, 0), cv::Point(right + 7, y + 5), 0.4, kAxis);
  }
  VerticalText(image, label, cv::Point(image.cols - 12, plot.y + plot.height / 2), kTextScale,
               kAxis);
}

void DrawDistanceTicks(cv::Mat& image, const DistanceAxis& axis, double bin_width) {
  const double span = axis.x_max - axis.x_min;
  double step = bin_width;
  while (span / step > 16.0) step *= 2.0;
  const int bottom = axis.plot.y + axis.plot.height;
  for (double x = axis.x_min; x <= axis.x_max + 1e-9; x += step) {
    cv::line(image, cv::Point(axis.X(x), bottom), cv::Point(axis.X(x), bottom + 4), kAxis, 1);
    CentredText(image, Number(x, 1), axis.X(x), bottom + 18, kTextScale, kInk);
  }
}

void DrawLine(cv::Mat& image, const DistanceAxis& axis, const std::vector<double>& from,
              double bin_width, const LineSeries& series, const cv::Scalar& colour) {
  std::optional<cv::Point> previous;
  double previous_from = 0.0;
  for (size_t i = 0; i < from.size(); ++i) {
    const double v = Value(series.values, i);
    if (!std::isfinite(v)) {
      previous.reset();
      continue;
    }
    const cv::Point p(axis.X(from[i] + bin_width / 2.0), ValueY(axis.plot, v, 1.0));
    // Bins with nothing between them are joined; a missing bin leaves a gap.
    if (previous && from[i] - previous_from <= bin_width * 1.01) {
      cv::line(image, *previous, p, colour, 2, cv::LINE_AA);
    }
    cv::circle(image, p, 4, colour, cv::FILLED, cv::LINE_AA);
    previous = p;
    previous_from = from[i];
  }
}

// Bins in ascending order, whatever order the caller had them in.
struct SortedBins {
  std::vector<double> from;
  std::vector<int64_t> counts;
  std::vector<LineSeries> series;
};

SortedBins SortBins(const std::vector<double>& bin_from, const std::vector<LineSeries>& series,
                    const std::vector<int64_t>& counts) {
  std::vector<size_t> order(bin_from.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::sort(order.begin(), order.end(),
            [&](size_t a, size_t b) { return bin_from[a] < bin_from[b]; });
  SortedBins sorted;
  for (size_t i : order) {
    sorted.from.push_back(bin_from[i]);
    if (i < counts.size()) sorted.counts.push_back(counts[i]);
  }
  for (const LineSeries& s : series) {
    LineSeries line{s.name, {}};
    for (size_t i : order) line.values.push_back(Value(s.values, i));
    sorted.series.push_back(std::move(line));
  }
  return sorted;
}

}  // namespace

cv::Mat DistanceChart(const std::vector<double>& bin_from, double bin_width,
                      const std::vector<LineSeries>& series, const std::vector<int64_t>& counts,
                      const DistanceChartOptions& options) {
  const SortedBins bins = SortBins(bin_from, series, counts);
  const std::vector<double>& from = bins.from;
  const std::vector<LineSeries>& sorted = bins.series;
  const int64_t count_max =
      bins.counts.empty() ? 0 : *std::max_element(bins.counts.begin(), bins.counts.end());
  const bool with_counts = count_max > 0;

  cv::Mat image(options.height, options.width, CV_8UC3, kWhite);
  constexpr int kLeft = 72, kBottom = 52;
  const int right_margin = with_counts ? 70 : 20;
  std::vector<LegendEntry> legend;
  for (size_t s = 0; s < sorted.size(); ++s) {
    legend.push_back({sorted[s].name, SeriesColour(s), true});
  }
  if (with_counts) legend.push_back({options.count_label, kCountBar});
  const int top = DrawHeader(image, options.title, legend, kLeft, options.width - right_margin);
  DistanceAxis axis;
  axis.plot = cv::Rect(kLeft, top, options.width - kLeft - right_margin,
                       std::max(20, options.height - top - kBottom));
  const bool any = !from.empty() && bin_width > 0.0;
  if (any) {
    axis.x_min = from.front();
    axis.x_max = from.back() + bin_width;
  }
  // Grey bars first: the grid and the lines go over them.
  if (with_counts && any) {
    DrawCountBars(image, axis, from, bin_width, bins.counts, CountTop(count_max));
    DrawCountAxis(image, axis.plot, count_max, options.count_label);
  }
  DrawValueAxis(image, axis.plot, 1.0, options.y_label);
  if (options.chance_line) DrawChanceLine(image, axis.plot, 1.0);
  if (any) {
    DrawDistanceTicks(image, axis, bin_width);
    for (size_t s = 0; s < sorted.size(); ++s) {
      DrawLine(image, axis, from, bin_width, sorted[s], SeriesColour(s));
    }
  } else {
    CentredText(image, "no distances", axis.plot.x + axis.plot.width / 2,
                axis.plot.y + axis.plot.height / 2, kTextScale, kAxis);
  }
  DrawFrame(image, axis.plot);
  CentredText(image, options.x_label, axis.plot.x + axis.plot.width / 2, options.height - 8,
              kTextScale, kInk);
  return image;
}

}  // namespace tessera
