#include "core/detection/person_detector.h"

#include <algorithm>

namespace tessera::detection {

FrameCandidates ExtractCandidates(const DetectorFrame& frame, const DetectorOptions& options) {
  const CandidateOptions& c = options.candidates;
  FrameCandidates out;
  out.grid = MakeDepthGrid(frame.depth, frame.intrinsics, frame.camera_to_world,
                           {c.grid_step, c.floor_margin, c.max_height, c.fill_radius, 2});
  out.slices = SliceByDepth(out.grid, c);
  for (HeadCandidate& head : FindHeadCandidates(out.grid, out.slices, c, &out.counts)) {
    CandidateProfiles profiles = ComputeProfiles(out.grid, out.slices, head, options.features);
    if (profiles.Valid()) out.candidates.push_back({head, std::move(profiles)});
  }
  return out;
}

std::vector<PersonDetection> ClassifyCandidates(const FrameCandidates& frame, const cv::Mat& rgb,
                                                const RbfSvm& svm, const DetectorOptions& options) {
  std::vector<std::pair<double, size_t>> scored;
  for (size_t i = 0; i < frame.candidates.size(); ++i) {
    const std::vector<float> f = FeatureVector(frame.candidates[i].profiles, options.features);
    const double score = svm.Score(f.data());
    if (score > options.threshold) scored.emplace_back(score, i);
  }
  // Highest score first; equal scores in candidate order, so the result is deterministic.
  std::stable_sort(scored.begin(), scored.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<PersonDetection> out;
  const double r2 = options.merge_radius * options.merge_radius;
  for (const auto& [score, i] : scored) {
    const HeadCandidate& head = frame.candidates[i].head;
    const bool duplicate = std::any_of(out.begin(), out.end(), [&](const PersonDetection& d) {
      return (d.head.head_top - head.head_top).head<2>().squaredNorm() < r2;
    });
    if (duplicate) continue;
    PersonDetection d;
    d.head = head;
    d.score = score;
    out.push_back(std::move(d));
  }
  std::vector<SilhouetteSeed> seeds;
  for (const PersonDetection& d : out)
    seeds.push_back({d.head.top_u, d.head.top_v, d.head.middle_v});
  std::vector<Silhouette> silhouettes =
      GrowSilhouettes(frame.grid, seeds, options.silhouette, &frame.slices.label);
  for (size_t k = 0; k < out.size(); ++k) {
    out[k].silhouette = std::move(silhouettes[k]);
    if (options.find_hands)
      out[k].hands = DetectHands(frame.grid, out[k].head, out[k].silhouette, rgb, options.hands,
                                 options.candidates.head_height);
  }
  return out;
}

std::vector<PersonDetection> DetectPersons(const DetectorFrame& frame, const RbfSvm& svm,
                                           const DetectorOptions& options) {
  return ClassifyCandidates(ExtractCandidates(frame, options), frame.rgb, svm, options);
}

}  // namespace tessera::detection
