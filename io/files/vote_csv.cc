#include "io/files/vote_csv.h"

#include <array>
#include <fstream>
#include <sstream>
#include <string_view>
#include <system_error>

#include "core/util/error.h"
#include "io/files/output_file.h"

namespace tessera {
namespace fs = std::filesystem;
namespace {

constexpr std::array<std::string_view, 4> kHeader = {"annotator", "person", "attribute", "value"};
constexpr std::string_view kHeaderText = "annotator,person,attribute,value";
constexpr std::string_view kBom = "\xEF\xBB\xBF";

// One record (a line, or several when a quoted field holds line breaks).
struct Record {
  long line = 0;  // where it starts
  std::vector<std::string> fields;
  std::string error;   // why it cannot be read; empty when it can
  bool blank = false;  // an empty line
};

// RFC 4180 records: fields separated by ',', optionally in double quotes with "" for a quote;
// records end at LF or CRLF. A record with broken quoting is kept with its error and reading goes
// on at the next line, so bad lines can be skipped.
class CsvRecords {
 public:
  explicit CsvRecords(std::string_view text) : text_(text) {}

  bool Next(Record& record) {
    if (at_ >= text_.size()) return false;
    record = Record{line_, {std::string()}, {}, false};
    record.blank = AtLineEnd();
    while (true) {
      if (at_ < text_.size() && text_[at_] == '"' && record.fields.back().empty()) {
        if (!ReadQuoted(record)) return true;
      } else if (!ReadPlain(record)) {
        return true;
      }
      if (at_ >= text_.size()) return true;
      if (text_[at_] == ',') {
        ++at_;
        record.fields.emplace_back();
        continue;
      }
      SkipLineEnd();
      return true;
    }
  }

 private:
  bool AtLineEnd() const {
    return at_ >= text_.size() || text_[at_] == '\n' ||
           (text_[at_] == '\r' && at_ + 1 < text_.size() && text_[at_ + 1] == '\n');
  }

  void SkipLineEnd() {
    if (at_ < text_.size() && text_[at_] == '\r') ++at_;
    if (at_ < text_.size() && text_[at_] == '\n') {
      ++at_;
      ++line_;
    }
  }

  // After an error: drops the rest of the physical line.
  bool Fail(Record& record, std::string what) {
    record.error = std::move(what);
    while (at_ < text_.size() && text_[at_] != '\n') ++at_;
    SkipLineEnd();
    return false;
  }

  // Reads up to the next ',' or line end; false on a stray quote.
  bool ReadPlain(Record& record) {
    std::string& field = record.fields.back();
    while (at_ < text_.size() && text_[at_] != ',' && !AtLineEnd()) {
      if (text_[at_] == '"') return Fail(record, "a quote inside a field that is not quoted");
      field += text_[at_++];
    }
    return true;
  }

  // Reads a quoted field from its opening quote; false when it is not closed properly.
  bool ReadQuoted(Record& record) {
    std::string& field = record.fields.back();
    ++at_;
    while (true) {
      if (at_ >= text_.size()) {
        record.error = "a quoted field is not closed";
        return false;
      }
      const char c = text_[at_++];
      if (c == '"') {
        if (at_ < text_.size() && text_[at_] == '"') {
          field += '"';
          ++at_;
          continue;
        }
        if (at_ < text_.size() && text_[at_] != ',' && !AtLineEnd()) {
          return Fail(record, "text after the closing quote of a field");
        }
        return true;
      }
      if (c == '\n') ++line_;
      field += c;
    }
  }

  std::string_view text_;
  size_t at_ = 0;
  long line_ = 1;
};

std::string ReadWholeFile(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path, "no such file");
  if (fs::is_directory(path, ec)) throw InputError(path, "is a folder, not a CSV file");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw InputError(path, "cannot read the file");
  return text.str();
}

std::string CheckHeader(const Record& header) {
  if (!header.error.empty()) return header.error;
  bool same = header.fields.size() == kHeader.size();
  for (size_t i = 0; same && i < kHeader.size(); ++i) same = header.fields[i] == kHeader[i];
  if (same) return {};
  return "the header must be '" + std::string(kHeaderText) + "'";
}

// The edit a record gives, or the reason it gives none in `error`.
VoteEdit ToEdit(const Record& record, std::string& error) {
  VoteEdit edit;
  edit.line = record.line;
  if (!record.error.empty()) {
    error = record.error;
    return edit;
  }
  if (record.blank) {
    error = "a blank line";
    return edit;
  }
  if (record.fields.size() != kHeader.size()) {
    error = "expected 4 fields (" + std::string(kHeaderText) + "), found " +
            std::to_string(record.fields.size());
    return edit;
  }
  for (size_t i = 0; i < kHeader.size(); ++i) {
    if (record.fields[i].empty()) {
      error = "the " + std::string(kHeader[i]) + " is empty";
      return edit;
    }
  }
  edit.annotator = record.fields[0];
  edit.person_code = record.fields[1];
  edit.attribute = record.fields[2];
  const std::string& value = record.fields[3];
  if (value == "yes") {
    edit.value = VoteValue::kYes;
  } else if (value == "no") {
    edit.value = VoteValue::kNo;
  } else if (value == "unsure") {
    edit.value = VoteValue::kUnsure;
  } else if (value != "none") {
    error = "the value '" + value + "' is not yes, no, unsure or none";
  }
  return edit;
}

bool NeedsQuotes(const std::string& field) {
  return field.empty() || field.find_first_of(",\"\r\n") != std::string::npos;
}

void AppendField(std::string& text, const std::string& field) {
  if (!NeedsQuotes(field)) {
    text += field;
    return;
  }
  text += '"';
  for (const char c : field) {
    if (c == '"') text += '"';
    text += c;
  }
  text += '"';
}

}  // namespace

VoteCsv ReadVoteCsv(const fs::path& path, bool skip_bad_lines) {
  const std::string bytes = ReadWholeFile(path);
  std::string_view text(bytes);
  if (text.substr(0, kBom.size()) == kBom) text.remove_prefix(kBom.size());
  CsvRecords records(text);
  Record record;
  if (!records.Next(record)) {
    throw InputError(
        path, "line 1: the file is empty; expected the header '" + std::string(kHeaderText) + "'");
  }
  if (const std::string error = CheckHeader(record); !error.empty()) {
    throw InputError(path, "line 1: " + error);
  }
  std::vector<Record> rows;
  while (records.Next(record)) rows.push_back(std::move(record));
  // Blank lines at the end are what editors leave; elsewhere they are bad lines.
  while (!rows.empty() && rows.back().blank) rows.pop_back();
  VoteCsv csv;
  for (const Record& row : rows) {
    std::string error;
    VoteEdit edit = ToEdit(row, error);
    if (error.empty()) {
      csv.edits.push_back(std::move(edit));
      continue;
    }
    std::string message = "line " + std::to_string(row.line) + ": " + error;
    if (!skip_bad_lines) throw InputError(path, message);
    csv.skipped.push_back(std::move(message));
  }
  return csv;
}

void WriteVoteCsv(const fs::path& path, const std::vector<VoteRow>& votes) {
  std::string text(kHeaderText);
  text += '\n';
  for (const VoteRow& vote : votes) {
    AppendField(text, vote.annotator);
    text += ',';
    AppendField(text, vote.person_code);
    text += ',';
    AppendField(text, vote.attribute);
    text += ',';
    text += ToString(vote.value);
    text += '\n';
  }
  WriteAtomically(path, [&](const fs::path& temp) { WriteTextFile(temp, text); });
}

}  // namespace tessera
