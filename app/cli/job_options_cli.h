#pragma once

#include <CLI/CLI.hpp>
#include <deque>
#include <memory>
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

// A command's options struct with its job's descriptions added to `command`. In the command's
// callback, Parsed() gives the options as typed: each text given parsed and checked by the job.
template <typename Options>
class DescribedCommand {
 public:
  DescribedCommand(CLI::App& command, void (*describe)(Options&, JobOptions&)) {
    describe(options_, described_);
    cli_ = std::make_unique<CliJobOptions>(command, described_);
  }
  DescribedCommand(const DescribedCommand&) = delete;  // the descriptions point into options_
  DescribedCommand& operator=(const DescribedCommand&) = delete;
  Options Parsed() {
    cli_->Apply();
    return options_;
  }

 private:
  Options options_;
  JobOptions described_;
  std::unique_ptr<CliJobOptions> cli_;
};

}  // namespace tessera::cli
