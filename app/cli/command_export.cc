// export (a dataset file or the SRL layout) and dataset info.
#include <cstdio>
#include <iostream>

#include "app/cli/commands.h"
#include "app/cli/job_options_cli.h"
#include "app/jobs/dataset_info_job.h"
#include "app/jobs/export_job.h"
#include "core/util/error.h"

namespace tessera::cli {
namespace {

nlohmann::json ResultJson(const ExportResult& r) {
  return {{"out", r.out.string()},
          {"samples", r.samples},
          {"persons", r.persons},
          {"points", r.points},
          {"frames", r.frames},
          {"detections", r.plan.detections},
          {"skipped",
           {{"empty", r.skipped_empty},
            {"unassigned", r.plan.skipped_unassigned},
            {"nearer_than_min_distance", r.plan.skipped_near},
            {"other_source", r.plan.skipped_source},
            {"rejected", r.plan.skipped_rejected}}},
          {"warnings", r.plan.warnings}};
}

void PrintResult(const ExportResult& r) {
  for (const std::string& w : r.plan.warnings) std::cerr << "tessera: warning: " << w << "\n";
  for (const std::string& line : ExportSummary(r)) std::cout << line << "\n";
}

}  // namespace

void RegisterExport(CLI::App& app, Context& context) {
  auto* cmd = app.add_subcommand(
      "export", "export person crops with labels as an HDF5 dataset (or the SRL layout)");
  AddProjectOptions(*cmd, context);
  auto args = std::make_shared<DescribedCommand<ExportOptions>>(*cmd, &DescribeExportOptions);
  cmd->callback([&context, args] {
    ExportOptions options = args->Parsed();
    options.project = context.ProjectPath();
    const ExportResult result = [&] {
      TerminalProgress progress(context);
      return RunExport(options, progress, context.stop.get_token());
    }();
    if (context.json) {
      PrintJson(ResultJson(result));
    } else if (!context.quiet) {
      PrintResult(result);
    }
  });
}

namespace {

nlohmann::json CountsJson(const PointCountSummary& s) {
  return {{"samples", s.samples}, {"points", s.total}, {"min", s.min},
          {"median", s.median},   {"mean", s.mean},    {"max", s.max}};
}

nlohmann::json LabelsJson(const std::map<int, int64_t>& counts) {
  return {{"yes", counts.at(1)},
          {"no", counts.at(0)},
          {"too_few", counts.at(-1)},
          {"tie", counts.at(-2)}};
}

nlohmann::json SummaryJson(const DatasetSummary& s) {
  nlohmann::json attributes = nlohmann::json::array();
  for (const std::string& a : s.attributes) {
    attributes.push_back({{"attribute", a},
                          {"samples", LabelsJson(s.sample_labels.at(a))},
                          {"persons", LabelsJson(s.person_labels.at(a))}});
  }
  nlohmann::json sequences = nlohmann::json::object();
  for (const auto& [key, counts] : s.per_sequence) sequences[key] = CountsJson(counts);
  nlohmann::json persons = nlohmann::json::object();
  for (const auto& [key, counts] : s.per_person) persons[key] = CountsJson(counts);
  return {{"file", s.file.string()},
          {"schema_version", s.schema_version},
          {"tool_version", s.tool_version},
          {"source_project", s.source_project},
          {"export_options", nlohmann::json::parse(s.export_options_json, nullptr, false)},
          {"samples", s.samples},
          {"persons", s.persons},
          {"subjects", s.subjects},
          {"from_mask", s.from_mask},
          {"points", CountsJson(s.points)},
          {"attributes", attributes},
          {"sequences", sequences},
          {"per_person", persons}};
}

void PrintCounts(const std::string& name, const PointCountSummary& c) {
  std::printf("  %-24s %7lld %10llu   %6llu %7llu %7llu\n", name.c_str(),
              static_cast<long long>(c.samples), static_cast<unsigned long long>(c.total),
              static_cast<unsigned long long>(c.min), static_cast<unsigned long long>(c.median),
              static_cast<unsigned long long>(c.max));
}

void PrintSummary(const DatasetSummary& s, bool all_persons) {
  std::printf("dataset %s (schema %d, %s)\n  from %s\n", s.file.c_str(), s.schema_version,
              s.tool_version.c_str(), s.source_project.c_str());
  std::printf(
      "  %lld samples of %lld persons (%lld subjects), %lld cut out by masks (instance or detector "
      "silhouette)\n",
      static_cast<long long>(s.samples), static_cast<long long>(s.persons),
      static_cast<long long>(s.subjects), static_cast<long long>(s.from_mask));
  std::printf("\n  %-16s %27s   %27s\n", "labels", "samples: yes   no  few  tie",
              "persons: yes   no  few  tie");
  for (const std::string& a : s.attributes) {
    const auto& sl = s.sample_labels.at(a);
    const auto& pl = s.person_labels.at(a);
    std::printf("  %-16s %15lld %4lld %4lld %4lld   %15lld %4lld %4lld %4lld\n", a.c_str(),
                static_cast<long long>(sl.at(1)), static_cast<long long>(sl.at(0)),
                static_cast<long long>(sl.at(-1)), static_cast<long long>(sl.at(-2)),
                static_cast<long long>(pl.at(1)), static_cast<long long>(pl.at(0)),
                static_cast<long long>(pl.at(-1)), static_cast<long long>(pl.at(-2)));
  }
  std::printf("\n  %-24s %7s %10s   %6s %7s %7s\n", "points per sample", "samples", "points", "min",
              "median", "max");
  PrintCounts("all", s.points);
  for (const auto& [key, counts] : s.per_sequence) PrintCounts(key, counts);
  std::printf("\n  %-24s %7s %10s   %6s %7s %7s\n", "per person", "samples", "points", "min",
              "median", "max");
  size_t shown = 0;
  for (const auto& [key, counts] : s.per_person) {
    if (!all_persons && ++shown > 10) {
      std::printf("  ... %zu more (--all-persons lists them)\n", s.per_person.size() - 10);
      break;
    }
    PrintCounts(key, counts);
  }
}

}  // namespace

void RegisterDataset(CLI::App& app, Context& context) {
  auto* dataset = app.add_subcommand("dataset", "inspect a dataset file");
  dataset->require_subcommand(1);
  auto* info = dataset->add_subcommand(
      "info", "counts per attribute and label, per sequence and per person; point counts");
  auto file = std::make_shared<std::string>();
  auto all_persons = std::make_shared<bool>(false);
  info->add_option("FILE", *file, "a dataset file written by 'tessera export'")->required();
  info->add_flag("--all-persons", *all_persons, "list every person (default: the first 10)");
  info->add_flag("--json", context.json, "print the summary as JSON");
  info->callback([&context, file, all_persons] {
    const DatasetSummary summary = SummariseDataset(*file);
    if (context.json) {
      PrintJson(SummaryJson(summary));
    } else {
      PrintSummary(summary, *all_persons);
    }
  });
}

}  // namespace tessera::cli
