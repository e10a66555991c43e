#include "app/jobs/evaluate_results.h"

#include <algorithm>

namespace tessera {
namespace {

using nlohmann::json;

json Number(double v) { return std::isnan(v) ? json(nullptr) : json(v); }

json CountsJson(const BinaryCounts& c) {
  return {{"accuracy", Number(c.Accuracy())},
          {"ma", Number(c.BalancedAccuracy())},
          {"f1", Number(c.F1())},
          {"tp", c.tp},
          {"tn", c.tn},
          {"fp", c.fp},
          {"fn", c.fn}};
}

json CellRoundJson(const CellRound& r) {
  json j = {{"round", r.round}};
  if (!r.split.empty()) j["split"] = r.split;
  if (!r.skipped.empty()) {
    j["skipped"] = r.skipped;
    return j;
  }
  j["accuracy"] = Number(r.accuracy);
  j["balanced_test_samples"] = r.balanced.total();
  j["frames"] = CountsJson(r.frames);
  j["persons"] = CountsJson(r.persons);
  j["train_samples"] = r.train_samples;
  j["train_accuracy"] = Number(r.train_accuracy);
  if (!r.voxels.empty()) {
    json voxels = json::object();
    for (const auto& [voxel, stumps] : r.voxels) voxels[std::to_string(voxel)] = stumps;
    j["voxels"] = voxels;
  }
  return j;
}

// Mean ± std over the rounds that have a result, of the report's figures.
json SummaryJson(const std::vector<CellRound>& rounds) {
  auto summary = [&](auto value_of) {
    std::vector<double> values;
    for (const CellRound& r : rounds) {
      if (r.skipped.empty()) values.push_back(value_of(r));
    }
    const MeanStd s = Summarise(values);
    if (s.n == 0) return json(nullptr);
    return json{{"mean", s.mean}, {"std", s.std}, {"n", s.n}};
  };
  // The paper's Fig. 4 pools its rounds' test frames (docs/evaluation.md, Subsets).
  BinaryCounts pooled;
  for (const CellRound& r : rounds) {
    if (!r.skipped.empty()) continue;
    pooled.tp += r.balanced.tp;
    pooled.tn += r.balanced.tn;
    pooled.fp += r.balanced.fp;
    pooled.fn += r.balanced.fn;
  }
  return {{"accuracy", summary([](const CellRound& r) { return r.accuracy; })},
          {"pooled_accuracy", Number(pooled.Accuracy())},
          {"frame_ma", summary([](const CellRound& r) { return r.frames.BalancedAccuracy(); })},
          {"frame_f1", summary([](const CellRound& r) { return r.frames.F1(); })},
          {"person_accuracy", summary([](const CellRound& r) { return r.persons.Accuracy(); })},
          {"person_ma", summary([](const CellRound& r) { return r.persons.BalancedAccuracy(); })},
          {"person_f1", summary([](const CellRound& r) { return r.persons.F1(); })},
          {"train_accuracy", summary([](const CellRound& r) { return r.train_accuracy; })}};
}

// One cell of one attribute: every round, run or skipped; `skipped` says why when none ran.
json CellJson(const AttributeRun& run, const std::string& key, bool splits) {
  static const std::vector<CellRound> kNone;
  const auto found = run.rounds.find(key);
  const std::vector<CellRound>& rounds = found == run.rounds.end() ? kNone : found->second;
  json round_list = json::array();
  int64_t skipped = 0;
  for (const CellRound& r : rounds) {
    round_list.push_back(CellRoundJson(r));
    skipped += r.skipped.empty() ? 0 : 1;
  }
  json reason = nullptr;
  if (rounds.empty()) {
    reason = splits ? kSkipNoSplitLists : "not_run";
  } else if (skipped == static_cast<int64_t>(rounds.size())) {
    reason = rounds.front().skipped;
  }
  json usage = json::object();
  if (const auto u = run.usage.find(key); u != run.usage.end()) {
    for (const auto& [feature, n] : u->second) usage[feature] = n;
  }
  json bins = json::array();
  if (const auto b = run.distance_bins.find(key); b != run.distance_bins.end()) {
    for (const auto& [bin, value] : b->second.items()) bins.push_back(value);
  }
  const auto models = run.models.find(key);
  return {{"rounds", round_list},
          {"summary", SummaryJson(rounds)},
          {"models", models == run.models.end() ? 0 : models->second},
          {"skipped_rounds", skipped},
          {"skipped", reason},
          {"feature_usage", usage},
          {"distance_bins", bins}};
}

// Persons per label of an attribute (Fig. 3's n_pos and n_neg).
json PersonCounts(const DatasetContents& contents, const std::string& attribute) {
  const auto& names = contents.header.attributes;
  const auto index =
      static_cast<size_t>(std::find(names.begin(), names.end(), attribute) - names.begin());
  int64_t yes = 0, no = 0, other = 0;
  for (const DatasetPerson& p : contents.persons) {
    const int8_t label = p.labels[index];
    ++(label == 1 ? yes : label == 0 ? no : other);
  }
  return {{"yes", yes}, {"no", no}, {"unlabelled", other}};
}

json MatchJson(const ListMatch& m) {
  return {{"listed", m.listed},
          {"matched", m.matched},
          {"unmatched", m.unmatched},
          {"label_disagreements", m.label_disagreements}};
}

// --splits: what each pair of lists of the attribute gave.
json AttributeSplitsJson(const std::vector<SplitRound>& rounds, const std::string& attribute) {
  json list = json::array();
  for (const SplitRound& r : rounds) {
    if (r.attribute != attribute) continue;
    list.push_back({{"key", r.key},
                    {"subset", SubsetKey(r.subset)},
                    {"round", r.round},
                    {"seed", r.seed ? json(*r.seed) : json(nullptr)},
                    {"train_file", r.train_file.string()},
                    {"test_file", r.test_file.string()},
                    {"train", MatchJson(r.train_match)},
                    {"test", MatchJson(r.test_match)}});
  }
  return list;
}

json SplitsJson(const EvaluateOptions& options, const std::vector<SplitRound>& rounds) {
  if (options.splits.empty()) return nullptr;
  ListMatch total;
  for (const SplitRound& r : rounds) {
    for (const ListMatch* m : {&r.train_match, &r.test_match}) {
      total.listed += m->listed;
      total.matched += m->matched;
      total.unmatched += m->unmatched;
      total.label_disagreements += m->label_disagreements;
    }
  }
  json j = MatchJson(total);
  j["folder"] = std::filesystem::absolute(options.splits).lexically_normal().string();
  j["pairs"] = rounds.size();
  j["labels"] = "lists";
  return j;
}

// Rounds of the run: --rounds, or with --splits the most pairs of one attribute and subset.
int RoundCount(const EvaluateOptions& options, const std::vector<SplitRound>& rounds) {
  if (options.splits.empty()) return options.protocol.rounds;
  int most = 0;
  for (const SplitRound& r : rounds) most = std::max(most, r.round + 1);
  return most;
}

}  // namespace

void AddDistances(json& bins, const std::vector<EvalSample>& samples,
                  const std::vector<uint32_t>& rows, const std::vector<double>& scores,
                  const std::vector<int8_t>& labels) {
  for (size_t k = 0; k < rows.size(); ++k) {
    const double d = samples[rows[k]].distance;
    if (!std::isfinite(d)) continue;
    const std::string bin = std::to_string(static_cast<int>(std::floor(d / 0.5)));
    json& b = bins[bin];
    if (b.is_null()) b = {{"from", std::floor(d / 0.5) * 0.5}, {"n", 0}, {"right", 0}};
    b["n"] = b["n"].get<int64_t>() + 1;
    if ((scores[k] > 0.0 ? 1 : 0) == labels[rows[k]]) b["right"] = b["right"].get<int64_t>() + 1;
  }
}

json ResultsJson(const ResultsInput& in) {
  const EvaluateOptions& options = in.options;
  const bool splits = !options.splits.empty();
  json cell_list = json::array();
  for (const EvalCell& c : in.cells) {
    cell_list.push_back({{"key", c.Key()},
                         {"method", c.method},
                         {"features", c.features},
                         {"subset", SubsetKey(c.subset)},
                         {"subset_name", SubsetName(c.subset, options.protocol.far_distance)}});
  }
  json attributes = json::object();
  const DatasetContents& contents = in.data.dataset().contents();
  for (const AttributeRun& run : in.runs) {
    json per_cell = json::object();
    for (const EvalCell& c : in.cells) per_cell[c.Key()] = CellJson(run, c.Key(), splits);
    json a = {
        {"persons", PersonCounts(contents, run.attribute)},
        {"left_out", {{"too_few_votes", run.left_out.too_few_votes}, {"ties", run.left_out.ties}}},
        {"cells", per_cell}};
    if (splits) a["splits"] = AttributeSplitsJson(in.split_rounds, run.attribute);
    attributes[run.attribute] = std::move(a);
  }
  return {{"grid", options.grid},
          {"protocol", splits ? "srl_split_lists" : "random_subsampling"},
          {"rounds", RoundCount(options, in.split_rounds)},
          {"seed", options.protocol.seed},
          {"frame_step", splits ? 1 : options.protocol.frame_step},
          {"far_distance", options.protocol.far_distance},
          {"weak", options.learner.boost.weak_count},
          {"backend", options.learner.backend},
          {"boost", BoostKindName(options.learner.boost.kind)},
          {"hog_available", in.hog_available},
          {"samples", contents.samples.size()},
          {"persons", contents.persons.size()},
          {"subjects", in.data.subject_count()},
          {"splits", SplitsJson(options, in.split_rounds)},
          {"warnings", in.warnings},
          {"cells", cell_list},
          {"attributes", attributes}};
}

}  // namespace tessera
