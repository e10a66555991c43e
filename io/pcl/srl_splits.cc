#include "io/pcl/srl_splits.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <set>

#include "core/util/error.h"
#include "io/pcl/srl_files.h"
#include "io/readers/reader_util.h"

namespace tessera {
namespace {

namespace fs = std::filesystem;

// `<path> <label>`; the path may hold spaces, the label is the last token. Parsed by hand:
// libstdc++'s std::regex recurses once per character matched, so a long line overflowed the
// stack (docs/RELIABILITY.md, Fuzzing).
bool SplitLine(const std::string& line, std::string& file, std::string& label) {
  constexpr const char* kBlank = " \t\r\n\f\v";
  const size_t first = line.find_first_not_of(kBlank);
  if (first == std::string::npos) return false;
  const size_t last = line.find_last_not_of(kBlank);
  const size_t gap = line.find_last_of(kBlank, last);
  if (gap == std::string::npos || gap < first) return false;
  const size_t file_end = line.find_last_not_of(kBlank, gap);
  file = fs::path(line.substr(first, file_end - first + 1)).filename().string();
  label = line.substr(gap + 1, last - gap);
  return true;
}

bool IsBlank(const std::string& line) {
  return line.find_first_not_of(" \t\r") == std::string::npos;
}

void ParseHeaderLine(const std::string& text, SplitList& list) {
  static const std::regex kCategory(R"(Category:\s*([A-Za-z0-9_]+))");
  static const std::regex kSeed(R"(Random seed:\s*(-?\d+))");
  const size_t start = text.find_first_not_of(" \t");
  list.header.push_back(start == std::string::npos ? std::string() : text.substr(start));
  // The fields sit at the start of a header line; a bounded prefix keeps std::regex's
  // recursion short on a long line.
  const std::string head = text.substr(0, 512);
  std::smatch match;
  if (std::regex_search(head, match, kCategory)) list.category = match[1];
  if (std::regex_search(head, match, kSeed)) {
    try {
      list.seed = std::stol(match[1]);
    } catch (const std::out_of_range&) {
    }
  }
}

SplitEntry ParseEntry(const fs::path& path, int number, const std::string& line) {
  std::string file, label;
  const auto where = [&](const std::string& what) {
    return InputError(readers::LineWhere(path, number), what);
  };
  if (!SplitLine(line, file, label)) throw where("expected '<path to cloud.pcd> <0/1>'");
  const auto name = srl::ParseCloudName(file);
  if (!name) throw where("'" + file + "' is not a person_XXX_S_F_cloud.pcd file");
  if (label != "0" && label != "1") throw where("label '" + label + "' is not 0 or 1");
  SplitEntry entry;
  entry.file_name = file;
  entry.person_code = srl::PersonCode(name->person);
  entry.sequence = name->sequence;
  entry.frame = name->frame;
  entry.label = label == "1" ? 1 : 0;
  return entry;
}

}  // namespace

bool IsSrlSplitList(const fs::path& path) {
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    if (IsBlank(line) || line[line.find_first_not_of(" \t")] == '#') continue;
    std::string file, label;
    return SplitLine(line, file, label) && srl::ParseCloudName(file) &&
           (label == "0" || label == "1");
  }
  return false;
}

SplitList ReadSrlSplitList(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot be opened");
  SplitList list;
  list.name = path.stem().string();
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (IsBlank(line)) continue;
    const size_t first = line.find_first_not_of(" \t");
    if (line[first] == '#') {
      ParseHeaderLine(line.substr(first + 1), list);
    } else {
      list.entries.push_back(ParseEntry(path, number, line));
    }
  }
  if (list.entries.empty()) throw InputError(path, "lists no samples");
  return list;
}

std::vector<int> SrlActiveSequences(const SplitList& list, const fs::path& file) {
  static const std::regex kActive(R"(Active sequences:\s*\[([^\]]*)\])");
  for (const std::string& line : list.header) {
    std::smatch match;
    if (!std::regex_search(line, match, kActive)) continue;
    const std::string inside = match[1].str();
    std::set<int> sequences;
    for (std::string_view item : readers::Split(inside, ',')) {
      const std::optional<long> n = readers::ParseLong(readers::Trim(item));
      if (!n || *n < 1 || *n > 9) {
        throw InputError(file,
                         "its 'Active sequences: [" + inside + "]' is not a list of sequences 1-9");
      }
      sequences.insert(static_cast<int>(*n));
    }
    return {sequences.begin(), sequences.end()};
  }
  return {};
}

