#include <iostream>
#include <sstream>

#include "app/cli/commands.h"
#include "app/cli/job_options_cli.h"
#include "app/cli/json_output.h"
#include "app/jobs/import_job.h"
#include "core/util/error.h"

namespace tessera::cli {
namespace {

void PrintResult(const ImportResult& result) {
  for (const std::string& line : ImportSummary(result)) std::cout << line << "\n";
}

}  // namespace

void RegisterImport(CLI::App& app, Context& context) {
  auto* cmd =
      app.add_subcommand("import", "import recordings (folders or PCD files) into a project");
  AddProjectOptions(*cmd, context);
  auto args = std::make_shared<DescribedCommand<ImportOptions>>(*cmd, &DescribeImportOptions);
  cmd->callback([&context, args] {
    ImportOptions options = args->Parsed();
    options.project = context.ProjectPath();
    const ImportResult result = [&] {
      TerminalProgress progress(context);  // gone (bar cleared) before the result is printed
      return RunImport(options, progress, context.stop.get_token());
    }();
    if (context.json) {
      PrintJson(ImportJson(result));
    } else if (!context.quiet) {
      PrintResult(result);
    }
  });
}

}  // namespace tessera::cli
