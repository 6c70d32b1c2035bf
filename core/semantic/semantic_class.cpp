#include "core/semantic/semantic_class.hpp"

#include <array>
#include <utility>

namespace saloam::semantic {
namespace {

struct ClassEntry {
  std::uint16_t id;
  std::string_view name;
};

// semantic-kitti.yaml `labels:`.
constexpr std::array<ClassEntry, 34> kClasses{{
    {0, "unlabeled"},         {1, "outlier"},
    {10, "car"},              {11, "bicycle"},
    {13, "bus"},              {15, "motorcycle"},
    {16, "on-rails"},         {18, "truck"},
    {20, "other-vehicle"},    {30, "person"},
    {31, "bicyclist"},        {32, "motorcyclist"},
    {40, "road"},             {44, "parking"},
    {48, "sidewalk"},         {49, "other-ground"},
    {50, "building"},         {51, "fence"},
    {52, "other-structure"},  {60, "lane-marking"},
    {70, "vegetation"},       {71, "trunk"},
    {72, "terrain"},          {80, "pole"},
    {81, "traffic-sign"},     {99, "other-object"},
    {252, "moving-car"},      {253, "moving-bicyclist"},
    {254, "moving-person"},   {255, "moving-motorcyclist"},
    {256, "moving-on-rails"}, {257, "moving-bus"},
    {258, "moving-truck"},    {259, "moving-other-vehicle"},
}};

// Moving id -> static id (semantic-kitti-mos.yaml pairs).
constexpr std::array<std::pair<std::uint16_t, std::uint16_t>, 8> kMovingToStatic{{
    {kMovingCar, kCar},
    {kMovingBicyclist, kBicyclist},
    {kMovingPerson, kPerson},
    {kMovingMotorcyclist, kMotorcyclist},
    {kMovingOnRails, kOnRails},
    {kMovingBus, kBus},
    {kMovingTruck, kTruck},
    {kMovingOtherVehicle, kOtherVehicle},
}};

}  // namespace

bool is_known(std::uint16_t id) {
  for (const auto& entry : kClasses) {
    if (entry.id == id) return true;
  }
  return false;
}

std::string_view class_name(std::uint16_t id) {
  for (const auto& entry : kClasses) {
    if (entry.id == id) return entry.name;
  }
  return "invalid";
}

std::uint16_t static_class(std::uint16_t id) {
  for (const auto& [moving, still] : kMovingToStatic) {
    if (moving == id) return still;
  }
  return id;
}

std::optional<std::uint16_t> moving_class(std::uint16_t id) {
  for (const auto& [moving, still] : kMovingToStatic) {
    if (still == id) return moving;
  }
  // Bicycles and motorcycles without a rider have no moving id of their own.
  return std::nullopt;
}

bool is_movable(std::uint16_t id) {
  switch (static_class(id)) {
    case kCar: case kBicycle: case kBus: case kMotorcycle: case kOnRails: case kTruck:
    case kOtherVehicle: case kPerson: case kBicyclist: case kMotorcyclist:
      return true;
    default:
      return false;
  }
}

bool is_ground(std::uint16_t id) {
  switch (id) {
    case kRoad: case kParking: case kSidewalk: case kOtherGround: case kLaneMarking: case kTerrain:
      return true;
    default:
      return false;
  }
}

namespace {

LabelGroup group_of_class(std::uint16_t id) {
  if (is_moving(id) || !is_known(id)) return LabelGroup::kInvalid;
  if (is_ground(id)) return LabelGroup::kGround;
  switch (id) {
    case kBuilding: case kFence: case kOtherStructure: return LabelGroup::kStructure;
    case kTrunk: case kPole: case kTrafficSign: return LabelGroup::kPoleLike;
    case kVegetation: return LabelGroup::kVegetation;
    case kPerson: case kBicyclist: case kMotorcyclist: return LabelGroup::kHuman;
    case kOtherObject: return LabelGroup::kOther;
    case kUnlabeled: case kOutlier: return LabelGroup::kInvalid;
    default: return is_movable(id) ? LabelGroup::kVehicle : LabelGroup::kInvalid;
  }
}

}  // namespace

// Called per point (filter 2's visibility image): a table over SemanticKITTI's ids, not the
// search through the class list.
LabelGroup label_group(std::uint16_t id) {
  static const std::array<LabelGroup, 260> kGroups = [] {
    std::array<LabelGroup, 260> groups{};
    for (std::size_t i = 0; i < groups.size(); ++i) groups[i] = group_of_class(static_cast<std::uint16_t>(i));
    return groups;
  }();
  return id < kGroups.size() ? kGroups[id] : LabelGroup::kInvalid;
}

std::string_view to_string(LabelGroup group) {
  switch (group) {
    case LabelGroup::kGround: return "ground";
    case LabelGroup::kStructure: return "structure";
    case LabelGroup::kPoleLike: return "pole-like";
    case LabelGroup::kVegetation: return "vegetation";
    case LabelGroup::kVehicle: return "vehicle";
    case LabelGroup::kHuman: return "human";
    case LabelGroup::kOther: return "other";
    case LabelGroup::kInvalid: return "invalid";
  }
  return "invalid";
}

}  // namespace saloam::semantic
