// The tables of Figs. 3-5, the per-frame and per-person scores, and the checks of the report.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/jobs/paper_figures.h"
#include "app/jobs/report_parts.h"
#include "core/evaluation/protocol.h"

namespace tessera::report {
namespace {

// Accuracies above this on a person attribute say more about the data than the classifier.
constexpr double kTooEasy = 0.98;
// Two-sided 99 % quantile of the standard normal.
constexpr double kZ99 = 2.576;

// A summary {mean, std, n} of a cell, null unless it has a numeric mean.
json SummaryOrNull(const json* cell, const char* what) {
  const json* value = Member(Member(cell, "summary"), what);
  const json* mean = Member(value, "mean");
  return mean != nullptr && mean->is_number() ? *value : json(nullptr);
}

json Accuracy(const json* cell) { return SummaryOrNull(cell, "accuracy"); }

// One table entry: {key, mean, std, n, pooled}, or null with the reason in `missing`; `paper` gets
// what the paper prints for the cell (a share) or null.
void AddEntry(const Experiment& e, const std::string& attribute, const std::string& key,
              PaperFigure figure, json& row) {
  const std::optional<double> paper = PaperAccuracy(figure, attribute, key);
  row["paper"].push_back(paper ? json(*paper) : json(nullptr));
  const json* cell = e.Cell(attribute, key);
  const json accuracy = Accuracy(cell);
  if (accuracy.is_object()) {
    // Experiments stored before the pooled accuracy was kept have none.
    const json* pooled = Member(Member(cell, "summary"), "pooled_accuracy");
    row["cells"].push_back({{"key", key},
                            {"mean", accuracy["mean"]},
                            {"std", accuracy["std"]},
                            {"n", accuracy["n"]},
                            {"pooled", pooled != nullptr ? *pooled : json(nullptr)},
                            {"text", MeanStdText(accuracy)}});
    row["missing"].push_back(nullptr);
    return;
  }
  row["cells"].push_back(nullptr);
  if (!e.Evaluated(attribute) || !e.InGrid(key)) {
    row["missing"].push_back("not run");
  } else if (key.rfind("hog/", 0) == 0 && !e.results.value("hog_available", true)) {
    row["missing"].push_back("n/a: no image crops");
  } else {
    row["missing"].push_back("no result");
  }
}

json PersonCount(const Experiment& e, const std::string& attribute, const char* label) {
  const json* persons = Member(Member(Member(&e.results, "attributes"), attribute), "persons");
  const json* count = Member(persons, label);
  return count != nullptr ? *count : json(nullptr);
}

// The paper's rows, then any attribute of the lab's own that was evaluated.
std::vector<std::string> Rows(const Experiment& e, bool with_control) {
  std::vector<std::string> rows;
  for (const std::string& a : PaperAttributes()) {
    if (with_control || a != kControlAttribute) rows.push_back(a);
  }
  for (const std::string& a : e.attributes) {
    if (std::find(rows.begin(), rows.end(), a) == rows.end() && a != kControlAttribute) {
      rows.push_back(a);
    }
  }
  return rows;
}

std::string Band(double low, double high) { return Percent(low) + "-" + Percent(high); }

}  // namespace

json Fig3Json(const Experiment& e) {
  struct Column {
    const char* key;
    const char* label;
  };
  static const Column kColumns[] = {{"ours/baseline/seq1", "[1]"},
                                    {"ours/extents/seq1", "+Extents"},
                                    {"ours/scaling/seq1", "+Scaling"},
                                    {"ours/rgb/seq1", "+RGB"},
                                    {"ours/hsv/seq1", "+HSV"},
                                    {"ours/ycbcr/seq1", "+Y'CbCr"},
                                    {"hog/seq1", "HOG"}};
  json columns = json::array();
  for (const Column& c : kColumns) columns.push_back({{"key", c.key}, {"label", c.label}});
  json rows = json::array();
  for (const std::string& a : Rows(e, true)) {
    json row = {{"attribute", a},
                {"evaluated", e.Evaluated(a)},
                {"n_pos", PersonCount(e, a, "yes")},
                {"n_neg", PersonCount(e, a, "no")},
                {"cells", json::array()},
                {"missing", json::array()},
                {"paper", json::array()}};
    for (const Column& c : kColumns) AddEntry(e, a, c.key, PaperFigure::kFig3, row);
    rows.push_back(std::move(row));
  }
  return {{"subset", "seq1"}, {"subset_name", "(1)"}, {"columns", columns}, {"rows", rows}};
}

namespace {

// The far column names its threshold, which `--far-distance` moves (docs/evaluation.md, The far
// subset's distance).
double FarDistance(const Experiment& e) {
  const auto far = e.results.find("far_distance");
  return far != e.results.end() && far->is_number() ? far->get<double>()
                                                    : ProtocolOptions{}.far_distance;
}

}  // namespace

json Fig4Json(const Experiment& e) {
  struct Method {
    const char* prefix;
    const char* label;
  };
  static const Method kMethods[] = {
      {"hog/", "HOG"}, {"ours/baseline/", "[1]"}, {"ours/ycbcr/", "Ours"}};
  json subsets = json::array();
  for (Subset s : kFig4Subsets)
    subsets.push_back({{"key", SubsetKey(s)}, {"name", SubsetName(s, FarDistance(e))}});
  json methods = json::array();
  for (const Method& m : kMethods) methods.push_back({{"prefix", m.prefix}, {"label", m.label}});
  json tables = json::array();
  for (const std::string& a : Rows(e, false)) {
    json table = {{"attribute", a}, {"evaluated", e.Evaluated(a)}, {"rows", json::array()}};
    for (const Method& m : kMethods) {
      json row = {{"method", m.label},
                  {"cells", json::array()},
                  {"missing", json::array()},
                  {"paper", json::array()}};
      for (Subset s : kFig4Subsets) {
        AddEntry(e, a, m.prefix + std::string(SubsetKey(s)), PaperFigure::kFig4, row);
      }
      table["rows"].push_back(std::move(row));
    }
    tables.push_back(std::move(table));
  }
  return {{"subsets", subsets}, {"methods", methods}, {"tables", tables}};
}

json Fig5Json(const Experiment& e, size_t top) {
  const double weak = e.results.value("weak", 100.0);
  json list = json::array();
  for (const std::string& a : e.attributes) {
    const std::string key = MainCell(e, a);
    const json* cell = e.Cell(a, key);
    const double models = cell != nullptr ? cell->value("models", 0.0) : 0.0;
    std::vector<std::pair<std::string, double>> usage;
    if (const json* u = Member(cell, "feature_usage"); u != nullptr) {
      for (const auto& [name, stumps] : u->items()) usage.emplace_back(name, stumps.get<double>());
    }
    std::sort(usage.begin(), usage.end(), [](const auto& x, const auto& y) {
      return x.second != y.second ? x.second > y.second : x.first < y.first;
    });
    if (usage.size() > top) usage.resize(top);
    json features = json::array();
    for (const auto& [name, stumps] : usage) {
      const double per_model = models > 0.0 ? stumps / models : 0.0;
      features.push_back({{"name", name},
                          {"stumps", stumps},
                          {"per_model", per_model},
                          {"share", weak > 0.0 ? per_model / weak : 0.0}});
    }
    list.push_back({{"attribute", a},
                    {"cell", key.empty() ? json(nullptr) : json(key)},
                    {"models", models},
                    {"weak", weak},
                    {"features", features}});
  }
  return list;
}

json MetricsJson(const Experiment& e) {
  static const char* const kScores[] = {"accuracy",        "frame_ma",  "frame_f1",
                                        "person_accuracy", "person_ma", "person_f1",
                                        "train_accuracy"};
  json rows = json::array();
  for (const std::string& a : e.attributes) {
    for (const std::string& key : e.grid) {
      const json* cell = e.Cell(a, key);
      if (cell == nullptr) continue;
      json row = {{"attribute", a},
                  {"cell", key},
                  {"models", cell->value("models", 0)},
                  {"test_persons", TestPersons(*cell)}};
      for (const char* score : kScores) row[score] = SummaryOrNull(cell, score);
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

namespace {

json TooEasy(const Experiment& e, std::vector<std::string>& warnings) {
  json found = json::array();
  std::string list;
  for (const std::string& a : e.attributes) {
    if (a == kControlAttribute) continue;
    std::string worst_key;
    double worst = 0.0;
    for (const std::string& key : e.grid) {
      const json accuracy = Accuracy(e.Cell(a, key));
      if (!accuracy.is_object()) continue;
      const double mean = accuracy.value("mean", 0.0);
      if (mean <= kTooEasy) continue;
      found.push_back({{"attribute", a}, {"cell", key}, {"mean", mean}});
      if (mean > worst) {
        worst = mean;
        worst_key = key;
      }
    }
    if (!worst_key.empty()) {
      list += (list.empty() ? "" : ", ") + a + " (" + Percent(worst) + " in " + worst_key + ")";
    }
  }
  if (!list.empty()) {
    warnings.push_back(
        "The data are too easy to mean anything: accuracy above 98% for " + list +
        ". Person attributes seen in RGB-D are not that separable; such figures point at data that "
        "give the answer away (synthetic persons who differ only in the attribute, or the same "
        "people on both sides of the split), not at a good classifier.");
  }
  return found;
}

bool HasAccuracy(const Experiment& e, const std::string& attribute) {
  for (const std::string& key : e.grid) {
    if (Accuracy(e.Cell(attribute, key)).is_object()) return true;
  }
  return false;
}

// Attributes without a single accuracy: one class only among the persons, or on a test side.
std::string UnmeasuredReason(const Experiment& e, const std::string& attribute) {
  const auto count = [&](const char* label) {
    const json value = PersonCount(e, attribute, label);
    return value.is_number() ? value.get<int64_t>() : int64_t{0};
  };
  const int64_t yes = count("yes"), no = count("no");
  if (yes == 0 && no == 0) return "no person labelled yes or no";
  if (yes == 0 || no == 0) return "persons of one class only";
  return "a test side of one class in every round";
}

// Attributes without a single accuracy, and why.
void Unmeasured(const Experiment& e, std::vector<std::string>& statements) {
  std::string list;
  for (const std::string& a : e.attributes) {
    if (HasAccuracy(e, a)) continue;
    list += (list.empty() ? "" : ", ") + a + " (" + UnmeasuredReason(e, a) + ")";
  }
  if (!list.empty()) statements.push_back("No accuracy could be measured for " + list + ".");
}

json ControlBand(const Experiment& e, std::vector<std::string>& statements) {
  json checks = json::array();
  if (!e.Evaluated(kControlAttribute) || !HasAccuracy(e, kControlAttribute)) {
    statements.push_back(
        std::string("random_label was ") +
        (e.Evaluated(kControlAttribute) ? "evaluated without a measurable accuracy"
                                        : "not evaluated") +
        ", so this report cannot show that the evaluation leaks nothing between training and "
        "test.");
    return checks;
  }
  for (const std::string& key : e.grid) {
    const json* cell = e.Cell(kControlAttribute, key);
    const json accuracy = Accuracy(cell);
    if (!accuracy.is_object()) continue;
    const auto n = static_cast<int64_t>(std::lround(TestPersons(*cell)));
    const double mean = accuracy.value("mean", 0.0);
    json check = {{"cell", key}, {"mean", mean}, {"std", accuracy["std"]}, {"n_persons", n}};
    if (n <= 0) {
      statements.push_back("random_label in " + key + ": " + Percent(mean) +
                           ", with no test persons counted, so no binomial band can be given.");
      checks.push_back(std::move(check));
      continue;
    }
    const double half = kZ99 * std::sqrt(0.25 / static_cast<double>(n));
    const double low = 0.5 - half, high = 0.5 + half;
    const bool within = mean >= low && mean <= high;
    check.update({{"low", low}, {"high", high}, {"within", within}});
    checks.push_back(std::move(check));
    const std::string band = "the binomial 99% band around 50% for " + std::to_string(n) +
                             " test persons (" + Band(low, high) + ")";
    statements.push_back(
        "random_label in " + key + ": " + Percent(mean) +
        (within ? " lies within " + band + ", as it should for a label nothing can predict."
                : " lies outside " + band +
                      ": the evaluation may leak between training and test (a subject on both "
                      "sides, or a label derived from the data); do not trust the other figures "
                      "until this is explained."));
  }
  return checks;
}

}  // namespace

json ChecksJson(const Experiment& e) {
  std::vector<std::string> warnings, statements;
  json too_easy = TooEasy(e, warnings);
  json control = ControlBand(e, statements);
  Unmeasured(e, statements);
  json ordering = OrderingJson(e, statements);
  if (!e.results.value("hog_available", true)) {
    statements.push_back(
        "HOG was not applicable: the dataset file has no image crops (an SRL crop dataset), so "
        "its columns are empty.");
  }
  return {{"too_easy", too_easy},
          {"random_label", control},
          {"ordering", ordering},
          {"warnings", warnings},
          {"statements", statements}};
}

}  // namespace tessera::report
