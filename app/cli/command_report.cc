// report, failures and experiments: what stored evaluations found.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "app/cli/commands.h"
#include "app/cli/job_options_cli.h"
#include "app/jobs/report_job.h"
#include "io/db/project_database.h"

namespace tessera::cli {
namespace {

using nlohmann::json;

void PrintFailures(const std::vector<FailureCase>& cases) {
  std::printf("%-16s %-20s %5s %7s %-18s %7s %6s %5s %5s %8s\n", "attribute", "cell", "round",
              "sample", "person", "frame", "dist", "label", "pred", "score");
  for (const FailureCase& f : cases) {
    const std::string frame = f.frame >= 0 ? std::to_string(f.frame) : "?";
    char distance[16] = "?";
    if (std::isfinite(f.distance)) std::snprintf(distance, sizeof distance, "%.2f", f.distance);
    std::printf("%-16s %-20s %5d %7lld %-18s %7s %6s %5d %5d %+8.3f\n", f.attribute.c_str(),
                f.cell.c_str(), f.run, static_cast<long long>(f.sample), f.person.c_str(),
                frame.c_str(), distance, f.label, f.predicted, f.score);
  }
}

void PrintReport(const ReportResult& r) {
  for (const std::string& w : r.warnings) std::cerr << "tessera: warning: " << w << "\n";
  for (const std::string& line : ReportSummary(r)) std::printf("%s\n", line.c_str());
}

void RegisterReportCommand(CLI::App& app, Context& context) {
  auto* cmd = app.add_subcommand(
      "report", "an experiment's results as Figs. 3-6 of the paper (HTML, JSON, charts)");
  AddProjectOptions(*cmd, context);
  auto args = std::make_shared<DescribedCommand<ReportOptions>>(*cmd, &DescribeReportOptions);
  cmd->callback([&context, args] {
    ReportOptions o = args->Parsed();
    o.project = context.ProjectPath();
    const ReportResult result = [&] {
      TerminalProgress progress(context);
      return RunReport(o, progress, context.stop.get_token());
    }();
    if (context.json) {
      PrintJson({{"out", result.out_dir.string()},
                 {"experiment_id", result.experiment_id},
                 {"experiment", result.experiment},
                 {"html", (result.out_dir / "report.html").string()},
                 {"json", (result.out_dir / "report.json").string()},
                 {"charts", result.charts},
                 {"failures", result.failures},
                 {"crops", result.crops},
                 {"warnings", result.warnings},
                 {"statements", result.statements}});
    } else if (!context.quiet) {
      PrintReport(result);
    }
  });
}

void RegisterFailures(CLI::App& app, Context& context) {
  auto* cmd = app.add_subcommand("failures",
                                 "an experiment's most confident wrong test predictions (Fig. 6)");
  AddProjectOptions(*cmd, context);
  struct Args {
    std::string experiment, attribute, cell;
    int limit = 12;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("EXPERIMENT", args->experiment, "experiment name or id")->required();
  cmd->add_option("--attribute", args->attribute, "one attribute (default: all)");
  cmd->add_option("--cell", args->cell,
                  "cell key, e.g. hog/seq1-4 (default: ours/ycbcr on the widest subset)");
  cmd->add_option("--limit", args->limit, "cases per attribute, 0 for all (default 12)");
  cmd->callback([&context, args] {
    const std::vector<FailureCase> cases = ListFailures(context.ProjectPath(), args->experiment,
                                                        args->attribute, args->cell, args->limit);
    if (context.json) {
      json list = json::array();
      for (const FailureCase& f : cases) list.push_back(FailureJson(f));
      PrintJson(list);
    } else {
      PrintFailures(cases);
    }
  });
}

void RegisterExperiments(CLI::App& app, Context& context) {
  auto* cmd = app.add_subcommand("experiments", "list the experiments stored in the project");
  AddProjectOptions(*cmd, context);
  cmd->callback([&context] {
    const ProjectDatabase db =
        ProjectDatabase::Open(context.ProjectPath(), ProjectDatabase::Access::kRead);
    const std::vector<ExperimentRow> rows = db.Experiments();
    if (context.json) {
      json list = json::array();
      for (const ExperimentRow& e : rows) {
        list.push_back({{"id", e.id},
                        {"name", e.name},
                        {"kind", e.kind},
                        {"created_at", e.created_at},
                        {"dataset", e.dataset_file}});
      }
      PrintJson(list);
      return;
    }
    std::printf("%4s  %-32s %-10s %-20s %s\n", "id", "name", "kind", "created", "dataset");
    for (const ExperimentRow& e : rows) {
      std::printf("%4lld  %-32s %-10s %-20s %s\n", static_cast<long long>(e.id), e.name.c_str(),
                  e.kind.c_str(), e.created_at.c_str(), e.dataset_file.c_str());
    }
  });
}

}  // namespace

void RegisterReport(CLI::App& app, Context& context) {
  RegisterReportCommand(app, context);
  RegisterFailures(app, context);
  RegisterExperiments(app, context);
}

}  // namespace tessera::cli
