#pragma once

// Private to the evaluate job: `--splits DIR`, the official SRL split lists as the rounds of an
// evaluation (docs/evaluation.md, Official split lists).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "core/evaluation/protocol.h"
#include "io/dataset/dataset_file.h"
#include "io/pcl/srl_splits.h"

namespace tessera {

// person_XXX_S_F_cloud.pcd as numbers: person XXX, sequence S, frame F.
using SrlName = std::tuple<int, int, int>;

// The SRL name of every sample of the dataset, as `tessera export --layout srl` writes the same
// samples: the person's 1-based row in /persons (or, when every person code of the file is an SRL
// code person_NNN, NNN), the SRL sequence (1 for a sample without one), and the sample's 1-based
// rank among that person's samples of that sequence in file order.
std::vector<SrlName> SrlNamesOf(const DatasetContents& contents);
std::string SrlFileName(const SrlName& name);  // person_093_1_2_cloud.pcd

// Subset of the protocol a pair's active sequences name: [1] seq1, [1,2,3] seq1-3, [1,2,3,4]
// seq1-4; nothing for other sets.
std::optional<Subset> SubsetOfSequences(const std::vector<int>& sequences);

// One list against the dataset.
struct ListMatch {
  int64_t listed = 0;                        // entries (a sample listed twice counts once)
  int64_t matched = 0;                       // found in the dataset
  int64_t unmatched = 0;                     // not found
  int64_t label_disagreements = 0;           // matched, and the dataset's label is not the list's
  std::vector<std::string> unmatched_names;  // the first few, for the warning
};

// One pair of lists: one round of its category on its subset.
struct SplitRound {
  std::string attribute;
  Subset subset = Subset::kSequence1;
  int round = 0;  // among the attribute's pairs of the same subset, in key order
  std::string key;
  std::filesystem::path train_file, test_file;
  std::optional<long> seed;
  std::vector<uint32_t> train, test;  // dataset rows of the matched entries, ascending
  std::vector<int8_t> labels;         // per dataset sample: the lists' label, -1 when not listed
  ListMatch train_match, test_match;
};

// The attributes a --splits run evaluates: `requested` when given (each must have lists), else
// the categories of the pairs, in the dataset's attribute order. Throws InputError naming the
// folder or the list whose category is not an attribute of the dataset.
std::vector<std::string> SplitAttributes(const std::vector<SrlSplitPair>& pairs,
                                         const DatasetContents& contents,
                                         const std::vector<std::string>& requested,
                                         const std::filesystem::path& folder,
                                         const std::filesystem::path& dataset);

// Matches the pairs of `attributes` to the dataset's samples by SRL name (`samples` are the
// protocol's view of the same rows). Throws InputError naming the file when a pair's sequences
// are not a subset of the protocol, nothing of a list matches, or a subject is on both sides.
std::vector<SplitRound> MatchSplitPairs(const std::vector<SrlSplitPair>& pairs,
                                        const std::vector<std::string>& attributes,
                                        const DatasetContents& contents,
                                        const std::vector<EvalSample>& samples,
                                        const std::filesystem::path& dataset);

// One line per list with unmatched entries or label disagreements.
std::vector<std::string> SplitWarnings(const std::vector<SplitRound>& rounds);

}  // namespace tessera
