// evaluate: the first paper's protocol on a dataset file, stored as an experiment.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "app/cli/commands.h"
#include "app/cli/job_options_cli.h"
#include "app/jobs/evaluate_job.h"
#include "app/jobs/evaluate_shards.h"
#include "core/util/error.h"

namespace tessera::cli {

void RegisterEvaluate(CLI::App& app, Context& context) {
  auto* cmd = app.add_subcommand(
      "evaluate", "the paper's evaluation protocol on a dataset file, stored as an experiment");
  AddProjectOptions(*cmd, context);
  auto args = std::make_shared<DescribedCommand<EvaluateOptions>>(*cmd, &DescribeEvaluateOptions);
  cmd->callback([&context, args] {
    EvaluateOptions options = args->Parsed();
    if (!options.shard.empty()) {  // a shard reads no project
      const EvaluateShardResult shard = [&] {
        TerminalProgress progress(context);
        return RunEvaluateShard(options, progress, context.stop.get_token());
      }();
      if (context.json) {
        PrintJson({{"file", shard.file.string()},
                   {"items", shard.items},
                   {"total_items", shard.total_items},
                   {"seconds", shard.seconds}});
      } else {
        std::cout << shard.file.string() << "\n";
      }
      return;
    }
    options.project = context.ProjectPath();
    const EvaluateResult result = [&] {
      TerminalProgress progress(context);
      return RunEvaluate(options, progress, context.stop.get_token());
    }();
    for (const std::string& w : result.warnings) std::cerr << "tessera: warning: " << w << "\n";
    if (context.json) {
      PrintJson({{"experiment_id", result.experiment_id},
                 {"name", result.name},
                 {"predictions", result.predictions},
                 {"seconds", result.seconds},
                 {"results", nlohmann::json::parse(result.results_json)}});
    } else if (!context.quiet) {
      for (const std::string& line : EvaluateSummary(result)) std::cout << line << "\n";
    }
  });
}

}  // namespace tessera::cli
