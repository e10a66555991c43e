#include "core/evaluation/detection_metrics.h"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace tessera::evaluation {
namespace {

bool Near(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius) {
  return (a - b).squaredNorm() < radius * radius;
}

int DistanceBin(double d) { return static_cast<int>(std::floor(std::max(d, 0.0))); }

bool Frontal(const TruthPerson& p, const DetectionCriteria& c) {
  return p.orientation_deg && std::abs(*p.orientation_deg) <= c.frontal_deg;
}

}  // namespace

const char* CategoryName(PersonCategory category) {
  switch (category) {
    case PersonCategory::kStandingWalking:
      return "standing_walking";
    case PersonCategory::kSitting:
      return "sitting";
    case PersonCategory::kBending:
      return "bending";
    case PersonCategory::kOccluded:
      return "occluded";
  }
  return "unknown";
}

bool OnObjectTop(const Eigen::Vector3d& head, const std::vector<SceneObject>& objects,
                 const std::string& kind, double radius) {
  return std::any_of(objects.begin(), objects.end(), [&](const SceneObject& o) {
    return o.kind == kind &&
           Near(head, Eigen::Vector3d(o.position.x(), o.position.y(), o.height), radius);
  });
}

PersonCategory CategoryOf(const TruthPerson& p, const DetectionCriteria& c) {
  if (p.head_visible_fraction < c.min_head_visible || p.visible_fraction < c.min_visible)
    return PersonCategory::kOccluded;
  if (p.posture == "sitting") return PersonCategory::kSitting;
  if (p.posture == "bending") return PersonCategory::kBending;
  return PersonCategory::kStandingWalking;
}

bool BesideTallObject(const TruthPerson& p, const std::vector<SceneObject>& objects,
                      const DetectionCriteria& c) {
  const Eigen::Vector2d at = p.centroid ? p.centroid->head<2>() : p.head_top.head<2>();
  return std::any_of(objects.begin(), objects.end(), [&](const SceneObject& o) {
    return o.height >= c.tall_height && o.FootprintDistance(at) <= c.beside_distance;
  });
}

std::vector<int> MatchHeads(const std::vector<TruthPerson>& truth,
                            const std::vector<FoundPerson>& found, double radius) {
  std::vector<std::tuple<double, size_t, size_t>> pairs;
  for (size_t j = 0; j < found.size(); ++j)
    for (size_t i = 0; i < truth.size(); ++i) {
      const double d = (found[j].head_top - truth[i].head_top).norm();
      if (d < radius) pairs.emplace_back(d, j, i);
    }
  std::stable_sort(pairs.begin(), pairs.end());
  std::vector<int> match(found.size(), -1);
  std::vector<bool> taken(truth.size(), false);
  for (const auto& [d, j, i] : pairs) {
    if (match[j] >= 0 || taken[i]) continue;
    match[j] = static_cast<int>(i);
    taken[i] = true;
  }
  return match;
}

void DetectionTally::Add(const FrameTruth& truth, const std::vector<FoundPerson>& found,
                         const DetectionCriteria& c) {
  const std::vector<int> match = MatchHeads(truth.persons, found, c.head_radius);
  std::vector<int> found_of(truth.persons.size(), -1);
  for (size_t j = 0; j < match.size(); ++j)
    if (match[j] >= 0) found_of[static_cast<size_t>(match[j])] = static_cast<int>(j);
  for (size_t i = 0; i < truth.persons.size(); ++i) {
    const TruthPerson& p = truth.persons[i];
    const bool hit = found_of[i] >= 0;
    const PersonCategory category = CategoryOf(p, c);
    const auto add = [hit](Count& n) {
      ++n.total;
      n.hits += hit;
    };
    add(recall_all);
    add(recall_by_category[CategoryName(category)]);
    if (p.posture == "standing" || p.posture == "walking") {
      add(recall_by_visible[std::min(9, static_cast<int>(p.visible_fraction * 10.0))]);
      if (category == PersonCategory::kStandingWalking)
        add(recall_by_distance[DistanceBin(p.distance)]);
    }
    if (category == PersonCategory::kStandingWalking && p.distance >= c.near_distance &&
        p.distance <= c.far_distance) {
      add(recall_main);
      add(recall_by_person[p.person]);
      if (BesideTallObject(p, truth.objects, c)) add(recall_by_category["beside_tall_furniture"]);
    }
  }
  for (size_t j = 0; j < found.size(); ++j) {
    const FoundPerson& f = found[j];
    if (match[j] < 0 && OnObjectTop(f.head_top, truth.objects, "mannequin", c.head_radius)) {
      ++mannequin_detections;
      continue;
    }
    if (match[j] < 0 && OnObjectTop(f.head_top, truth.objects, "doll", c.head_radius)) {
      ++doll_detections;
      continue;
    }
    const bool right = match[j] >= 0;
    const double distance = f.head_top.head<2>().norm();
    for (Count* n : {&precision_all, &precision_by_recording[truth.recording],
                     &precision_by_distance[DistanceBin(distance)]}) {
      ++n->total;
      n->hits += right;
    }
    if (distance >= c.near_distance && distance <= c.far_distance) {
      ++precision_main.total;
      precision_main.hits += right;
    }
    if (!right) continue;
    const TruthPerson& p = truth.persons[static_cast<size_t>(match[j])];
    // Hands are judged on frontal persons whose face is seen: the skin cue starts from the face.
    if (!Frontal(p, c) || !p.centroid || CategoryOf(p, c) == PersonCategory::kOccluded) continue;
    for (const Hand& h : p.hands) {
      if (!h.world || !h.visible.value_or(false)) continue;
      if ((h.world->head<2>() - p.centroid->head<2>()).norm() < c.hand_axis_distance) continue;
      ++hand_recall.total;
      hand_recall.hits +=
          std::any_of(f.hands.begin(), f.hands.end(),
                      [&](const Eigen::Vector3d& x) { return Near(x, *h.world, c.hand_radius); });
    }
    for (const Eigen::Vector3d& x : f.hands) {
      ++hand_precision.total;
      hand_precision.hits += std::any_of(p.hands.begin(), p.hands.end(), [&](const Hand& h) {
        return h.world && h.visible.value_or(false) && Near(x, *h.world, c.hand_radius);
      });
    }
  }
}

double DetectionTally::F1Main() const {
  const double p = precision_main.Rate(), r = recall_main.Rate();
  return p + r > 0.0 ? 2.0 * p * r / (p + r) : 0.0;
}

}  // namespace tessera::evaluation
