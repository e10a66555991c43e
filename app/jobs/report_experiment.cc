// The report's view of a stored evaluation experiment.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/jobs/report_parts.h"
#include "core/util/error.h"

namespace tessera::report {

const std::vector<std::string>& PaperAttributes() {
  static const std::vector<std::string> attributes = {
      "gender", "long_trousers", "long_sleeves", "long_hair", "jacket", kControlAttribute};
  return attributes;
}

const std::vector<std::string>& SubsetsWidestFirst() {
  static const std::vector<std::string> subsets = {"seq1-4", "seq1-3", "seq1", "far"};
  return subsets;
}

bool Experiment::Evaluated(const std::string& attribute) const {
  return std::find(attributes.begin(), attributes.end(), attribute) != attributes.end();
}

bool Experiment::InGrid(const std::string& key) const {
  return std::find(grid.begin(), grid.end(), key) != grid.end();
}

const json* Member(const json* j, const std::string& key) {
  if (j == nullptr || !j->is_object()) return nullptr;
  const auto it = j->find(key);
  return it == j->end() ? nullptr : &*it;
}

namespace {

const json* CellsOf(const json& results, const std::string& attribute) {
  return Member(Member(Member(&results, "attributes"), attribute), "cells");
}

std::vector<std::string> OrderedAttributes(const json& results) {
  std::vector<std::string> ordered;
  const json& all = results["attributes"];
  for (const std::string& a : PaperAttributes()) {
    if (all.contains(a)) ordered.push_back(a);
  }
  for (const auto& [name, value] : all.items()) {
    if (std::find(ordered.begin(), ordered.end(), name) == ordered.end()) ordered.push_back(name);
  }
  return ordered;
}

}  // namespace

const json* Experiment::Cell(const std::string& attribute, const std::string& key) const {
  return Member(CellsOf(results, attribute), key);
}

Experiment LoadExperiment(const ProjectDatabase& db, const std::string& name_or_id) {
  Experiment e;
  e.row = db.FindExperiment(name_or_id);
  e.results = json::parse(e.row.results_json, nullptr, false);
  if (e.row.kind != "evaluate" || !e.results.is_object() || !e.results.contains("attributes") ||
      !e.results["attributes"].is_object()) {
    throw InputError(db.path(), "experiment '" + e.row.name + "' (kind '" + e.row.kind +
                                    "') holds no evaluation results to report");
  }
  e.attributes = OrderedAttributes(e.results);
  if (e.results.contains("cells") && e.results["cells"].is_array()) {
    for (const json& c : e.results["cells"]) e.grid.push_back(c.value("key", ""));
  }
  return e;
}

// Whether a cell has a result of at least one round (an evaluation lists the cells it skipped too,
// with their reason; older ones list only the cells that ran).
bool HasResults(const json* cell) {
  return cell != nullptr && (!cell->contains("skipped") || (*cell)["skipped"].is_null());
}

std::string MainCell(const Experiment& e, const std::string& attribute) {
  std::vector<std::string> prefixes;
  for (const char* f : {"ycbcr", "hsv", "rgb", "all", "scaling", "extents", "baseline"}) {
    prefixes.push_back(std::string("ours/") + f + "/");
  }
  prefixes.push_back("hog/");
  for (const std::string& prefix : prefixes) {
    for (const std::string& subset : SubsetsWidestFirst()) {
      if (HasResults(e.Cell(attribute, prefix + subset))) return prefix + subset;
    }
  }
  // A feature set or subset this report does not know: any ours cell, else anything.
  const json* cells = CellsOf(e.results, attribute);
  if (cells == nullptr || !cells->is_object()) return "";
  std::string any;
  for (const auto& [key, value] : cells->items()) {
    if (!HasResults(&value)) continue;
    if (key.rfind("ours/", 0) == 0) return key;
    if (any.empty()) any = key;
  }
  return any;
}

double TestPersons(const json& cell) {
  double sum = 0.0;
  int n = 0;
  for (const json& round : cell.value("rounds", json::array())) {
    const json* p = Member(&round, "persons");
    if (p == nullptr) continue;
    sum += static_cast<double>(p->value("tp", int64_t{0}) + p->value("tn", int64_t{0}) +
                               p->value("fp", int64_t{0}) + p->value("fn", int64_t{0}));
    ++n;
  }
  return n == 0 ? 0.0 : sum / n;
}

std::string Percent(double fraction, int decimals) {
  if (!std::isfinite(fraction)) return "n/a";
  char text[32];
  std::snprintf(text, sizeof text, "%.*f%%", decimals, fraction * 100.0);
  return text;
}

std::string MeanStdText(const json& summary) {
  const json* mean = Member(&summary, "mean");
  if (mean == nullptr || !mean->is_number()) return "n/a";
  const json* std = Member(&summary, "std");
  char text[48];
  std::snprintf(text, sizeof text, "%.1f ± %.1f%%", mean->get<double>() * 100.0,
                std != nullptr && std->is_number() ? std->get<double>() * 100.0 : 0.0);
  return text;
}

}  // namespace tessera::report
