#pragma once

#include <CLI/CLI.hpp>
#include <deque>
#include <string>
#include <vector>

#include "app/jobs/job_options.h"

namespace tessera::cli {

// A job's option descriptions (app/jobs/job_options.h) as CLI11 options: each is added with its
// help and default; after parsing, Apply() hands the texts given on the command line to the job's
// options, where they are parsed and checked. Keep it alive until the command's callback ran.
class CliJobOptions {
 public:
  CliJobOptions(CLI::App& command, const JobOptions& options);
  void Apply() const;

 private:
  struct Slot {
    const JobOption* option = nullptr;
    CLI::Option* cli = nullptr;
    std::string text;
    std::vector<std::string> list;
    bool flag = false;
  };
  std::deque<Slot> slots_;  // stable addresses: CLI11 writes into them
};

}  // namespace tessera::cli
