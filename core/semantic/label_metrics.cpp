#include "core/semantic/label_metrics.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace saloam::semantic {
namespace {

double ratio_pct(std::size_t num, std::size_t den) {
  return den == 0 ? 0.0 : 100.0 * static_cast<double>(num) / static_cast<double>(den);
}

bool is_vehicle_like(std::uint16_t id) {
  switch (static_class(id)) {
    case kCar: case kBus: case kOnRails: case kTruck: case kOtherVehicle: return true;
    default: return false;
  }
}

// Index of the ground kind a truth id counts for, or -1.
int truth_ground_kind(std::uint16_t id) {
  switch (id) {
    case kRoad: case kParking: case kLaneMarking: return 0;
    case kSidewalk: return 1;
    case kTerrain: return 2;
    default: return -1;
  }
}

int predicted_ground_kind(std::uint16_t id) {
  return id == kRoad ? 0 : id == kSidewalk ? 1 : id == kTerrain ? 2 : -1;
}

}  // namespace

std::string_view to_string(GroundKind k) {
  switch (k) {
    case GroundKind::kRoad: return "road";
    case GroundKind::kSidewalk: return "sidewalk";
    case GroundKind::kTerrain: return "terrain";
  }
  return "invalid";
}

double GroundScore::precision_pct() const { return ratio_pct(true_positive, predicted); }
double GroundScore::recall_pct() const { return ratio_pct(true_positive, truth); }
double GroundScore::f1_pct() const {
  const double p = precision_pct();
  const double r = recall_pct();
  return p + r > 0.0 ? 2.0 * p * r / (p + r) : 0.0;
}

std::string_view to_string(ScoredClass c) {
  switch (c) {
    case ScoredClass::kBuilding: return "building";
    case ScoredClass::kVegetation: return "vegetation";
    case ScoredClass::kVehicle: return "vehicle";
    case ScoredClass::kPoleLike: return "pole-like";
  }
  return "invalid";
}

bool in_scored_class(ScoredClass c, std::uint16_t id) {
  switch (c) {
    case ScoredClass::kBuilding: return id == kBuilding;
    case ScoredClass::kVegetation: return id == kVegetation;
    case ScoredClass::kVehicle: return is_vehicle_like(id);
    case ScoredClass::kPoleLike: return id == kPole || id == kTrunk || id == kTrafficSign;
  }
  return false;
}

double ClassOverlap::iou_pct() const {
  if (union_count == 0) return std::numeric_limits<double>::quiet_NaN();
  return ratio_pct(intersection, union_count);
}

double LabelScore::mean_iou_pct() const {
  double sum = 0.0;
  int n = 0;
  for (const auto& c : classes) {
    if (c.union_count == 0) continue;
    sum += c.iou_pct();
    ++n;
  }
  return n == 0 ? std::numeric_limits<double>::quiet_NaN() : sum / n;
}

LabelScore score_labels(std::span<const LabelWord> truth, std::span<const LabelWord> predicted) {
  if (truth.size() != predicted.size()) {
    throw std::invalid_argument("score_labels: " + std::to_string(truth.size()) + " truth labels but " +
                                std::to_string(predicted.size()) + " predicted");
  }
  LabelScore score;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const std::uint16_t t = semantic_id(truth[i]);
    const std::uint16_t p = semantic_id(predicted[i]);
    const bool t_ground = is_ground(t);
    if (t_ground) ++score.ground.truth;
    if (is_ground(p)) {
      if (t_ground) ++score.ground.true_positive;
      if (t != kVegetation && t != kUnlabeled && t != kOutlier) ++score.ground.predicted;
    }
    if (t == kUnlabeled || t == kOutlier) continue;
    for (std::size_t c = 0; c < kScoredClassCount; ++c) {
      const bool in_t = in_scored_class(static_cast<ScoredClass>(c), t);
      const bool in_p = in_scored_class(static_cast<ScoredClass>(c), p);
      if (in_t && in_p) ++score.classes[c].intersection;
      if (in_t || in_p) ++score.classes[c].union_count;
    }
    const int kt = truth_ground_kind(t);
    const int kp = predicted_ground_kind(p);
    if (kt >= 0) ++score.ground_kinds[static_cast<std::size_t>(kt)].union_count;
    if (kp >= 0 && kp != kt) ++score.ground_kinds[static_cast<std::size_t>(kp)].union_count;
    if (kt >= 0 && kt == kp) ++score.ground_kinds[static_cast<std::size_t>(kt)].intersection;
  }
  return score;
}

}  // namespace saloam::semantic
