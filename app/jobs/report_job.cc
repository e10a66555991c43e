#include "app/jobs/report_job.h"

#include <cctype>
#include <cstdio>
#include <stdexcept>
#include <system_error>

#include "app/jobs/report_parts.h"
#include "core/util/error.h"
#include "io/files/output_file.h"
#include "io/files/temporary_files.h"

namespace tessera {
namespace {

namespace fs = std::filesystem;
using report::json;

fs::path DefaultOutDir(const std::string& name) {
  std::string safe;
  for (char c : name) {
    const bool keep =
        std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '-' || c == '_' || c == '.';
    safe += keep ? c : '_';
  }
  return fs::path(safe + "-report");
}

// Refuses before anything is written: a missing parent folder, or an existing report folder
// without --force (which is then left exactly as it was).
void CheckOutDir(const fs::path& out, bool force) {
  const fs::path parent = out.has_parent_path() ? out.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(parent, ec)) {
    throw InputError(out, "the folder " + parent.string() + " does not exist");
  }
  if (!fs::exists(out, ec)) return;
  if (!force) throw InputError(out, "already exists (--force replaces it)");
  if (!fs::is_directory(out, ec)) throw InputError(out, "exists and is not a folder");
}

json ExperimentJson(const report::Experiment& e) {
  json x = {{"id", e.row.id},
            {"name", e.row.name},
            {"kind", e.row.kind},
            {"created_at", e.row.created_at},
            {"dataset_file", e.row.dataset_file}};
  for (const char* key : {"grid", "rounds", "seed", "frame_step", "far_distance", "weak", "backend",
                          "boost", "hog_available", "samples", "persons", "subjects"}) {
    x[key] = e.results.contains(key) ? e.results[key] : json(nullptr);
  }
  return x;
}

json ReportJson(const report::Experiment& e, const report::Dataset& dataset) {
  json checks = report::ChecksJson(e);
  json statements = checks["statements"];
  if (!dataset.note.empty()) statements.push_back(dataset.note);
  return {{"report_version", 1},
          {"experiment", ExperimentJson(e)},
          {"attributes", e.attributes},
          {"grid_cells", e.grid},
          {"dataset",
           {{"file", e.row.dataset_file},
            {"available", dataset.reader.has_value()},
            {"note", dataset.note}}},
          {"warnings", checks["warnings"]},
          {"statements", statements},
          {"checks",
           {{"too_easy", checks["too_easy"]},
            {"random_label", checks["random_label"]},
            {"ordering", checks["ordering"]}}},
          {"fig3", report::Fig3Json(e)},
          {"fig4", report::Fig4Json(e)},
          {"fig5", report::Fig5Json(e, 10)},
          {"metrics", report::MetricsJson(e)},
          {"charts", json::array()}};
}

std::string TileName(const std::string& attribute, size_t rank) {
  char number[16];
  std::snprintf(number, sizeof number, "_%02zu.png", rank + 1);
  return "failures/" + attribute + number;
}

int64_t WrongPredictions(const std::vector<PredictionRow>& predictions, const std::string& cell) {
  int64_t n = 0;
  for (const PredictionRow& p : predictions) {
    if (p.cell == cell && !p.train && p.predicted != p.label) ++n;
  }
  return n;
}

struct FailureWriter {
  const report::Experiment& e;
  const ProjectDatabase& db;
  const report::Dataset& dataset;
  const fs::path& folder;
  size_t limit;
  ProgressSink& progress;
  const std::stop_token& stop;

