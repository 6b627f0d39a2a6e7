// The scene format's closed vocabularies: each enum has one table of
// {value, name, help}, and everything that names its values (the reader and
// writer, the messages that list the valid names) takes them from that
// table, so a value is added in one row. The planners are no closed set:
// planning/planner_registry.hpp lists them.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace formsim {

template <class E>
struct VocabularyEntry {
  E value;
  const char* name;  // as written in a scene file and on the command line
  const char* help;  // one line, for help texts and docs
};

// How a free-region placement is checked against the leader's memory.
enum class RegionTest { Exact, Paper };
inline constexpr VocabularyEntry<RegionTest> kRegionTests[] = {
    {RegionTest::Exact, "exact", "the region, swept between two poses, against the map's shapes"},
    {RegionTest::Paper, "paper", "eq. (7): every sensed point outside circles along the region"},
};

// The free region's shape (planning/free_region.hpp).
enum class RegionShape { Rectangle, Circle };
inline constexpr VocabularyEntry<RegionShape> kRegionShapes[] = {
    {RegionShape::Rectangle, "rectangle", "the slots' bounding box grown by r + epsilon"},
    {RegionShape::Circle, "circle", "the slots' bounding circle grown by r + epsilon"},
};

// What a ray's hit tells the leader's map.
enum class SensorModel { Points, Oracle };
inline constexpr VocabularyEntry<SensorModel> kSensorModels[] = {
    {SensorModel::Points, "points", "the map is built from the rays' returns alone"},
    {SensorModel::Oracle, "oracle", "a hit reveals the whole obstacle and its true motion"},
};

// What Table 1 steers at.
enum class RouteKind { None, Grid };
inline constexpr VocabularyEntry<RouteKind> kRouteKinds[] = {
    {RouteKind::None, "none", "straight at the goal, as in the paper"},
    {RouteKind::Grid, "grid", "the next waypoint of a route on the leader's own map"},
};

// How the formation meets a passage too narrow for it. The order is the one
// the messages have always listed.
enum class ReshapeKind { None, Scale, Column };
inline constexpr VocabularyEntry<ReshapeKind> kReshapeKinds[] = {
    {ReshapeKind::None, "none", "the formation stays rigid, as in the paper"},
    {ReshapeKind::Scale, "scale", "shrink uniformly down to min_spacing, grow back after"},
    {ReshapeKind::Column, "column", "each follower min_spacing behind the one ahead, back after"},
};

// Which heading an SBC follower of a follower takes its bearing from.
enum class ChainBearing { Formation, Leader };
inline constexpr VocabularyEntry<ChainBearing> kChainBearings[] = {
    {ChainBearing::Formation, "formation", "the formation leader's heading, as its slot has it"},
    {ChainBearing::Leader, "leader", "its own leader's heading, eq. (2) as written"},
};

// An agent's part in the formation (eqs. 2 and 3).
enum class Role { Leader, Sbc, Ssc };
inline constexpr VocabularyEntry<Role> kRoles[] = {
    {Role::Leader, "leader", "the leader: it plans, the others follow"},
    {Role::Sbc, "sbc", "separation and bearing to one leader (eq. 2)"},
    {Role::Ssc, "ssc", "separations to two leaders (eq. 3)"},
};

// How a run ended (the metrics' `outcome`, and `expect.outcome`).
enum class Outcome { Reached, Unreachable, TimedOut };
inline constexpr VocabularyEntry<Outcome> kOutcomes[] = {
    {Outcome::Reached, "reached", "every leader reached its goal"},
    {Outcome::Unreachable, "unreachable", "the leader's map admits no route; the run ended early"},
    {Outcome::TimedOut, "timed_out", "duration ran out first"},
};

// Each enum's table, found by argument-dependent lookup.
constexpr std::span<const VocabularyEntry<RegionTest>> vocabulary(RegionTest) {
  return kRegionTests;
}
constexpr std::span<const VocabularyEntry<RegionShape>> vocabulary(RegionShape) {
  return kRegionShapes;
}
constexpr std::span<const VocabularyEntry<SensorModel>> vocabulary(SensorModel) {
  return kSensorModels;
}
constexpr std::span<const VocabularyEntry<RouteKind>> vocabulary(RouteKind) { return kRouteKinds; }
constexpr std::span<const VocabularyEntry<ReshapeKind>> vocabulary(ReshapeKind) {
  return kReshapeKinds;
}
constexpr std::span<const VocabularyEntry<ChainBearing>> vocabulary(ChainBearing) {
  return kChainBearings;
}
constexpr std::span<const VocabularyEntry<Role>> vocabulary(Role) { return kRoles; }
constexpr std::span<const VocabularyEntry<Outcome>> vocabulary(Outcome) { return kOutcomes; }

template <class E>
concept Vocabulary = requires(E e) {
  vocabulary(e);
};

template <Vocabulary E>
const char* to_string(E value) {
  for (const auto& entry : vocabulary(E{}))
    if (entry.value == value) return entry.name;
  return "?";
}

// nullopt for a name not in E's table.
template <Vocabulary E>
std::optional<E> from_string(std::string_view name) {
  for (const auto& entry : vocabulary(E{}))
    if (name == entry.name) return entry.value;
  return std::nullopt;
}

// E's names in table order, joined: "a, b, c" with separator ", ", or
// "a, b or c" with last_separator " or ".
template <Vocabulary E>
std::string vocabulary_names(std::string_view separator = ", ",
                             std::string_view last_separator = ", ") {
  const auto table = vocabulary(E{});
  std::string out;
  for (std::size_t i = 0; i < table.size(); ++i) {
    if (i > 0) out += i + 1 == table.size() ? last_separator : separator;
    out += table[i].name;
  }
  return out;
}

}  // namespace formsim
