#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <stop_token>
#include <string>
#include <vector>

#include "app/jobs/job_options.h"
#include "core/util/progress.h"
#include "io/db/project_database.h"

namespace tessera {

// `tessera report` and `tessera failures`: what an evaluation experiment (evaluate_job.h) found,
// laid out as the first paper's Figs. 3-6, with the checks that say whether the figures can be
// trusted (a control label that beats chance, attributes too easy to tell anything).

struct ReportOptions {
  std::filesystem::path project;
  std::string experiment;         // name or id
  std::filesystem::path out_dir;  // empty: "<experiment name>-report" in the current folder
  bool force = false;             // replace an existing out_dir once the new one is complete
  int failures_per_attribute = 12;
  void Check() const;  // throws std::invalid_argument
};

struct ReportResult {
  std::filesystem::path out_dir;
  int64_t experiment_id = 0;
  std::string experiment;
  std::vector<std::string> charts;      // relative to out_dir
  int64_t failures = 0;                 // failure cases listed, over all attributes
  bool crops = false;                   // the dataset file was there to cut crops from
  std::vector<std::string> warnings;    // the report's prominent warnings
  std::vector<std::string> statements;  // its plain findings (the random-label control, ...)
};

// Writes report.json, report.html, charts/*.png and failures/*.png into a temporary folder
// beside out_dir and renames it into place when complete. InputError, before anything is
// written, for an unknown experiment or an existing out_dir without `force`.
ReportResult RunReport(const ReportOptions& options, ProgressSink& progress,
                       const std::stop_token& stop = {});

// A wrong test prediction. Person, recording, frame and distance come from the experiment's
// dataset file when it is still there (else the person is the project's and the rest unknown).
struct FailureCase {
  std::string attribute;
  std::string cell;
  int run = 0;
  int64_t sample = 0;  // row of /samples in the dataset file
  std::string person;
  std::string recording;
  int64_t frame = -1;
  double distance = std::numeric_limits<double>::quiet_NaN();
  int label = 0;
  int predicted = 0;
  double score = 0.0;
};

// The most confident mistakes (largest |score|; each sample once, at its most confident round)
// of `attribute` (every evaluated attribute when empty) in `cell` (empty: the main cell, ours
// with Y'CbCr on the widest subset there is), at most `limit` per attribute. InputError for an
// unknown experiment, attribute or cell.
std::vector<FailureCase> ListFailures(const std::filesystem::path& project,
                                      const std::string& experiment, const std::string& attribute,
                                      const std::string& cell, int limit);

// One failure as the report's JSON and `tessera failures --json` give it.
nlohmann::json FailureJson(const FailureCase& failure);

// report.json's document for `experiment` (name or id), read without writing anything: Fig. 3
// and Fig. 4 tables with mean ± std, Fig. 5 feature usage, the metrics, the checks; the charts'
// list is empty, and `distance` holds each attribute's main cell's distance bins (`cell`, `bins`:
// from, n, right). InputError for an unknown experiment or one that is not an evaluation.
nlohmann::json ExperimentReport(const ProjectDatabase& db, const std::string& experiment);

// The report's options as the CLI and the Studio's dialog offer them (job_options.h).
void DescribeReportOptions(ReportOptions& options, JobOptions& out);
// What a report wrote and what it found, as the CLI prints it (the warnings not included).
std::vector<std::string> ReportSummary(const ReportResult& result);
// The report as a Studio dialog runs it, over a new ReportOptions of `project`.
JobRun MakeReportJob(const std::filesystem::path& project);

}  // namespace tessera
