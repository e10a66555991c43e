#include "app/jobs/evaluate_detector_job.h"

#include <chrono>
#include <limits>
#include <map>
#include <set>

#include "app/jobs/detect_job.h"
#include "app/jobs/detector_data.h"
#include "core/detection/detector_model.h"
#include "core/evaluation/recording_split.h"
#include "core/util/error.h"
#include "core/util/stopwatch.h"
#include "core/util/worker_pool.h"

namespace tessera {
namespace {

using Clock = std::chrono::steady_clock;

struct Configuration {
  std::string name;
  detection::DetectorModel model;
};

// What every configuration found in one test frame, and how long each took; PCL's detections
// with their confidence, before any threshold.
struct FrameOutcome {
  std::vector<std::vector<evaluation::FoundPerson>> found;
  std::vector<double> seconds;
  // Per configuration: the SVM score of every candidate, to see how a doll scores (Sec. 3.3).
  std::vector<std::vector<std::pair<Eigen::Vector3d, double>>> scores;
  std::vector<PclPersonDetection> pcl;
  double pcl_seconds = 0.0;
};

PclPeopleDetector& ThreadPcl() {
  thread_local PclPeopleDetector pcl([] {
    PclPeopleOptions o;
    o.min_confidence = -std::numeric_limits<double>::infinity();
    return o;
  }());
  return pcl;
}

std::vector<evaluation::FoundPerson> AboveThreshold(const std::vector<PclPersonDetection>& all,
                                                    double threshold) {
  std::vector<evaluation::FoundPerson> out;
  for (const PclPersonDetection& d : all)
    if (d.confidence >= threshold) out.push_back({d.head_top, {}});
  return out;
}

// PCL's threshold on its HOG confidence, chosen as the own detector's C and gamma are: the best
// F1 of the headline category on the training side (a grid of 0.1 from -3 to 2).
double TuneThreshold(const std::vector<evaluation::FrameTruth>& truth,
                     const std::vector<std::vector<PclPersonDetection>>& found,
                     const evaluation::DetectionCriteria& criteria) {
  double best = -1.5, best_f1 = -1.0;
  for (int step = -30; step <= 20; ++step) {
    const double threshold = step / 10.0;
    evaluation::DetectionTally tally;
    for (size_t i = 0; i < truth.size(); ++i)
      tally.Add(truth[i], AboveThreshold(found[i], threshold), criteria);
    if (tally.F1Main() > best_f1) {
      best_f1 = tally.F1Main();
      best = threshold;
    }
  }
  return best;
}

std::string ConfigurationName(detection::FeatureKind kind, detection::CoefficientForm form) {
  std::string name = std::string("own/") + detection::FeatureKindName(kind);
  if (form == detection::CoefficientForm::kMagnitude) name += "/magnitude";
  return name;
}

// Splits the recordings by their persons (the ground truth's codes in their frames).
std::vector<bool> Split(const std::vector<RecordingRow>& recordings,
                        const std::vector<FrameSelection>& frames,
                        const std::vector<evaluation::FrameTruth>& truth,
                        const EvaluateDetectorOptions& o) {
  std::map<int64_t, std::set<std::string>> codes;
  for (size_t i = 0; i < frames.size(); ++i)
    for (const evaluation::TruthPerson& p : truth[i].persons)
      codes[frames[i].recording->id].insert(p.person);
  std::vector<std::vector<std::string>> persons;
  for (const RecordingRow& r : recordings)
    persons.emplace_back(codes[r.id].begin(), codes[r.id].end());
  return evaluation::SplitRecordingsByPerson(persons, o.test_share, o.seed);
}

std::vector<Configuration> Train(const LabelledCandidates& data, const EvaluateDetectorOptions& o,
                                 EvaluateDetectorResult& result, ProgressSink& progress,
                                 const std::stop_token& stop) {
  std::vector<Configuration> out;
  if (!o.own) return out;
  for (const detection::CoefficientForm form : o.forms) {
    for (const detection::FeatureKind kind : o.features) {
      Configuration c{ConfigurationName(kind, form), {}};
      progress.Report("training " + c.name, static_cast<int64_t>(out.size()), 0);
      c.model.options = o.detector;
      c.model.options.features.kind = kind;
      c.model.options.features.form = form;
      detection::SvmTrainingOptions svm = o.svm;
      svm.threads = o.threads;
      EvaluatedDetector e;
      e.name = c.name;
      e.svm = TrainDetectorSvm(data, c.model.options.features, svm, stop);
      c.model.svm = e.svm.svm;
      result.detectors.push_back(std::move(e));
      out.push_back(std::move(c));
    }
  }
  return out;
}

FrameOutcome TestFrame(const FrameSelection& f, const std::vector<Configuration>& configs,
                       bool pcl) {
  const detection::DetectorFrame frame = DecodeForDetector(*f.recording, f.frame);
  FrameOutcome out;
  const auto start = Clock::now();
  const detection::FrameCandidates candidates = detection::ExtractCandidates(
      frame, configs.empty() ? detection::DetectorOptions{} : configs.front().model.options);
  const double shared = SecondsSince(start);
  for (const Configuration& c : configs) {
    const auto t = Clock::now();
    std::vector<evaluation::FoundPerson> found;
    for (const detection::PersonDetection& d :
         detection::ClassifyCandidates(candidates, frame.rgb, c.model.svm, c.model.options)) {
      evaluation::FoundPerson p;
      p.head_top = d.head_top();
      for (const detection::DetectedHand& h : d.hands.hands) p.hands.push_back(h.world);
      found.push_back(p);
    }
    out.found.push_back(std::move(found));
    out.seconds.push_back(shared + SecondsSince(t));
    std::vector<std::pair<Eigen::Vector3d, double>> scores;
    for (const detection::Candidate& k : candidates.candidates) {
      const std::vector<float> x = detection::FeatureVector(k.profiles, c.model.options.features);
      scores.emplace_back(k.head.head_top, c.model.svm.Score(x.data()));
    }
    out.scores.push_back(std::move(scores));
  }
  if (pcl) {
    const auto t = Clock::now();
    out.pcl = ThreadPcl().Detect(frame.depth, frame.rgb, frame.intrinsics, frame.camera_to_world);
    out.pcl_seconds = SecondsSince(t);
  }
  return out;
}

// PCL on the training frames, for its threshold.
double TunePcl(const std::vector<FrameSelection>& frames,
               const std::vector<evaluation::FrameTruth>& truth, const EvaluateDetectorOptions& o,
               ProgressSink& progress, const std::stop_token& stop) {
  OrderedWork<std::vector<PclPersonDetection>> work(
      frames.size(), WorkerThreads(o.threads, frames.size()),
      [&](size_t i) {
        const detection::DetectorFrame frame =
            DecodeForDetector(*frames[i].recording, frames[i].frame);
        return ThreadPcl().Detect(frame.depth, frame.rgb, frame.intrinsics, frame.camera_to_world);
      },
      stop);
  std::vector<std::vector<PclPersonDetection>> found;
  for (size_t i = 0; i < frames.size(); ++i) {
    found.push_back(work.Take(i));
    progress.Report("PCL on the training frames", static_cast<int64_t>(i + 1),
                    static_cast<int64_t>(frames.size()));
  }
  return TuneThreshold(truth, found, o.criteria);
}

}  // namespace

void EvaluateDetectorOptions::Check() const {
  if (!own && !pcl) throw std::invalid_argument("--detector names no detector");
  if (own && (features.empty() || forms.empty()))
    throw std::invalid_argument("--features names no configuration");
  if (!(test_share > 0.0 && test_share < 1.0))
    throw std::invalid_argument("the test share must lie between 0 and 1");
  if (frame_step < 1) throw std::invalid_argument("--frame-step must be at least 1");
  if (threads < 0) throw std::invalid_argument("--threads must be 0 (one per core) or more");
}

EvaluateDetectorResult RunEvaluateDetector(const EvaluateDetectorOptions& options,
                                           ProgressSink& progress, const std::stop_token& stop) {
  try {
    options.Check();
  } catch (const std::invalid_argument& e) {
    throw InputError("options", e.what());
  }
  const auto start = Clock::now();
  const auto db = ProjectDatabase::Open(options.project, ProjectDatabase::Access::kRead);
  const std::vector<RecordingRow> recordings = DetectorRecordings(db, {}, /*need_truth=*/true);
  // Every frame's ground truth, read once; the split and both sides use it.
  const std::vector<FrameSelection> all = SelectFrames(db, recordings, options.frame_step);
  const std::vector<evaluation::FrameTruth> all_truth = TruthOfFrames(db, all);
  const std::vector<bool> test = Split(recordings, all, all_truth, options);
  EvaluateDetectorResult result;
  std::set<int64_t> test_ids;
  for (size_t i = 0; i < recordings.size(); ++i) {
    (test[i] ? result.test_recordings : result.train_recordings).push_back(recordings[i].id);
    if (test[i]) test_ids.insert(recordings[i].id);
  }
  std::vector<FrameSelection> train_frames, frames;
  std::vector<evaluation::FrameTruth> train_truth, truth;
  for (size_t i = 0; i < all.size(); ++i) {
    const bool tested = test_ids.count(all[i].recording->id) > 0;
    (tested ? frames : train_frames).push_back(all[i]);
    (tested ? truth : train_truth).push_back(all_truth[i]);
  }
  if (result.train_recordings.empty() || result.test_recordings.empty())
    throw InputError(options.project,
                     "needs at least two recordings with ground truth for a "
                     "split by recording (has " +
                         std::to_string(recordings.size()) + ")");
  const LabelledCandidates data =
      CollectCandidates(train_frames, train_truth, options.detector, options.criteria.head_radius,
                        options.threads, progress, stop);
  result.train_frames = data.frames;
  result.candidates = static_cast<int64_t>(data.labels.size());
  result.positives = data.positives();
  result.on_mannequins = data.on_mannequins;
  if (options.own && (result.positives == 0 || result.positives == result.candidates))
    throw InputError(options.project,
                     "the training recordings gave no person candidates, or "
                     "nothing else: both are needed");
  const std::vector<Configuration> configs = Train(data, options, result, progress, stop);
  if (options.pcl) {
    const double tuned = TunePcl(train_frames, train_truth, options, progress, stop);
    result.detectors.push_back({"pcl", {}, 0.0, {}, PclPeopleOptions{}.min_confidence, {}});
    result.detectors.push_back({"pcl/tuned", {}, 0.0, {}, tuned, {}});
  }

  OrderedWork<FrameOutcome> work(
      frames.size(), WorkerThreads(options.threads, frames.size()),
      [&](size_t i) { return TestFrame(frames[i], configs, options.pcl); }, stop);
  for (size_t i = 0; i < frames.size(); ++i) {
    const FrameOutcome outcome = work.Take(i);
    size_t k = 0;
    for (; k < outcome.found.size(); ++k) {
      result.detectors[k].tally.Add(truth[i], outcome.found[k], options.criteria);
      result.detectors[k].seconds_per_frame += outcome.seconds[k];
      for (const auto& [head, score] : outcome.scores[k])
        if (evaluation::OnObjectTop(head, truth[i].objects, "doll", options.criteria.head_radius))
          result.detectors[k].doll_scores.push_back(score);
    }
    for (; k < result.detectors.size(); ++k) {
      EvaluatedDetector& d = result.detectors[k];
      d.tally.Add(truth[i], AboveThreshold(outcome.pcl, d.pcl_threshold), options.criteria);
      d.seconds_per_frame += outcome.pcl_seconds;
    }
    progress.Report("testing", static_cast<int64_t>(i + 1), static_cast<int64_t>(frames.size()));
  }
  result.test_frames = static_cast<int64_t>(frames.size());
  for (EvaluatedDetector& d : result.detectors)
    d.seconds_per_frame /= static_cast<double>(std::max<int64_t>(1, result.test_frames));
  result.seconds = SecondsSince(start);
  return result;
}

}  // namespace tessera
