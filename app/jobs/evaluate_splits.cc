#include "app/jobs/evaluate_splits.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>

#include "core/util/error.h"

namespace tessera {
namespace {

namespace fs = std::filesystem;

constexpr size_t kNamedUnmatched = 3;  // unmatched names a warning shows

// NNN of an SRL person code person_NNN, or nothing.
std::optional<int> SrlPersonNumber(const std::string& code) {
  const std::string prefix = "person_";
  if (code.size() <= prefix.size() || code.size() > prefix.size() + 6 ||
      code.compare(0, prefix.size(), prefix) != 0) {
    return std::nullopt;
  }
  int n = 0;
  for (size_t i = prefix.size(); i < code.size(); ++i) {
    if (code[i] < '0' || code[i] > '9') return std::nullopt;
    n = 10 * n + (code[i] - '0');
  }
  return n;
}

std::string Names(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& n : names) text += (text.empty() ? "" : ", ") + n;
  return text;
}

size_t AttributeIndex(const DatasetContents& contents, const std::string& attribute) {
  const auto& names = contents.header.attributes;
  return static_cast<size_t>(std::find(names.begin(), names.end(), attribute) - names.begin());
}

// Matches one list: its rows, their labels in `labels`, and the counts.
ListMatch MatchList(const SplitList& list, const std::map<SrlName, uint32_t>& row_of,
                    const std::vector<int8_t>& dataset_labels, std::vector<int8_t>& labels,
                    std::vector<uint32_t>& rows) {
  ListMatch match;
  std::set<SrlName> seen;
  for (const SplitEntry& e : list.entries) {
    const std::optional<int> person = SrlPersonNumber(e.person_code);
    const SrlName name{person.value_or(-1), e.sequence, e.frame};
    if (!seen.insert(name).second) continue;  // listed twice: the first line counts
    ++match.listed;
    const auto it = row_of.find(name);
    if (it == row_of.end()) {
      ++match.unmatched;
      if (match.unmatched_names.size() < kNamedUnmatched)
        match.unmatched_names.push_back(e.file_name);
      continue;
    }
    ++match.matched;
    rows.push_back(it->second);
    labels[it->second] = static_cast<int8_t>(e.label);
    if (dataset_labels[it->second] != e.label) ++match.label_disagreements;
  }
  std::sort(rows.begin(), rows.end());
  return match;
}

std::string SubjectName(const DatasetContents& contents, const EvalSample& sample) {
  const DatasetPerson& p = contents.persons[static_cast<size_t>(sample.person)];
  return p.subject.empty() ? p.code : p.subject;
}

// No subject on both sides of a pair (CheckDisjointSubjects, with the files named).
void CheckPairSubjects(const SplitRound& round, const DatasetContents& contents,
                       const std::vector<EvalSample>& samples) {
  std::map<int, uint32_t> train_subjects;
  for (uint32_t row : round.train) train_subjects.emplace(samples[row].subject, row);
  for (uint32_t row : round.test) {
    const auto it = train_subjects.find(samples[row].subject);
    if (it == train_subjects.end()) continue;
    const std::string train_person = contents.samples[it->second].person;
    const std::string test_person = contents.samples[row].person;
    throw InputError(
        round.train_file,
        "and " + round.test_file.string() + " put subject '" + SubjectName(contents, samples[row]) +
            "' on both sides (" +
            (train_person == test_person ? "person " + train_person
                                         : "persons " + train_person + " and " + test_person) +
            "): a subject must be in the training or the test list, not both");
  }
}

void RequireMatches(const ListMatch& match, const fs::path& file, const fs::path& dataset) {
  if (match.matched > 0) return;
  throw InputError(file, "none of its " + std::to_string(match.listed) + " samples is in " +
                             dataset.string() + " (e.g. " + match.unmatched_names.front() +
                             "; samples are named as `tessera export --layout srl` names them)");
}

}  // namespace

std::vector<SrlName> SrlNamesOf(const DatasetContents& contents) {
  const bool srl_codes =
      std::all_of(contents.persons.begin(), contents.persons.end(),
                  [](const DatasetPerson& p) { return SrlPersonNumber(p.code).has_value(); });
  std::map<std::string, int> number;
  for (const DatasetPerson& p : contents.persons) {
    number.emplace(p.code,
                   srl_codes ? *SrlPersonNumber(p.code) : static_cast<int>(number.size()) + 1);
  }
  std::map<std::pair<int, int>, int> frames;  // (person, sequence) -> samples so far
  std::vector<SrlName> names;
  names.reserve(contents.samples.size());
  for (const DatasetSample& s : contents.samples) {
    const int person = number.at(s.person);
    const int sequence = s.sequence > 0 ? s.sequence : 1;
    names.emplace_back(person, sequence, ++frames[{person, sequence}]);
  }
  return names;
}

std::string SrlFileName(const SrlName& name) {
  char text[64];
  std::snprintf(text, sizeof text, "person_%03d_%d_%d_cloud.pcd", std::get<0>(name),
                std::get<1>(name), std::get<2>(name));
  return text;
}

