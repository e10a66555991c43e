#pragma once

#include <CLI/CLI.hpp>

#include "app/cli/cli_context.h"

namespace tessera::cli {

// Each adds its subcommand(s) to `app`; the callback runs the command and throws on error.
void RegisterInit(CLI::App& app, Context& context);
void RegisterImport(CLI::App& app, Context& context);
void RegisterInfo(CLI::App& app, Context& context);
void RegisterFrames(CLI::App& app, Context& context);
void RegisterRenderFrame(CLI::App& app, Context& context);
void RegisterRelink(CLI::App& app, Context& context);
void RegisterWriteFixtures(CLI::App& app, Context& context);
void RegisterSynth(CLI::App& app, Context& context);
void RegisterHelp(CLI::App& app, Context& context);

}  // namespace tessera::cli
