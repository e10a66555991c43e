#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "io/readers/recording.h"

namespace tessera {

// Whether `path` is an official SRL split list: its first line that is not a `#` comment reads
// `<path to person_XXX_S_F_cloud.pcd> <0/1>`. Cheap: reads up to that line.
bool IsSrlSplitList(const std::filesystem::path& path);

// Parses a split list: `#` header lines ("Category: long_hair, Random seed: 2000 - ..."), then one
// `<path> <0/1>` line per sample. Throws InputError naming the file and line of a malformed one.
SplitList ReadSrlSplitList(const std::filesystem::path& path);

// The sequences of a list's "Active sequences: [1, 2, 3]" header, ascending; empty when the
// header names none. Throws InputError naming `file` when the brackets hold something else.
std::vector<int> SrlActiveSequences(const SplitList& list, const std::filesystem::path& file);

// A training list and the list its models are tested on, as the official lists come: a folder
// per category and fold holding `train.txt` and `val.txt` (the paper's test side), or one folder
// of `<name>_train.txt` with `<name>_test.txt` (or `<name>_val.txt`).
struct SrlSplitPair {
  std::string key;  // what both names share without train/test: "gender/fold2000"
  std::filesystem::path train_file, test_file;
  SplitList train, test;
  std::string category;        // of both headers
  std::vector<int> sequences;  // the active sequences of the headers, else those the entries hold
};

// Every pair of split lists in `folder` and in its subfolders down to two levels, sorted by key.
// A `.txt` whose name ends in train, test or val (after `_` or `-`, or alone) must be a split list;
// another `.txt` that reads like one is refused too, so no list is silently left out; any other
// file is ignored. Throws InputError naming the folder or the file: the folder is missing or holds
// no lists, a list is malformed, a list has no partner or two, the partners name different
// categories, seeds or active sequences, or an entry's sequence is not an active one.
std::vector<SrlSplitPair> ReadSrlSplitFolder(const std::filesystem::path& folder);

}  // namespace tessera