namespace {

enum class Role { kNone, kTrain, kTest };

// "train", "gender_train", "fold-val" -> the role and the name without it ("", "gender", "fold").
Role RoleOf(const std::string& stem, std::string& rest) {
  static const std::pair<const char*, Role> kWords[] = {
      {"train", Role::kTrain}, {"test", Role::kTest}, {"val", Role::kTest}};
  for (const auto& [word, role] : kWords) {
    const std::string w = word;
    if (stem == w) {
      rest.clear();
      return role;
    }
    if (stem.size() > w.size() + 1 && stem.compare(stem.size() - w.size(), w.size(), w) == 0) {
      const char separator = stem[stem.size() - w.size() - 1];
      if (separator == '_' || separator == '-') {
        rest = stem.substr(0, stem.size() - w.size() - 1);
        return role;
      }
    }
  }
  return Role::kNone;
}

struct ListFile {
  fs::path path;
  SplitList list;
};

struct PairFiles {
  std::optional<ListFile> train, test;
};

std::string KeyOf(const fs::path& folder, const fs::path& file, const std::string& rest) {
  fs::path key = file.parent_path().lexically_relative(folder);
  if (key == ".") key.clear();
  if (!rest.empty()) key /= rest;
  return key.empty() ? readers::FolderName(folder) : key.generic_string();
}

std::string SequenceText(const std::vector<int>& sequences) {
  std::string text;
  for (int s : sequences) text += (text.empty() ? "" : ", ") + std::to_string(s);
  return "[" + text + "]";
}

// The .txt files of the folder and two levels of subfolders, sorted.
std::vector<fs::path> TextFiles(const fs::path& folder) {
  std::vector<fs::path> texts;
  const auto options = fs::directory_options::skip_permission_denied |
                       fs::directory_options::follow_directory_symlink;
  auto it = fs::recursive_directory_iterator(folder, options);
  for (; it != fs::recursive_directory_iterator(); ++it) {
    if (it->is_directory()) {
      if (it.depth() >= 2 || it->path().filename().string().rfind('.', 0) == 0) {
        it.disable_recursion_pending();
      }
    } else if (it->is_regular_file() && it->path().extension() == ".txt") {
      texts.push_back(it->path());
    }
  }
  std::sort(texts.begin(), texts.end());
  return texts;
}

void AddListFile(const fs::path& folder, const fs::path& file,
                 std::map<std::string, PairFiles>& pairs) {
  std::string rest;
  const Role role = RoleOf(file.stem().string(), rest);
  if (role == Role::kNone) {
    if (IsSrlSplitList(file)) {
      throw InputError(file,
                       "is a split list, but its name says neither train nor test (name it "
                       "<name>_train.txt and <name>_test.txt, or train.txt and val.txt)");
    }
    return;  // a README, groundtruth.txt, ...
  }
  ListFile list{file, ReadSrlSplitList(file)};
  PairFiles& pair = pairs[KeyOf(folder, file, rest)];
  std::optional<ListFile>& slot = role == Role::kTrain ? pair.train : pair.test;
  if (slot) {
    throw InputError(file, std::string("is a second ") +
                               (role == Role::kTrain ? "training" : "test") + " list beside " +
                               slot->path.filename().string() + " (one of each per pair)");
  }
  slot = std::move(list);
}

// The active sequences of the pair; checks that the headers agree and the entries keep to them.
std::vector<int> PairSequences(const ListFile& train, const ListFile& test) {
  const std::vector<int> a = SrlActiveSequences(train.list, train.path);
  const std::vector<int> b = SrlActiveSequences(test.list, test.path);
  if (!a.empty() && !b.empty() && a != b) {
    throw InputError(train.path, "its active sequences " + SequenceText(a) + " differ from " +
                                     SequenceText(b) + " of " + test.path.string());
  }
  std::vector<int> sequences = a.empty() ? b : a;
  const bool from_header = !sequences.empty();
  if (!from_header) {
    std::set<int> seen;
    for (const ListFile* f : {&train, &test}) {
      for (const SplitEntry& e : f->list.entries) seen.insert(e.sequence);
    }
    sequences.assign(seen.begin(), seen.end());
  }
  for (const ListFile* f : {&train, &test}) {
    for (const SplitEntry& e : f->list.entries) {
      if (std::find(sequences.begin(), sequences.end(), e.sequence) == sequences.end()) {
        throw InputError(f->path, "lists " + e.file_name + " of sequence " +
                                      std::to_string(e.sequence) + ", not one of its active " +
                                      "sequences " + SequenceText(sequences));
      }
    }
  }
  return sequences;
}

SrlSplitPair MakePair(const std::string& key, ListFile train, ListFile test) {
  for (const ListFile* f : {&train, &test}) {
    if (f->list.category.empty()) {
      throw InputError(f->path, "names no category (a '# Category: <attribute>, ...' header line)");
    }
  }
  if (train.list.category != test.list.category) {
    throw InputError(train.path, "its category '" + train.list.category + "' differs from '" +
                                     test.list.category + "' of " + test.path.string());
  }
  if (train.list.seed && test.list.seed && *train.list.seed != *test.list.seed) {
    throw InputError(train.path, "its random seed " + std::to_string(*train.list.seed) +
                                     " differs from " + std::to_string(*test.list.seed) + " of " +
                                     test.path.string());
  }
  SrlSplitPair pair;
  pair.key = key;
  pair.category = train.list.category;
  pair.sequences = PairSequences(train, test);
  pair.train_file = std::move(train.path);
  pair.test_file = std::move(test.path);
  pair.train = std::move(train.list);
  pair.test = std::move(test.list);
  return pair;
}

}  // namespace

std::vector<SrlSplitPair> ReadSrlSplitFolder(const fs::path& folder) {
  std::error_code ec;
  if (!fs::exists(folder, ec)) throw InputError(folder, "does not exist");
  if (!fs::is_directory(folder, ec)) throw InputError(folder, "is not a folder");
  std::map<std::string, PairFiles> files;
  for (const fs::path& text : TextFiles(folder)) AddListFile(folder, text, files);
  if (files.empty()) {
    throw InputError(folder,
                     "holds no SRL split lists (<name>_train.txt with <name>_test.txt or "
                     "<name>_val.txt, or <category>/<fold>/train.txt with val.txt)");
  }
  std::vector<SrlSplitPair> pairs;
  for (auto& [key, pair] : files) {
    if (!pair.test) {
      throw InputError(pair.train->path, "has no test list beside it (" +
                                             pair.train->path.filename().string() +
                                             " with train replaced by test or val)");
    }
    if (!pair.train) {
      throw InputError(pair.test->path, "has no training list beside it (" +
                                            pair.test->path.filename().string() +
                                            " with test or val replaced by train)");
    }
    pairs.push_back(MakePair(key, std::move(*pair.train), std::move(*pair.test)));
  }
  return pairs;
}

}  // namespace tessera
