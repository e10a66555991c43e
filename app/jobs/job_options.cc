#include "app/jobs/job_options.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/util/error.h"

namespace tessera {
namespace {

// Shortest text that reads back as the same double.
std::string NumberText(double value) {
  char buffer[32];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return error == std::errc() ? std::string(buffer, end) : std::to_string(value);
}

template <typename T>
std::string JoinIntegers(const std::vector<T>& values) {
  std::string out;
  for (size_t i = 0; i < values.size(); ++i) out += (i > 0 ? "," : "") + std::to_string(values[i]);
  return out;
}

}  // namespace

int64_t ParseInteger(const std::string& option, const std::string& text) {
  int64_t value = 0;
  const char* end = text.data() + text.size();
  const auto [at, error] = std::from_chars(text.data(), end, value);
  if (text.empty() || error != std::errc() || at != end)
    throw InputError(option, "'" + text + "' is not a whole number");
  return value;
}

double ParseNumber(const std::string& option, const std::string& text) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [at, error] = std::from_chars(text.data(), end, value);
  if (text.empty() || error != std::errc() || at != end || !std::isfinite(value))
    throw InputError(option, "'" + text + "' is not a number");
  return value;
}

std::vector<std::string> SplitCommas(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

void JobOptions::Path(const std::string& name, std::filesystem::path& target,
                      const std::string& help, OptionKind kind, bool required) {
  Add({name,
       kind,
       help,
       {},
       required,
       [&target] { return target.string(); },
       [&target](const std::string& text) { target = text; }});
}

void JobOptions::Text(const std::string& name, std::string& target, const std::string& help,
                      bool required) {
  Add({name,
       OptionKind::kText,
       help,
       {},
       required,
       [&target] { return target; },
       [&target](const std::string& text) { target = text; }});
}

void JobOptions::Integer(const std::string& name, int& target, const std::string& help) {
  Add({name,
       OptionKind::kInteger,
       help,
       {},
       false,
       [&target] { return std::to_string(target); },
       [&target, name](const std::string& text) {
         const int64_t value = ParseInteger(name, text);
         if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max())
           throw InputError(name, "is out of range");
         target = static_cast<int>(value);
       }});
}

void JobOptions::Integer(const std::string& name, int64_t& target, const std::string& help) {
  Add({name,
       OptionKind::kInteger,
       help,
       {},
       false,
       [&target] { return std::to_string(target); },
       [&target, name](const std::string& text) { target = ParseInteger(name, text); }});
}

void JobOptions::Integer(const std::string& name, uint64_t& target, const std::string& help) {
  Add({name,
       OptionKind::kInteger,
       help,
       {},
       false,
       [&target] { return std::to_string(target); },
       [&target, name](const std::string& text) {
         const int64_t value = ParseInteger(name, text);
         if (value < 0) throw InputError(name, "must be 0 or more");
         target = static_cast<uint64_t>(value);
       }});
}

void JobOptions::Threads(int& features, int& learner, const std::string& help) {
  Add({"--threads",
       OptionKind::kInteger,
       help,
       {},
       false,
       [&features] { return std::to_string(features); },
       [&features, &learner](const std::string& text) {
         const int64_t threads = ParseInteger("--threads", text);
         if (threads < 0 || threads > 4096)
           throw InputError("--threads", "must be 0 (one per core) or more");
         features = learner = static_cast<int>(threads);
       }});
}

void JobOptions::Number(const std::string& name, double& target, const std::string& help) {
  Add({name,
       OptionKind::kNumber,
       help,
       {},
       false,
       [&target] { return NumberText(target); },
       [&target, name](const std::string& text) { target = ParseNumber(name, text); }});
}

void JobOptions::Flag(const std::string& name, bool& target, const std::string& help) {
  Add({name,
       OptionKind::kFlag,
       help,
       {},
       false,
       [&target] { return std::string(target ? "true" : "false"); },
       [&target, name](const std::string& text) {
         if (text != "true" && text != "false") throw InputError(name, "is true or false");
         target = text == "true";
       }});
}

void JobOptions::Choice(const std::string& name, std::string& target,
                        std::vector<std::string> choices, const std::string& help) {
  Add({name, OptionKind::kChoice, help, choices, false, [&target] { return target; },
       [&target, name, choices](const std::string& text) {
         std::string words;
         for (const std::string& c : choices) {
           if (c == text) {
             target = text;
             return;
           }
           words += (words.empty() ? "" : ", ") + c;
         }
         throw InputError(name, "'" + text + "' is not one of " + words);
       }});
}

void JobOptions::Strings(const std::string& name, std::vector<std::string>& target,
                         const std::string& help) {
  Add({name,
       OptionKind::kList,
       help,
       {},
       false,
       [&target] {
         std::string out;
         for (size_t i = 0; i < target.size(); ++i) out += (i > 0 ? "," : "") + target[i];
         return out;
       },
       [&target](const std::string& text) { target = SplitCommas(text); }});
}

namespace {

template <typename T>
JobOption IntegerList(const std::string& name, std::vector<T>& target, const std::string& help) {
  return {name,
          OptionKind::kList,
          help,
          {},
          false,
          [&target] { return JoinIntegers(target); },
          [&target, name](const std::string& text) {
            target.clear();
            for (const std::string& item : SplitCommas(text))
              target.push_back(static_cast<T>(ParseInteger(name, item)));
          }};
}

}  // namespace

void JobOptions::Integers(const std::string& name, std::vector<int64_t>& target,
                          const std::string& help) {
  Add(IntegerList(name, target, help));
}

void JobOptions::Integers(const std::string& name, std::vector<int>& target,
                          const std::string& help) {
  Add(IntegerList(name, target, help));
}

void JobOptions::Paths(const std::string& name, std::vector<std::filesystem::path>& target,
                       const std::string& help, bool required) {
  Add({name,
       OptionKind::kPathList,
       help,
       {},
       required,
       [&target] {
         std::string out;
         for (const auto& p : target) out += (out.empty() ? "" : "\n") + p.string();
         return out;
       },
       [&target](const std::string& text) {
         target.clear();
         std::stringstream in(text);
         std::string line;
         while (std::getline(in, line))
           if (!line.empty()) target.emplace_back(line);
       }});
}

const JobOption& JobOptions::Find(const std::string& name) const {
  for (const JobOption& o : options_)
    if (o.name == name) return o;
  throw std::out_of_range("no option " + name);
}

std::map<std::string, std::string> JobOptions::Texts(const std::set<std::string>& leave_out) const {
  std::map<std::string, std::string> texts;
  for (const JobOption& o : options_)
    if (!leave_out.count(o.name)) texts[o.name] = o.value();
  return texts;
}

void JobOptions::Assign(const std::map<std::string, std::string>& texts,
                        const std::filesystem::path& where) const {
  for (const auto& [name, text] : texts) {
    try {
      Find(name).assign(text);
    } catch (const std::out_of_range&) {
      throw InputError(where, "the shards name an option this version has not: " + name);
    }
  }
}

}  // namespace tessera
