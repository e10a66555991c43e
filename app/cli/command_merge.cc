// merge: the shards of a sharded job joined into what one machine would have produced
// (docs/scaling.md).
#include <cstdio>
#include <iostream>
#include <memory>

#include "app/cli/commands.h"
#include "app/cli/job_options_cli.h"
#include "app/jobs/evaluate_shards.h"
#include "app/jobs/features_cache_job.h"

namespace tessera::cli {

void RegisterMergeCommands(CLI::App& app, Context& context) {
  auto* merge = app.add_subcommand("merge", "join the shards of a sharded job");
  merge->require_subcommand(1);

  auto* features = merge->add_subcommand(
      "features-cache", "join the shards of features-cache --shard into the cache file");
  auto cache_args = std::make_shared<DescribedCommand<MergeFeaturesCacheOptions>>(
      *features, &DescribeMergeFeaturesCacheOptions);
  features->callback(
      [cache_args] { std::printf("%s\n", RunMergeFeaturesCache(cache_args->Parsed()).c_str()); });

  auto* evaluate = merge->add_subcommand(
      "evaluate", "join the shards of evaluate --shard into one experiment of the project");
  AddProjectOptions(*evaluate, context);
  auto evaluate_args = std::make_shared<DescribedCommand<MergeEvaluateOptions>>(
      *evaluate, &DescribeMergeEvaluateOptions);
  evaluate->callback([&context, evaluate_args] {
    MergeEvaluateOptions options = evaluate_args->Parsed();
    options.project = context.ProjectPath();
    const EvaluateResult result = [&] {
      TerminalProgress progress(context);
      return RunMergeEvaluate(options, progress);
    }();
    if (context.json) {
      PrintJson({{"experiment_id", result.experiment_id},
                 {"name", result.name},
                 {"predictions", result.predictions},
                 {"seconds", result.seconds}});
    } else if (!context.quiet) {
      for (const std::string& line : EvaluateSummary(result)) std::cout << line << "\n";
    }
  });
}

}  // namespace tessera::cli
