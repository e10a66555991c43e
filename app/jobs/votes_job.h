#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stop_token>
#include <string>
#include <vector>

#include "core/util/progress.h"
#include "io/db/project_database.h"

namespace tessera {

struct VotesImportOptions {
  std::filesystem::path project;
  std::filesystem::path csv;    // header annotator,person,attribute,value (io/files/vote_csv.h)
  bool skip_bad_lines = false;  // skip malformed lines (each reported) instead of refusing the file

  // Throws InputError naming what is wrong.
  void Check() const;
};

struct VotesImportResult {
  VoteEditCounts counts;
  int64_t lines = 0;                 // votes read from the file
  std::vector<std::string> skipped;  // "line N: <what>" of each malformed line left out
};

// Reads the whole file, then applies every vote in one transaction: a malformed line (unless
// skipped) or a vote for a person or attribute the project does not have leaves the project as it
// was, with an InputError `<csv>: line N: <what>`. Annotators new to the project are created.
VotesImportResult ImportVotes(const VotesImportOptions& options, ProgressSink& progress,
                              std::stop_token stop = {});

// Writes every current vote of the project to `csv` (same format; refuses an existing file unless
// `overwrite`). Returns the number of votes written.
int64_t ExportVotes(const std::filesystem::path& project, const std::filesystem::path& csv,
                    bool overwrite = false);

struct CastVoteResult {
  VoteEditCounts counts;               // exactly one of them is 1
  std::optional<VoteValue> old_value;  // the annotator's vote before (empty: none)
};

// One vote of `tessera vote` (edit.value empty withdraws it); creates the annotator when new, in
// the same transaction, so a refused vote leaves the project as it was.
CastVoteResult CastVote(const std::filesystem::path& project, const VoteEdit& edit);

}  // namespace tessera
