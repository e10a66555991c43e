#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace tessera {

// Bad input from the user: a file that is missing or malformed, an option out of range. The CLI
// prints it as `tessera: error: <where>: <what>` and exits with status 2. Anything else that is
// thrown is an internal failure (status 1).
class InputError : public std::runtime_error {
 public:
  InputError(std::string where, const std::string& what)
      : std::runtime_error(what), where_(std::move(where)) {}
  InputError(const std::filesystem::path& file, const std::string& what)
      : InputError(file.string(), what) {}
  InputError(const char* where, const std::string& what) : InputError(std::string(where), what) {}

  // The file, option or object the problem is about (may be empty).
  const std::string& where() const { return where_; }

 private:
  std::string where_;
};

// The one line the CLI prints after `tessera: error: ` and the Studio shows: "<where>: <what>".
inline std::string ErrorLine(const std::string& where, const std::string& what) {
  return where.empty() ? what : where + ": " + what;
}

// The user asked a long job to stop; not an error, but the job's output is not written.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};

}  // namespace tessera
