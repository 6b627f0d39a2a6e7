// The scene model: plain structs that mirror the version-1 YAML format
// (docs/design.md §5). Angles are degrees here, exactly as in the file, so that a
// load/save round trip is byte-identical; the engine converts to radians.
#pragma once

#include "formsim/scene/vocabulary.hpp"

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace formsim {

using Vec2 = Eigen::Vector2d;

struct TimeSpec {
  double dt = 0.01;       // fixed physics step, s
  double duration = 120;  // time limit, s
  std::uint64_t seed = 1;
};

struct Bounds {
  double xmin = 0, ymin = 0, xmax = 0, ymax = 0;
};

struct Gains {
  double k1 = 1.0;
  double k2 = 1.0;
};

struct FormationSpec {
  double spacing = 20;  // d, the paper's side length
  double epsilon = 3;   // clearance from an agent's surface
  double offset = 1.0;  // delta, the followers' control point
  double agent_radius = 1.8;
  double max_speed = 10;
  double max_turn_rate_deg = 300;
  // The leader's command changes by at most these a second: its turn rate
  // (deg/s^2) and its speed (units/s^2) (docs/design.md §4.7); 0: at once,
  // as the paper's leader. Absent: see leader_turn_accel_deg / leader_accel.
  std::optional<double> max_turn_accel_deg;
  std::optional<double> max_accel;
  Gains gains;
  // An SBC follower whose leader is itself a follower keeps its bearing in
  // the formation leader's frame (docs/design.md §3), or, `leader`, in its
  // own leader's as eq. (2) has it.
  ChainBearing chain_bearing = ChainBearing::Formation;
  double settle_time = 5;   // formation error is measured after this
  double start_jitter = 0;  // followers start up to this far off their poses (seeded)
  // scale: for a passage the route finds too narrow for the formation, it
  // shrinks uniformly (down to min_spacing) and grows back after; none: it
  // stays rigid, as in the paper. Needs leader.route: grid.
  ReshapeKind reshape = ReshapeKind::None;
  std::optional<double> min_spacing;  // default: 2 agent_radius + epsilon
  double reshape_gain = 0.2;  // reshape only when going round is longer by more than this share
  double min_spacing_or_default() const { return min_spacing.value_or(2 * agent_radius + epsilon); }
};

// The limits in force: the scene's, or when it sets none, 20 deg/s^2 and
// 5 units/s^2 for a planner's commands and none (at once) for a caller's
// own (SimOptions::external), which are applied as given.
inline constexpr double kPlannerTurnAccelDeg = 20, kPlannerAccel = 5;
inline double leader_turn_accel_deg(const FormationSpec& f, bool external) {
  return f.max_turn_accel_deg.value_or(external ? 0 : kPlannerTurnAccelDeg);
}
inline double leader_accel(const FormationSpec& f, bool external) {
  return f.max_accel.value_or(external ? 0 : kPlannerAccel);
}

struct AgentSpec {
  std::string id;
  Role role = Role::Leader;
  std::vector<std::string> leaders;  // sbc: one, ssc: two
  double x = 0, y = 0, theta_deg = 0;
  std::optional<Vec2> slot;  // in the leader's frame; default: start pose
};

struct SensorSpec {
  double range = 60;
  int rays = 90;
  double rate_hz = 10;
  double noise = 0;              // standard deviation of each range reading, scene units (seeded)
  double bearing_noise_deg = 0;  // standard deviation of each ray's reported bearing (seeded)
  double dropout = 0;            // probability that a ray returns nothing (seeded)
  // points: the leader maps the world from its rays' returns alone;
  // oracle: a ray's hit reveals the whole obstacle and its true motion
  // (the idealised comparison, docs/design.md).
  SensorModel model = SensorModel::Points;
};

struct LeaderSpec {
  double speed = 5;
  Vec2 goal{0, 0};
  double goal_tolerance = 2;
  // A registered planner's name (planning/planner_registry.hpp), and the
  // values of its options the scene sets (the others keep their defaults).
  std::string planner = "free_region";
  std::map<std::string, double> planner_options;
  SensorSpec sensor;
  RegionTest free_region_test = RegionTest::Exact;
  RegionShape free_region_shape = RegionShape::Rectangle;
  // grid: Table 1 steers at the next waypoint of a route on the leader's own
  // map (route.hpp); none: straight at the goal, as in the paper.
  RouteKind route = RouteKind::None;
  double stall_time = 10;  // s without progress before the route recovers (grid)
  // The free-region planner also predicts each follower by its own law from
  // where it stands and tests its disk (docs/design.md §4.8); false: the
  // rigid free region alone, as in the paper.
  bool predict_followers = true;
  // The free-region planner also tests every agent against each moving
  // track in time, not only its swept shape, and does not wait where a track
  // would meet it (docs/design.md §4.9); false: the swept shapes alone.
  bool predict_movers = false;
  // The free-region planner times its speed along the heading it chose
  // against each moving track: it slows, waits or hurries so that no agent
  // meets one over the next seconds (docs/design.md §4.10); false: at the
  // speed Table 1 chose.
  bool speed_for_movers = true;
  // Without a route: a heading Table 1 finds at the full look-ahead more
  // than 60 degrees off the goal direction gives way to one at least this
  // much nearer (deg) that a shorter look-ahead finds clear at half speed
  // (docs/design.md §4); 0: off, the full look-ahead first as in the paper.
  double nearer_heading_deg = 0;
};

// How an obstacle moves; it translates and never turns. Either a
// constant velocity, or a path at `speed` from the obstacle's own position
// (its reference point: a circle's or box's centre, a polygon's vertex mean)
// through `waypoints`, back to the start and round again when `loop`, else
// stopping at the last waypoint.
struct ObstacleMotion {
  enum class Kind { Velocity, Waypoints };
  Kind kind = Kind::Velocity;
  Vec2 velocity{0, 0};          // velocity
  std::vector<Vec2> waypoints;  // waypoints: positions of the reference point
  double speed = 0;             // waypoints
  bool loop = false;            // waypoints
};

struct Obstacle {
  enum class Kind { Circle, Box, Polygon };
  Kind kind = Kind::Circle;
  Vec2 center{0, 0};                     // circle, box
  double radius = 0;                     // circle
  Vec2 size{0, 0};                       // box: full width, height
  double angle_deg = 0;                  // box
  std::vector<Vec2> points;              // polygon, counter-clockwise or not
  std::optional<ObstacleMotion> motion;  // none: static
};

// Expectations a scripted scene test asserts; all optional.
// Under a planner variant the scene must still see no contact and reach the
// goal, unless its file says otherwise here, with the reason.
struct ExpectUnder {
  std::optional<bool> reached_goal;
  std::string reason;
};

struct Expect {
  std::optional<int> contacts;
  std::optional<bool> reached_goal;
  std::optional<double> max_formation_error_rms;
  std::optional<double> max_time_to_goal;
  std::optional<std::string> outcome;   // reached | unreachable | timed_out
  std::optional<double> min_clearance;  // the run's smallest surface distance, at least
  ExpectUnder paper_test;               // leader.free_region_test: paper
  ExpectUnder circle_region;            // leader.free_region_shape: circle
  ExpectUnder route_grid;               // leader.route: grid
};

// The variant blocks of `expect`, by their key, for the reader, the writer
// and the validator alike.
struct ExpectVariant {
  const char* key;
  ExpectUnder Expect::*under;
};
inline constexpr ExpectVariant kExpectVariants[] = {{"paper_test", &Expect::paper_test},
                                                    {"circle_region", &Expect::circle_region},
                                                    {"route_grid", &Expect::route_grid}};

// One formation of a scene: its agents, its leader and its formation
// parameters, resolved on loading (its own block, else the scene's top-level
// one), so that each entry is complete without the scene.
struct FormationEntry {
  FormationSpec formation;
  // The file gave this entry its own `formation:` block: the saver writes it
  // back, and top-level formation keys do not reach it.
  bool own_formation = false;
  std::vector<AgentSpec> agents;
  LeaderSpec leader;
};

// Every scene is a list of formations (docs/architecture.md, "The scene
// model"); a file with top-level `agents:` and `leader:` is a list of one
// formation in another spelling.
struct Scene {
  int version = 1;
  std::string name;
  TimeSpec time;
  std::optional<Bounds> bounds;
  // The top-level block: the default of every entry. A single-spelling scene
  // saves its one entry's parameters here instead, as they are what runs.
  FormationSpec formation;
  std::vector<FormationEntry> formations = std::vector<FormationEntry>(1);
  // Read from top-level agents and leader, and so written back that way. A
  // member, not derived from the list's size: a `formations:` list of one entry
  // is also valid and must save as a list.
  bool single_spelling = true;
  std::vector<Obstacle> obstacles;
  std::optional<Expect> expect;
  // Written (and its key paths named) in the single spelling.
  bool spelt_single() const { return single_spelling && formations.size() == 1; }
};

// Gives each entry without a block of its own the top-level formation
// parameters: the one place where the default is applied.
inline void resolve_formations(Scene& scene) {
  for (FormationEntry& e : scene.formations)
    if (!e.own_formation) e.formation = scene.formation;
}

}  // namespace formsim
