#pragma once

#include <CLI/CLI.hpp>
#include <atomic>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stop_token>
#include <string>
#include <vector>

#include "core/util/progress.h"

namespace tessera::cli {

// State shared by all commands of one `tessera` run.
struct Context {
  std::string project_option;  // --project as given (empty: default)
  bool quiet = false;
  bool json = false;
  std::stop_source stop;  // requested on Ctrl-C

  // --project, else $TESSERA_PROJECT, else ./tessera.db (docs/design.md, Command line).
  std::filesystem::path ProjectPath() const;
};

// Adds the options every project command takes: --project, --json, --quiet.
void AddProjectOptions(CLI::App& command, Context& context, bool with_json = true);

// Prints a JSON document on stdout (two-space indent, one trailing newline).
void PrintJson(const nlohmann::json& document);

// One row of `tessera help`: every command has an example.
struct CommandHelp {
  std::string name;
  std::string summary;
  std::string example;
};
const std::vector<CommandHelp>& CommandTable();

// The progress sink of the CLI: a bar on stderr when stdout is a terminal and not --quiet. Checks
// Ctrl-C and asks the job to stop.
class TerminalProgress final : public ProgressSink {
 public:
  explicit TerminalProgress(Context& context);
  ~TerminalProgress() override;
  void Report(std::string_view stage, int64_t done, int64_t total) override;

 private:
  void Clear();
  Context& context_;
  bool bar_;
  bool drawn_ = false;
  int64_t last_draw_ms_ = 0;
};

// Set by the SIGINT handler; TerminalProgress turns it into a stop request.
extern std::atomic<bool> g_interrupted;

}  // namespace tessera::cli
