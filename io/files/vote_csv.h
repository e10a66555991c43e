#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "io/db/project_database.h"

namespace tessera {

// The votes CSV of `tessera votes import|export` and of the synthetic generator
// (schemas/synth_output.md): header `annotator,person,attribute,value`, then one vote per line with
// value yes, no, unsure or none (none withdraws the vote). RFC 4180 quoting; a UTF-8 BOM and CRLF
// line endings are accepted.
struct VoteCsv {
  std::vector<VoteEdit> edits;       // edit.line = the line the record starts on (1 = header)
  std::vector<std::string> skipped;  // "line N: <what is wrong>", when bad lines are skipped
};

// Reads the file strictly: InputError(path, "line N: <what>") for the first bad line (a wrong
// header, field count or value, an empty field, broken quoting), unless `skip_bad_lines`, which
// skips each bad line after the header and reports it in `skipped` instead. A missing file or a
// bad header is an error either way. Blank lines at the end are fine.
VoteCsv ReadVoteCsv(const std::filesystem::path& path, bool skip_bad_lines);

// Writes `votes` with the same header, quoting the fields that need it, through a temporary file
// renamed into place when complete (an existing file is replaced).
void WriteVoteCsv(const std::filesystem::path& path, const std::vector<VoteRow>& votes);

}  // namespace tessera