  json Attribute(const std::string& attribute, int64_t& done, int64_t total) const {
    const std::string cell = report::MainCell(e, attribute);
    const std::vector<PredictionRow> predictions = db.Predictions(e.row.id, attribute);
    std::vector<FailureCase> cases = report::RankFailures(predictions, cell, 0, dataset.contents());
    const size_t wrong_samples = cases.size();
    if (cases.size() > limit) cases.resize(limit);
    json list = json::array();
    std::vector<cv::Mat> tiles;
    for (size_t i = 0; i < cases.size(); ++i) {
      ThrowIfStopped(stop);
      progress.Report("drawing failure cases", done++, total);
      json f = FailureJson(cases[i]);
      f["image"] = nullptr;
      if (dataset.reader) {
        tiles.push_back(report::FailureTile(
            dataset.reader->WithCrops(static_cast<size_t>(cases[i].sample)), cases[i]));
        f["image"] = TileName(attribute, i);
        // WriteImage turns R G B into B G R inside the buffer it is given; the sheet still
        // needs the tile as it is.
        WriteImage(folder / TileName(attribute, i), tiles.back().clone());
      }
      list.push_back(std::move(f));
    }
    json sheet = nullptr;
    if (!tiles.empty()) {
      sheet = "failures/" + attribute + ".png";
      WriteImage(folder / sheet.get<std::string>(),
                 report::FailureSheet(tiles, attribute + ": most confident mistakes of " + cell));
    }
    return {{"attribute", attribute},
            {"cell", cell.empty() ? json(nullptr) : json(cell)},
            {"wrong_predictions", WrongPredictions(predictions, cell)},
            {"wrong_samples", wrong_samples},
            {"sheet", sheet},
            {"cases", list}};
  }

  json All() const {
    json attributes = json::array();
    int64_t done = 0;
    const auto total = static_cast<int64_t>(e.attributes.size() * limit);
    for (const std::string& a : e.attributes) attributes.push_back(Attribute(a, done, total));
    progress.Report("drawing failure cases", total, total);
    return {{"per_attribute", limit}, {"attributes", attributes}};
  }
};

void WriteReport(const report::Experiment& e, const ProjectDatabase& db,
                 const report::Dataset& dataset, const ReportOptions& options, json& doc,
                 const fs::path& folder, ProgressSink& progress, const std::stop_token& stop) {
  MakeFolders(folder / "charts");
  MakeFolders(folder / "failures");
  progress.Report("drawing charts", 0, 0);
  for (const report::Chart& chart : report::ReportCharts(doc, e)) {
    ThrowIfStopped(stop);
    WriteImage(folder / chart.file, chart.image);
    doc["charts"].push_back(
        {{"file", chart.file}, {"section", chart.section}, {"caption", chart.caption}});
  }
  const FailureWriter failures{
      e, db, dataset, folder, static_cast<size_t>(options.failures_per_attribute), progress, stop};
  doc["failures"] = failures.All();
  WriteTextFile(folder / "report.json", doc.dump(2) + "\n");
  WriteTextFile(folder / "report.html", report::ReportHtml(doc));
  ThrowIfStopped(stop);
}

ReportResult ResultOf(const json& doc, const fs::path& out) {
  ReportResult r;
  r.out_dir = out;
  r.experiment_id = doc["experiment"]["id"].get<int64_t>();
  r.experiment = doc["experiment"]["name"].get<std::string>();
  for (const json& c : doc["charts"]) r.charts.push_back(c["file"].get<std::string>());
  for (const json& a : doc["failures"]["attributes"]) {
    r.failures += static_cast<int64_t>(a["cases"].size());
  }
  r.crops = doc["dataset"]["available"].get<bool>();
  r.warnings = doc["warnings"].get<std::vector<std::string>>();
  r.statements = doc["statements"].get<std::vector<std::string>>();
  return r;
}

}  // namespace

void ReportOptions::Check() const {
  if (experiment.empty()) throw std::invalid_argument("no experiment given");
  if (failures_per_attribute < 0 || failures_per_attribute > 1000) {
    throw std::invalid_argument("failures per attribute must be 0-1000");
  }
}

ReportResult RunReport(const ReportOptions& options, ProgressSink& progress,
                       const std::stop_token& stop) {
  try {
    options.Check();
  } catch (const std::invalid_argument& e) {
    throw InputError("options", e.what());
  }
  const ProjectDatabase db = ProjectDatabase::Open(options.project, ProjectDatabase::Access::kRead);
  const report::Experiment e = report::LoadExperiment(db, options.experiment);
  fs::path out = options.out_dir.empty() ? DefaultOutDir(e.row.name) : options.out_dir;
  if (!out.has_filename()) out = out.parent_path();  // "dir/"
  CheckOutDir(out, options.force);
  progress.Report("reading the dataset file", 0, 0);
  const report::Dataset dataset = report::OpenDataset(e);
  json doc = ReportJson(e, dataset);
  RemoveStaleTemporaries(out);
  const fs::path temp = TemporarySibling(out, "partial");
  try {
    WriteReport(e, db, dataset, options, doc, temp, progress, stop);
    ReplaceWith(temp, out);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(temp, ec);
    throw;
  }
  return ResultOf(doc, out);
}

