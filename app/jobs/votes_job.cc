#include "app/jobs/votes_job.h"

#include <string_view>
#include <system_error>

#include "core/util/error.h"
#include "io/files/output_file.h"
#include "io/files/vote_csv.h"

namespace tessera {
namespace fs = std::filesystem;

void VotesImportOptions::Check() const {
  if (project.empty()) throw InputError("--project", "no project file given");
  if (csv.empty()) throw InputError("votes import", "no CSV file given");
}

VotesImportResult ImportVotes(const VotesImportOptions& options, ProgressSink& progress,
                              std::stop_token stop) {
  options.Check();
  progress.Report("reading votes", 0, 0);
  VoteCsv csv = ReadVoteCsv(options.csv, options.skip_bad_lines);
  auto db = ProjectDatabase::Open(options.project, ProjectDatabase::Access::kWrite);
  ThrowIfStopped(stop);
  VotesImportResult result;
  result.lines = static_cast<int64_t>(csv.edits.size());
  result.skipped = std::move(csv.skipped);
  progress.Report("importing votes", 0, result.lines);
  try {
    result.counts = db.ApplyVoteEdits(csv.edits);
  } catch (const InputError& error) {
    // The database names the line of an edit it refuses; the line is the CSV file's.
    if (std::string_view(error.what()).starts_with("line ")) {
      throw InputError(options.csv, error.what());
    }
    throw;
  }
  progress.Report("importing votes", result.lines, result.lines);
  return result;
}

int64_t ExportVotes(const fs::path& project, const fs::path& csv, bool overwrite) {
  CheckOutputPath(csv);
  std::error_code ec;
  if (!overwrite && fs::exists(fs::symlink_status(csv, ec))) {
    throw InputError(csv, "exists already (give --force to replace it)");
  }
  const auto db = ProjectDatabase::Open(project, ProjectDatabase::Access::kRead);
  const std::vector<VoteRow> votes = db.Votes();
  WriteVoteCsv(csv, votes);
  return static_cast<int64_t>(votes.size());
}

CastVoteResult CastVote(const fs::path& project, const VoteEdit& edit) {
  auto db = ProjectDatabase::Open(project, ProjectDatabase::Access::kWrite);
  CastVoteResult result;
  // The vote before, for the message: the latest history entry of this attribute and annotator.
  for (const VoteChange& change : db.VoteHistory(edit.person_code)) {
    if (change.attribute == edit.attribute && change.annotator == edit.annotator) {
      result.old_value = change.new_value;
    }
  }
  result.counts = db.ApplyVoteEdits({edit});
  return result;
}

}  // namespace tessera
