#pragma once

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/types/ground_truth.h"

namespace tessera::evaluation {

// Judging person and hand detections against ground truth (docs/detection.md, Evaluation): a
// detection is right when its head top lies within 0.3 m of a ground-truth head top, a hand when
// within 0.15 m of a ground-truth hand.
struct DetectionCriteria {
  double head_radius = 0.3;
  double hand_radius = 0.15;
  double hand_axis_distance = 0.25;  // counted hands: this far from the body's vertical axis
  double frontal_deg = 45.0;         // frontal persons face the sensor within this
  double near_distance = 1.0, far_distance = 5.0;  // the headline's range
  // Occluded: less of the head seen than this, or less of the person.
  double min_head_visible = 0.75;
  double min_visible = 0.5;
  // Beside tall furniture: an object this high within this distance of the person's footprint.
  double tall_height = 1.2;
  double beside_distance = 0.5;
};

// Where a ground-truth person falls in the evaluation's breakdown.
enum class PersonCategory { kStandingWalking, kSitting, kBending, kOccluded };
const char* CategoryName(PersonCategory category);

struct TruthPerson {
  std::string person;
  Eigen::Vector3d head_top = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d> centroid;
  double distance = 0.0;
  double visible_fraction = 1.0;
  double head_visible_fraction = 1.0;
  std::string posture;
  std::optional<double> orientation_deg;
  std::vector<Hand> hands;
};

struct FoundPerson {
  Eigen::Vector3d head_top = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> hands;
};

// One frame's truth, what was found, and the scene's objects.
struct FrameTruth {
  std::string recording;
  std::vector<TruthPerson> persons;
  std::vector<SceneObject> objects;
};

PersonCategory CategoryOf(const TruthPerson& p, const DetectionCriteria& c);
// A head top within `radius` of the top of an object of `kind` (a mannequin's or doll's head:
// the top of its footprint's centre).
bool OnObjectTop(const Eigen::Vector3d& head, const std::vector<SceneObject>& objects,
                 const std::string& kind, double radius);
bool BesideTallObject(const TruthPerson& p, const std::vector<SceneObject>& objects,
                      const DetectionCriteria& c);

struct Count {
  int64_t hits = 0, total = 0;
  double Rate() const {
    return total > 0 ? static_cast<double>(hits) / static_cast<double>(total) : 0.0;
  }
};

// The tallies of one detector configuration over many frames.
struct DetectionTally {
  Count recall_main;     // standing and walking persons at 1-5 m, head seen
  Count precision_main;  // detections at 1-5 m that are persons (mannequins and dolls aside)
  Count recall_all, precision_all;
  std::map<std::string, Count> recall_by_category;  // also "beside_tall_furniture"
  std::map<std::string, Count> recall_by_person;    // the paper's Table 2 (main category)
  std::map<std::string, Count> precision_by_recording;
  std::map<int, Count> recall_by_distance, precision_by_distance;  // 1 m bins: [d, d + 1)
  std::map<int, Count> recall_by_visible;                          // tenths of visible fraction
  Count mannequins_detected, dolls_detected;  // frames with a mannequin (doll) x detected
  int64_t mannequin_detections = 0, doll_detections = 0;  // detections on them
  Count hand_recall, hand_precision;

  void Add(const FrameTruth& truth, const std::vector<FoundPerson>& found,
           const DetectionCriteria& criteria);
  double F1Main() const;
};

// Greedy one-to-one matching of detections to truth by head-top distance (closest pairs first;
// ties in input order). Returns per detection the truth index or -1.
std::vector<int> MatchHeads(const std::vector<TruthPerson>& truth,
                            const std::vector<FoundPerson>& found, double radius);

}  // namespace tessera::evaluation
