// The report's charts, drawn from its own tables so that they show what report.json says.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "app/jobs/report_parts.h"
#include "core/render/chart.h"

namespace tessera::report {
namespace {

double Field(const json& entry, const char* name) {
  const json* value = Member(&entry, name);
  return value != nullptr && value->is_number() ? value->get<double>() : std::nan("");
}

bool AnyValue(const std::vector<BarSeries>& series) {
  for (const BarSeries& s : series) {
    for (double v : s.values) {
      if (std::isfinite(v)) return true;
    }
  }
  return false;
}

std::string Rounds(const Experiment& e) {
  return std::to_string(e.results.value("rounds", 0)) + " rounds";
}

// Fig. 3: one group per attribute, one bar per feature set and HOG.
void Fig3Chart(const json& fig3, const Experiment& e, std::vector<Chart>& charts) {
  std::vector<std::string> categories;
  std::vector<BarSeries> series;
  for (const json& c : fig3["columns"]) series.push_back({c["label"].get<std::string>(), {}, {}});
  for (const json& row : fig3["rows"]) {
    if (!row["evaluated"].get<bool>()) continue;
    categories.push_back(row["attribute"].get<std::string>());
    for (size_t i = 0; i < series.size(); ++i) {
      series[i].values.push_back(Field(row["cells"][i], "mean"));
      series[i].errors.push_back(Field(row["cells"][i], "std"));
    }
  }
  if (!AnyValue(series)) return;
  BarChartOptions o;
  o.title = "Fig. 3: accuracy on sequence 1 by feature set (mean +/- std, " + Rounds(e) + ")";
  o.chance_line = true;
  charts.push_back({"charts/fig3_accuracy.png", "fig3",
                    "Accuracy on sequence 1 per attribute and feature set, balanced test sets; "
                    "error bars one standard deviation over rounds; dashed: chance.",
                    GroupedBarChart(categories, series, o)});
}

// Fig. 4: per subset, one group per attribute and one bar per method.
void Fig4Charts(const json& fig4, const Experiment& e, std::vector<Chart>& charts) {
  for (size_t s = 0; s < fig4["subsets"].size(); ++s) {
    const json& subset = fig4["subsets"][s];
    std::vector<std::string> categories;
    std::vector<BarSeries> series;
    for (const json& m : fig4["methods"]) series.push_back({m["label"].get<std::string>(), {}, {}});
    for (const json& table : fig4["tables"]) {
      if (!table["evaluated"].get<bool>()) continue;
      categories.push_back(table["attribute"].get<std::string>());
      for (size_t m = 0; m < series.size(); ++m) {
        series[m].values.push_back(Field(table["rows"][m]["cells"][s], "mean"));
        series[m].errors.push_back(Field(table["rows"][m]["cells"][s], "std"));
      }
    }
    if (!AnyValue(series)) continue;
    const std::string key = subset["key"].get<std::string>();
    const std::string name = subset["name"].get<std::string>();
    BarChartOptions o;
    o.title = "Fig. 4: accuracy on " + name + " by method (mean +/- std, " + Rounds(e) + ")";
    o.chance_line = true;
    charts.push_back({"charts/fig4_" + key + ".png", "fig4",
                      "Accuracy on " + name +
                          " per attribute: HOG, the baseline features [1] "
                          "and ours (extents, Y'CbCr, scaling).",
                      GroupedBarChart(categories, series, o)});
  }
}

// Fig. 5: the most used features of one attribute, as a share of n_weak.
void Fig5Charts(const json& fig5, std::vector<Chart>& charts) {
  for (const json& entry : fig5) {
    if (entry["features"].empty()) continue;
    const std::string attribute = entry["attribute"].get<std::string>();
    const std::string cell = entry["cell"].get<std::string>();
    std::vector<std::string> categories;
    BarSeries series{"share of n_weak", {}, {}};
    double top = 0.0;
    for (const json& f : entry["features"]) {
      categories.push_back(f["name"].get<std::string>());
      series.values.push_back(f["share"].get<double>());
      top = std::max(top, f["share"].get<double>());
    }
    BarChartOptions o;
    o.title = "Fig. 5: " + attribute + ", features most used by " + cell;
    o.y_label = "stumps per model / n_weak";
    o.y_max = std::min(1.0, std::max(0.05, std::ceil(top * 1.15 * 20.0) / 20.0));
    charts.push_back({"charts/feature_usage_" + attribute + ".png", "fig5",
                      attribute + ": the " + std::to_string(categories.size()) +
                          " features its stumps use most in " + cell +
                          ", as the average number of stumps per model over n_weak.",
                      GroupedBarChart(categories, {series}, o)});
  }
}

struct Bin {
  std::map<std::string, std::pair<double, double>> by_attribute;  // right, n
  double n = 0.0;
};

void DistanceChartOf(const Experiment& e, std::vector<Chart>& charts) {
  std::map<double, Bin> bins;
  std::vector<std::string> names;
  std::set<std::string> cells;
  for (const std::string& a : e.attributes) {
    const std::string key = MainCell(e, a);
    const json* cell = e.Cell(a, key);
    const json* list = Member(cell, "distance_bins");
    if (list == nullptr || list->empty()) continue;
    names.push_back(a);
    cells.insert(key);
    for (const json& b : *list) {
      Bin& bin = bins[b.value("from", 0.0)];
      auto& [right, n] = bin.by_attribute[a];
      right += b.value("right", 0.0);
      n += b.value("n", 0.0);
      bin.n += b.value("n", 0.0);
    }
  }
  if (bins.empty()) return;
  std::vector<double> from;
  std::vector<int64_t> counts;
  std::vector<LineSeries> series;
  for (const std::string& a : names) series.push_back({a, {}});
  for (const auto& [start, bin] : bins) {
    from.push_back(start);
    counts.push_back(static_cast<int64_t>(bin.n));
    for (LineSeries& s : series) {
      const auto it = bin.by_attribute.find(s.name);
      const bool some = it != bin.by_attribute.end() && it->second.second > 0.0;
      s.values.push_back(some ? it->second.first / it->second.second : std::nan(""));
    }
  }
  const std::string which = cells.size() == 1 ? *cells.begin() : "each attribute's main cell";
  DistanceChartOptions o;
  o.title = "Accuracy against distance (" + which + ", test frames of all rounds)";
  o.count_label = "test frames, all attributes";
  charts.push_back({"charts/accuracy_distance.png", "distance",
                    "Frame accuracy (not balanced) per 0.5 m bin of the distance to the sensor, "
                    "over the test frames of all rounds of " +
                        which + "; grey bars: how many frames each bin holds.",
                    DistanceChart(from, 0.5, series, counts, o)});
}

}  // namespace

std::vector<Chart> ReportCharts(const json& report, const Experiment& e) {
  std::vector<Chart> charts;
  Fig3Chart(report["fig3"], e, charts);
  Fig4Charts(report["fig4"], e, charts);
  Fig5Charts(report["fig5"], charts);
  DistanceChartOf(e, charts);
  return charts;
}

}  // namespace tessera::report