std::vector<FailureCase> ListFailures(const fs::path& project, const std::string& experiment,
                                      const std::string& attribute, const std::string& cell,
                                      int limit) {
  if (limit < 0) throw InputError("limit", "must be 0 (all) or more");
  const ProjectDatabase db = ProjectDatabase::Open(project, ProjectDatabase::Access::kRead);
  const report::Experiment e = report::LoadExperiment(db, experiment);
  if (!attribute.empty() && !e.Evaluated(attribute)) {
    std::string evaluated;
    for (const std::string& a : e.attributes) evaluated += (evaluated.empty() ? "" : ", ") + a;
    throw InputError(e.row.name, "has no results for attribute '" + attribute +
                                     "' (evaluated: " + evaluated + ")");
  }
  const std::vector<std::string> attributes =
      attribute.empty() ? e.attributes : std::vector<std::string>{attribute};
  const report::Dataset dataset = report::OpenDataset(e);
  std::vector<FailureCase> all;
  bool cell_found = cell.empty();
  for (const std::string& a : attributes) {
    const std::string key = cell.empty() ? report::MainCell(e, a) : cell;
    if (e.Cell(a, key) == nullptr) continue;
    cell_found = true;
    const std::vector<FailureCase> cases = report::RankFailures(
        db.Predictions(e.row.id, a), key, static_cast<size_t>(limit), dataset.contents());
    all.insert(all.end(), cases.begin(), cases.end());
  }
  if (!cell_found) {
    std::string keys;
    for (const std::string& k : e.grid) {
      bool any = false;
      for (const std::string& a : attributes) any = any || e.Cell(a, k) != nullptr;
      if (any) keys += (keys.empty() ? "" : ", ") + k;
    }
    throw InputError(e.row.name, "has no results in cell '" + cell + "'" +
                                     (attribute.empty() ? "" : " for " + attribute) +
                                     " (cells with results: " + (keys.empty() ? "none" : keys) +
                                     ")");
  }
  return all;
}

}  // namespace tessera

namespace tessera {

nlohmann::json ExperimentReport(const ProjectDatabase& db, const std::string& experiment) {
  const report::Experiment e = report::LoadExperiment(db, experiment);
  json doc = ReportJson(e, report::OpenDataset(e));
  // The accuracy-against-distance chart's data, which the report draws into a picture.
  json distance = json::object();
  for (const std::string& a : e.attributes) {
    const std::string key = report::MainCell(e, a);
    const json* bins = report::Member(e.Cell(a, key), "distance_bins");
    if (bins != nullptr && !bins->empty()) distance[a] = {{"cell", key}, {"bins", *bins}};
  }
  doc["distance"] = distance;
  return doc;
}

void DescribeReportOptions(ReportOptions& o, JobOptions& out) {
  out.Text("EXPERIMENT", o.experiment, "experiment name or id (tessera experiments)", true);
  out.Path("--out", o.out_dir, "folder to write (default: <experiment>-report)",
           OptionKind::kOutputPath);
  out.Flag("--force", o.force, "replace an existing folder once the new one is done");
  out.Integer("--failures", o.failures_per_attribute, "failure cases per attribute");
}

std::vector<std::string> ReportSummary(const ReportResult& r) {
  std::vector<std::string> lines = {"wrote " + r.out_dir.string() + ": report.html, report.json, " +
                                    std::to_string(r.charts.size()) + " charts, " +
                                    std::to_string(r.failures) + " failure cases" +
                                    (r.crops ? "" : " (no crops)")};
  for (const std::string& s : r.statements) lines.push_back("  " + s);
  return lines;
}

JobRun MakeReportJob(const std::filesystem::path& project) {
  ReportOptions options;
  options.project = project;
  return MakeJobRun("Report", std::move(options), &DescribeReportOptions,
                    [](const ReportOptions& o, ProgressSink& progress, std::stop_token stop) {
                      const ReportResult result = RunReport(o, progress, stop);
                      std::vector<std::string> lines = ReportSummary(result);
                      for (const std::string& w : result.warnings) lines.push_back("warning: " + w);
                      return lines;
                    });
}

}  // namespace tessera
