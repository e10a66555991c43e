// features-cache: a feature matrix computed ahead, whole or as one shard.
#include <cstdio>
#include <memory>

#include "app/cli/commands.h"
#include "app/cli/job_options_cli.h"
#include "app/jobs/features_cache_job.h"

namespace tessera::cli {

void RegisterFeaturesCache(CLI::App& app, Context& context) {
  auto* cmd = app.add_subcommand(
      "features-cache",
      "compute the feature matrix of a dataset into the cache, or one shard of it");
  auto args = std::make_shared<DescribedCommand<FeaturesCacheJobOptions>>(
      *cmd, &DescribeFeaturesCacheOptions);
  cmd->add_flag("--json", context.json, "machine-readable output on stdout");
  cmd->add_flag("-q,--quiet", context.quiet, "print nothing but errors and results");
  cmd->callback([&context, args] {
    const FeaturesCacheJobOptions options = args->Parsed();
    const FeaturesCacheJobResult result = [&] {
      TerminalProgress progress(context);
      return RunFeaturesCache(options, progress, context.stop.get_token());
    }();
    if (context.json) {
      PrintJson({{"file", result.file.string()},
                 {"rows", result.rows},
                 {"built", result.built},
                 {"seconds", result.seconds}});
    } else {
      std::printf("%s\n", result.file.c_str());
    }
  });
}

}  // namespace tessera::cli
