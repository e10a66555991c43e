#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <stop_token>
#include <string>
#include <vector>

#include "core/util/progress.h"

namespace tessera {

// One description of a job's options, written once in the job and read by both the CLI (CLI11,
// app/cli/job_options_cli.h) and the Studio's job dialogs (ui/job_dialog.h): each option's name,
// kind, default, help and how its text is parsed and checked (docs/studio.md, Jobs). COLMAP's
// option manager is the model. Values travel as text, the form both a command line and a dialog's
// fields have; an option's text round-trips: Assign(Value()) leaves the option as it was.

// kList: comma-separated values; kPathList: paths, one per line (a path may hold a comma).
enum class OptionKind {
  kInputPath,
  kOutputPath,
  kText,
  kInteger,
  kNumber,
  kFlag,
  kChoice,
  kList,
  kPathList
};

struct JobOption {
  std::string name;  // "--min-distance", or a positional argument's name in capitals ("OUT")
  OptionKind kind = OptionKind::kText;
  std::string help;
  std::vector<std::string> choices;  // kChoice: the accepted words
  bool required = false;
  std::function<std::string()> value;              // the current value (the default) as text
  std::function<void(const std::string&)> assign;  // parses and stores; InputError naming it

  bool IsPositional() const { return name.rfind("--", 0) != 0; }
};

class JobOptions {
 public:
  void Add(JobOption option) { options_.push_back(std::move(option)); }
  void Path(const std::string& name, std::filesystem::path& target, const std::string& help,
            OptionKind kind = OptionKind::kInputPath, bool required = false);
  void Text(const std::string& name, std::string& target, const std::string& help,
            bool required = false);
  void Integer(const std::string& name, int& target, const std::string& help);
  void Integer(const std::string& name, int64_t& target, const std::string& help);
  void Integer(const std::string& name, uint64_t& target, const std::string& help);  // 0 or more
  void Number(const std::string& name, double& target, const std::string& help);
  // --threads (0: one per core), set in both the feature computation's and the learner's options.
  void Threads(int& features, int& learner, const std::string& help);
  void Flag(const std::string& name, bool& target, const std::string& help);
  void Choice(const std::string& name, std::string& target, std::vector<std::string> choices,
              const std::string& help);
  // A list: repeated or comma-separated on the command line, comma-separated in a dialog.
  void Strings(const std::string& name, std::vector<std::string>& target, const std::string& help);
  void Integers(const std::string& name, std::vector<int64_t>& target, const std::string& help);
  void Integers(const std::string& name, std::vector<int>& target, const std::string& help);
  void Paths(const std::string& name, std::vector<std::filesystem::path>& target,
             const std::string& help, bool required = false);

  const std::vector<JobOption>& all() const { return options_; }
  // The option called `name`; std::out_of_range when the job has none.
  const JobOption& Find(const std::string& name) const;

  // The options' values as texts, by name, but those in `leave_out`: what a shard records of the
  // options its result follows from, for its merge (docs/scaling.md).
  std::map<std::string, std::string> Texts(const std::set<std::string>& leave_out) const;
  // Assigns texts of Texts(); InputError naming `where` (the shards) for a name not described.
  void Assign(const std::map<std::string, std::string>& texts,
              const std::filesystem::path& where) const;

 private:
  std::vector<JobOption> options_;
};

// Parsers the descriptions share; each throws InputError naming `option`.
int64_t ParseInteger(const std::string& option, const std::string& text);
double ParseNumber(const std::string& option, const std::string& text);
std::vector<std::string> SplitCommas(const std::string& text);  // at commas; "" is empty

// A job as the Studio runs it from a dialog: its options, bound to the job's own options struct,
// and the run itself, which returns the lines that tell what it did (the CLI's summary).
struct JobRun {
  std::string title;  // "Export"
  JobOptions options;
  // Checks the options as assigned, before the run starts (InputError naming the one that is
  // wrong); empty when the job's options have no Check().
  std::function<void()> check;
  std::function<std::vector<std::string>(ProgressSink&, std::stop_token)> run;
};

// A JobRun over a new `Options` (its project set when it has one): `describe` binds the options,
// `run(options, progress, stop)` runs the job and returns its lines.
template <typename Options, typename Run>
JobRun MakeJobRun(std::string title, Options initial, void (*describe)(Options&, JobOptions&),
                  Run run) {
  auto options = std::make_shared<Options>(std::move(initial));
  JobRun job;
  job.title = std::move(title);
  describe(*options, job.options);
  if constexpr (requires { options->Check(); }) job.check = [options] { options->Check(); };
  job.run = [options, run](ProgressSink& progress, std::stop_token stop) {
    return run(*options, progress, stop);
  };
  return job;
}

}  // namespace tessera
