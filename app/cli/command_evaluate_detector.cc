// evaluate-detector: the second paper's Table 2 for each configuration and PCL's peer.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <sstream>

#include "app/cli/commands.h"
#include "app/jobs/evaluate_detector_job.h"
#include "core/detection/detector_model.h"
#include "core/util/error.h"

namespace tessera::cli {
namespace {

using evaluation::Count;
using nlohmann::json;

// Table 2 of the second paper (CAD-60 persons 1-4), mean over its four persons.
struct PaperFigures {
  const char* features;
  double precision, recall;
};
constexpr PaperFigures kPaper[] = {
    {"frontal", 0.783, 0.951}, {"width", 0.753, 0.958}, {"both", 0.804, 0.922}};

json CountJson(const Count& c) {
  return {{"rate", c.Rate()}, {"hits", c.hits}, {"total", c.total}};
}

template <typename Key>
json MapJson(const std::map<Key, Count>& m) {
  json out = json::object();
  for (const auto& [k, c] : m) {
    std::ostringstream key;
    key << k;
    out[key.str()] = CountJson(c);
  }
  return out;
}

json DetectorJson(const EvaluatedDetector& d) {
  const evaluation::DetectionTally& t = d.tally;
  json j = {
      {"name", d.name},
      {"recall", CountJson(t.recall_main)},
      {"precision", CountJson(t.precision_main)},
      {"f1", t.F1Main()},
      {"recall_all", CountJson(t.recall_all)},
      {"precision_all", CountJson(t.precision_all)},
      {"recall_by_person", MapJson(t.recall_by_person)},
      {"recall_by_category", MapJson(t.recall_by_category)},
      {"precision_by_recording", MapJson(t.precision_by_recording)},
      {"recall_by_distance_m", MapJson(t.recall_by_distance)},
      {"precision_by_distance_m", MapJson(t.precision_by_distance)},
      {"recall_by_visible_tenth", MapJson(t.recall_by_visible)},
      {"detections_on_mannequins", t.mannequin_detections},
      {"detections_on_dolls", t.doll_detections},
      {"hands", {{"recall", CountJson(t.hand_recall)}, {"precision", CountJson(t.hand_precision)}}},
      {"seconds_per_frame", d.seconds_per_frame}};
  if (d.name != "pcl")
    j["svm"] = {
        {"c", d.svm.c}, {"gamma", d.svm.gamma}, {"support_vectors", d.svm.svm.SupportVectors()}};
  return j;
}

json ResultJson(const EvaluateDetectorResult& r) {
  json detectors = json::array();
  for (const EvaluatedDetector& d : r.detectors) detectors.push_back(DetectorJson(d));
  json paper = json::array();
  for (const PaperFigures& p : kPaper)
    paper.push_back({{"features", p.features}, {"precision", p.precision}, {"recall", p.recall}});
  return {{"train_recordings", r.train_recordings},
          {"test_recordings", r.test_recordings},
          {"train_frames", r.train_frames},
          {"test_frames", r.test_frames},
          {"candidates", r.candidates},
          {"positives", r.positives},
          {"left_out_on_mannequins", r.on_mannequins},
          {"detectors", detectors},
          {"paper_table2_mean", paper},
          {"seconds", r.seconds}};
}

std::string Cell(const Count& c) {
  if (c.total == 0) return "-";
  char text[32];
  std::snprintf(text, sizeof text, "%.3f (%lld)", c.Rate(), static_cast<long long>(c.total));
  return text;
}

int g_column = 15;  // wide enough for the longest configuration name

void Row(const std::string& label, const std::vector<std::string>& cells) {
  std::printf("  %-24s", label.c_str());
  for (const std::string& c : cells) std::printf(" %-*s", g_column, c.c_str());
  std::printf("\n");
}

template <typename Key, typename Label>
void Rows(const EvaluateDetectorResult& r, std::map<Key, Count> evaluation::DetectionTally::*m,
          Label label) {
  std::set<Key> keys;
  for (const EvaluatedDetector& d : r.detectors)
    for (const auto& [k, c] : d.tally.*m) keys.insert(k);
  for (const Key& k : keys) {
    std::vector<std::string> cells;
    for (const EvaluatedDetector& d : r.detectors) {
      const auto it = (d.tally.*m).find(k);
      cells.push_back(it == (d.tally.*m).end() ? "-" : Cell(it->second));
    }
    Row(label(k), cells);
  }
}

void PrintResult(const EvaluateDetectorResult& r) {
  std::printf(
      "training: %zu recordings, %lld frames, %lld candidates (%lld persons, %lld on "
      "mannequins left out); test: %zu recordings, %lld frames\n",
      r.train_recordings.size(), static_cast<long long>(r.train_frames),
      static_cast<long long>(r.candidates), static_cast<long long>(r.positives),
      static_cast<long long>(r.on_mannequins), r.test_recordings.size(),
      static_cast<long long>(r.test_frames));
  std::vector<std::string> names;
  for (const EvaluatedDetector& d : r.detectors) {
    names.push_back(d.name);
    g_column = std::max(g_column, static_cast<int>(d.name.size()) + 1);
  }
  std::printf("\nTable 2: recall per person (standing and walking at 1-5 m, head seen)\n");
  Row("", names);
  Rows(r, &evaluation::DetectionTally::recall_by_person, [](const std::string& k) { return k; });
  auto all = [&](auto field) {
    std::vector<std::string> cells;
    for (const EvaluatedDetector& d : r.detectors) cells.push_back(Cell(d.tally.*field));
    return cells;
  };
  Row("recall", all(&evaluation::DetectionTally::recall_main));
  Row("precision (at 1-5 m)", all(&evaluation::DetectionTally::precision_main));
  std::vector<std::string> f1;
  for (const EvaluatedDetector& d : r.detectors) {
    char text[16];
    std::snprintf(text, sizeof text, "%.3f", d.tally.F1Main());
    f1.push_back(text);
  }
  Row("F1", f1);
  std::printf("  the paper's Table 2 (CAD-60, mean of its 4 persons): ");
  for (const PaperFigures& p : kPaper)
    std::printf("%s precision %.3f recall %.3f; ", p.features, p.precision, p.recall);
  std::printf("\n\nrecall by category\n");
  Rows(r, &evaluation::DetectionTally::recall_by_category, [](const std::string& k) { return k; });
  std::printf("\nprecision per test recording (all distances)\n");
  Rows(r, &evaluation::DetectionTally::precision_by_recording,
       [](const std::string& k) { return k; });
  std::printf("\nrecall by distance (standing and walking, head seen)\n");
  Rows(r, &evaluation::DetectionTally::recall_by_distance,
       [](int k) { return std::to_string(k) + "-" + std::to_string(k + 1) + " m"; });
  std::printf("\nprecision by distance of the detection\n");
  Rows(r, &evaluation::DetectionTally::precision_by_distance,
       [](int k) { return std::to_string(k) + "-" + std::to_string(k + 1) + " m"; });
  std::printf("\nrecall by visible fraction (standing and walking)\n");
  Rows(r, &evaluation::DetectionTally::recall_by_visible, [](int k) {
    char text[16];
    std::snprintf(text, sizeof text, "%.1f-%.1f", k / 10.0, (k + 1) / 10.0);
    return std::string(text);
  });
  std::printf(
      "\nhands of frontal persons held >= 0.25 m from the body's axis (the paper: recall "
      "0.73, precision 0.79)\n");
  // PCL's detector finds no hands: its cells stay empty.
  auto hands = [&](auto field) {
    std::vector<std::string> cells = all(field);
    for (size_t k = 0; k < r.detectors.size(); ++k)
      if (r.detectors[k].name.rfind("pcl", 0) == 0) cells[k] = "-";
    return cells;
  };
  Row("recall", hands(&evaluation::DetectionTally::hand_recall));
  Row("precision", hands(&evaluation::DetectionTally::hand_precision));
  std::printf("\nnot counted as false positives\n");
  std::vector<std::string> on_mannequins, on_dolls, times;
  for (const EvaluatedDetector& d : r.detectors) {
    on_mannequins.push_back(std::to_string(d.tally.mannequin_detections));
    on_dolls.push_back(std::to_string(d.tally.doll_detections));
    char text[32];
    std::snprintf(text, sizeof text, "%.1f ms", 1000.0 * d.seconds_per_frame);
    times.push_back(text);
  }
  Row("detections on mannequins", on_mannequins);
  Row("detections on dolls", on_dolls);
  std::vector<std::string> dolls;
  for (const EvaluatedDetector& d : r.detectors) {
    if (d.doll_scores.empty()) {
      dolls.push_back("-");
      continue;
    }
    char text[48];
    std::snprintf(text, sizeof text, "%zu, best %+.2f", d.doll_scores.size(),
                  *std::max_element(d.doll_scores.begin(), d.doll_scores.end()));
    dolls.push_back(text);
  }
  Row("candidates on dolls", dolls);
  for (const EvaluatedDetector& d : r.detectors)
    if (d.name.rfind("pcl", 0) == 0)
      std::printf("  (%s: HOG confidence at least %.1f)\n", d.name.c_str(), d.pcl_threshold);
  std::printf("\n");
  Row("time per frame", times);
  std::printf("evaluated in %.1f s\n", r.seconds);
}

}  // namespace

void RegisterEvaluateDetector(CLI::App& app, Context& context) {
  auto* cmd = app.add_subcommand(
      "evaluate-detector",
      "the detector's evaluation (the second paper's Table 2) against PCL's, on a 60/40 split");
  AddProjectOptions(*cmd, context);
  struct Args {
    EvaluateDetectorOptions options;
    std::vector<std::string> features, detectors, coefficients;
  };
  auto args = std::make_shared<Args>();
  EvaluateDetectorOptions& o = args->options;
  cmd->add_option("--features", args->features,
                  "configurations, comma-separated: frontal, width, both (default: all three)")
      ->delimiter(',')
      ->allow_extra_args(false);
  cmd->add_option("--coefficients", args->coefficients,
                  "complex (default), magnitude, or both comma-separated")
      ->delimiter(',')
      ->allow_extra_args(false);
  cmd->add_option("--detector", args->detectors, "own, pcl (default: both)")
      ->delimiter(',')
      ->allow_extra_args(false);
  cmd->add_option("--seed", o.seed, "seed of the split (default 1)");
  cmd->add_option("--frame-step", o.frame_step, "every N-th frame (default 1)");
  cmd->add_option("--threads", o.threads, "threads (default: one per core)");
  cmd->callback([&context, args] {
    EvaluateDetectorOptions options = args->options;
    options.project = context.ProjectPath();
    if (!args->features.empty()) {
      options.features.clear();
      for (const std::string& f : args->features) {
        try {
          options.features.push_back(detection::ParseFeatureKind(f));
        } catch (const std::invalid_argument& e) {
          throw InputError("--features", e.what());
        }
      }
    }
    if (!args->coefficients.empty()) {
      options.forms.clear();
      for (const std::string& c : args->coefficients) {
        if (c != "complex" && c != "magnitude")
          throw InputError("--coefficients", "'" + c + "' is not complex or magnitude");
        options.forms.push_back(c == "complex" ? detection::CoefficientForm::kComplex
                                               : detection::CoefficientForm::kMagnitude);
      }
    }
    if (!args->detectors.empty()) {
      options.own = options.pcl = false;
      for (const std::string& d : args->detectors) {
        if (d == "own") {
          options.own = true;
        } else if (d == "pcl") {
          options.pcl = true;
        } else {
          throw InputError("--detector", "'" + d + "' is not own or pcl");
        }
      }
    }
    const EvaluateDetectorResult r = [&] {
      TerminalProgress progress(context);
      return RunEvaluateDetector(options, progress, context.stop.get_token());
    }();
    if (context.json) {
      PrintJson(ResultJson(r));
    } else if (!context.quiet) {
      PrintResult(r);
    }
  });
}

}  // namespace tessera::cli
