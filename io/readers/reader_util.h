#pragma once

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

// Small text helpers the index builders share: every message names the file, and the line where
// there is one.
namespace tessera::readers {

// Throws InputError unless `folder` is an existing folder; `format` names the reader.
void RequireFolder(const std::filesystem::path& folder, const std::string& format);
std::string FolderName(const std::filesystem::path& folder);

// "file:line", the `where` of an error about one line.
std::string LineWhere(const std::filesystem::path& file, long line);

// Reads a text file line by line, counting lines from 1; InputError when it cannot be opened.
class LineReader {
 public:
  explicit LineReader(const std::filesystem::path& file);
  // The next line without its line break (and without a trailing '\r'); false at the end.
  bool Next(std::string& line);
  long number() const { return number_; }
  std::string where() const { return LineWhere(file_, number_); }
  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
  std::ifstream in_;
  long number_ = 0;
};

std::string_view Trim(std::string_view text);
std::vector<std::string_view> SplitWhitespace(std::string_view text);
std::vector<std::string_view> Split(std::string_view text, char separator);

// The whole of `text` (after trimming) as a number, or nothing.
std::optional<double> ParseDouble(std::string_view text);
std::optional<long> ParseLong(std::string_view text);

// A path from an index file must stay inside the recording (docs/design.md: paths relative to the
// root).
std::optional<std::filesystem::path> RelativeInside(std::string_view text);

}  // namespace tessera::readers