std::optional<Subset> SubsetOfSequences(const std::vector<int>& sequences) {
  if (sequences == std::vector<int>{1}) return Subset::kSequence1;
  if (sequences == std::vector<int>{1, 2, 3}) return Subset::kSequences1To3;
  if (sequences == std::vector<int>{1, 2, 3, 4}) return Subset::kSequences1To4;
  return std::nullopt;
}

std::vector<std::string> SplitAttributes(const std::vector<SrlSplitPair>& pairs,
                                         const DatasetContents& contents,
                                         const std::vector<std::string>& requested,
                                         const fs::path& folder, const fs::path& dataset) {
  const std::vector<std::string>& known = contents.header.attributes;
  for (const std::string& a : requested) {
    if (std::none_of(pairs.begin(), pairs.end(),
                     [&](const SrlSplitPair& p) { return p.category == a; })) {
      throw InputError(folder, "has no split lists of category '" + a + "'");
    }
  }
  std::vector<std::string> attributes;
  for (const std::string& a : known) {
    const bool wanted = requested.empty()
                            ? std::any_of(pairs.begin(), pairs.end(),
                                          [&](const SrlSplitPair& p) { return p.category == a; })
                            : std::find(requested.begin(), requested.end(), a) != requested.end();
    if (wanted) attributes.push_back(a);
  }
  for (const SrlSplitPair& p : pairs) {
    const bool asked = requested.empty() ||
                       std::find(requested.begin(), requested.end(), p.category) != requested.end();
    if (asked && std::find(known.begin(), known.end(), p.category) == known.end()) {
      throw InputError(p.train_file, "its category '" + p.category + "' is not an attribute of " +
                                         dataset.string() + " (it has " + Names(known) + ")");
    }
  }
  return attributes;
}

std::vector<SplitRound> MatchSplitPairs(const std::vector<SrlSplitPair>& pairs,
                                        const std::vector<std::string>& attributes,
                                        const DatasetContents& contents,
                                        const std::vector<EvalSample>& samples,
                                        const fs::path& dataset) {
  const std::vector<SrlName> names = SrlNamesOf(contents);
  std::map<SrlName, uint32_t> row_of;
  for (uint32_t row = 0; row < names.size(); ++row) row_of.emplace(names[row], row);
  std::map<std::pair<std::string, Subset>, int> rounds;  // (attribute, subset) -> pairs so far
  std::vector<SplitRound> out;
  for (const SrlSplitPair& pair : pairs) {  // sorted by key
    if (std::find(attributes.begin(), attributes.end(), pair.category) == attributes.end()) {
      continue;
    }
    const std::optional<Subset> subset = SubsetOfSequences(pair.sequences);
    if (!subset) {
      std::string text;
      for (int s : pair.sequences) text += (text.empty() ? "" : ", ") + std::to_string(s);
      throw InputError(pair.train_file, "its active sequences [" + text +
                                            "] are not a subset of the protocol ([1] seq1, "
                                            "[1, 2, 3] seq1-3, [1, 2, 3, 4] seq1-4)");
    }
    SplitRound round;
    round.attribute = pair.category;
    round.subset = *subset;
    round.round = rounds[{pair.category, *subset}]++;
    round.key = pair.key;
    round.train_file = pair.train_file;
    round.test_file = pair.test_file;
    round.seed = pair.train.seed ? pair.train.seed : pair.test.seed;
    round.labels.assign(contents.samples.size(), -1);
    const std::vector<int8_t>& dataset_labels =
        contents.sample_labels[AttributeIndex(contents, pair.category)];
    round.train_match = MatchList(pair.train, row_of, dataset_labels, round.labels, round.train);
    round.test_match = MatchList(pair.test, row_of, dataset_labels, round.labels, round.test);
    RequireMatches(round.train_match, round.train_file, dataset);
    RequireMatches(round.test_match, round.test_file, dataset);
    CheckPairSubjects(round, contents, samples);
    out.push_back(std::move(round));
  }
  return out;
}

std::vector<std::string> SplitWarnings(const std::vector<SplitRound>& rounds) {
  std::vector<std::string> warnings;
  auto add = [&](const fs::path& file, const ListMatch& m) {
    if (m.unmatched > 0) {
      warnings.push_back(
          file.string() + ": " + std::to_string(m.unmatched) + " of " + std::to_string(m.listed) +
          " listed samples are not in the dataset (" + Names(m.unmatched_names) +
          (m.unmatched > static_cast<int64_t>(kNamedUnmatched) ? ", ..." : "") + ")");
    }
    if (m.label_disagreements > 0) {
      warnings.push_back(file.string() + ": " + std::to_string(m.label_disagreements) + " of " +
                         std::to_string(m.matched) +
                         " matched samples have another label in the dataset (the list's is used)");
    }
  };
  for (const SplitRound& r : rounds) {
    add(r.train_file, r.train_match);
    add(r.test_file, r.test_match);
  }
  return warnings;
}

}  // namespace tessera
