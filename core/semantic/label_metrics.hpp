#pragma once
// How well predicted labels match ground truth: ground precision / recall / F1 under the
// Patchwork++ protocol, and IoU of the classes the odometry leans on.

#include <array>
#include <cstddef>
#include <span>
#include <string_view>

#include "core/semantic/semantic_class.hpp"

namespace saloam::semantic {

/// Patchwork++ protocol (its evaluate_semantickitti.py, "patchworkpp"): ground = road,
/// parking, sidewalk, other-ground, lane-marking, terrain. Predicted ground points whose truth
/// is vegetation, unlabeled or outlier are not counted; true ground points are all counted.
struct GroundScore {
  std::size_t true_positive = 0;  ///< predicted ground, truly ground
  std::size_t predicted = 0;      ///< predicted ground, truth not vegetation / unlabeled / outlier
  std::size_t truth = 0;          ///< truly ground
  double precision_pct() const;
  double recall_pct() const;
  double f1_pct() const;
};

/// Classes scored by IoU. Vehicle = car, bus, on-rails, truck, other-vehicle and their moving
/// ids; pole-like = pole, trunk, traffic-sign (one class: a trunk called pole is right).
enum class ScoredClass : std::uint8_t { kBuilding, kVegetation, kVehicle, kPoleLike };
inline constexpr std::size_t kScoredClassCount = 4;
std::string_view to_string(ScoredClass c);
bool in_scored_class(ScoredClass c, std::uint16_t id);

/// IoU counts over points whose truth is neither unlabeled nor outlier (as SemanticKITTI's
/// learning map ignores them).
struct ClassOverlap {
  std::size_t intersection = 0;
  std::size_t union_count = 0;
  /// NaN when the class is absent from truth and prediction.
  double iou_pct() const;
};

/// The ground kinds the rule-based labeller tells apart, scored apart from the mean IoU:
/// road (truth road, parking, lane-marking against predicted road), sidewalk, terrain.
enum class GroundKind : std::uint8_t { kRoad, kSidewalk, kTerrain };
inline constexpr std::size_t kGroundKindCount = 3;
std::string_view to_string(GroundKind k);

struct LabelScore {
  GroundScore ground;
  std::array<ClassOverlap, kScoredClassCount> classes{};
  std::array<ClassOverlap, kGroundKindCount> ground_kinds{};
  /// Mean IoU over the classes present in truth or prediction.
  double mean_iou_pct() const;
};

/// Scores one scan; both spans hold one label word per point (throws std::invalid_argument
/// when their sizes differ).
LabelScore score_labels(std::span<const LabelWord> truth, std::span<const LabelWord> predicted);

}  // namespace saloam::semantic
