// The leader's planner interface: once per tick it turns the leader's state
// (and, for sensing planners, its obstacle memory) into a unicycle command,
// and describes its reasoning for the overlays.
#pragma once

#include "formsim/control/formation.hpp"
#include "formsim/control/unicycle.hpp"
#include "formsim/planning/planner_registry.hpp"
#include "formsim/scene/scene.hpp"
#include "formsim/sim/frame.hpp"

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

namespace formsim {

class ObstacleMemory;

struct PlannerInput {
  double time = 0;
  double dt = 0;
  UnicycleState leader;  // pose and last command
  // The formation's agents as they are (leader first), when the caller has
  // them: the free-region planner predicts the followers from here.
  const std::vector<UnicycleState>* agents = nullptr;
  const ObstacleMemory* memory = nullptr;  // what the leader has sensed (sensing planners)
  bool scanned = false;                    // the memory was updated by a scan this tick
  bool overlays = true;                    // fill the view's regions for drawing
};

class Planner {
 public:
  virtual ~Planner() = default;
  // Planners that sense get the leader's range sensor and obstacle memory.
  virtual bool uses_sensor() const { return false; }
  // The leader's command for the next step. `view` is the frame's overlay state.
  virtual Command plan(const PlannerInput& in, PlannerView& view) = 0;
  // The shape it commands: slots to blend toward (none: the formation's
  // own), how far (0..1) and how fast (1/s).
  virtual const std::vector<Vec2>* reshape_target() const { return nullptr; }
  virtual double reshape() const { return 0.0; }
  virtual double reshape_rate() const { return 0.0; }
};

// A planner the engine builds with its insides: the shipped planners' entries
// in the registry (planning/planner_registry.hpp) pair a PlannerInfo with one.
using EnginePlannerFactory = std::unique_ptr<Planner> (*)(const PlannerSetup& setup,
                                                          const Formation& formation);
struct EnginePlanner {
  PlannerInfo info;
  EnginePlannerFactory make;
};
// The shipped planners, in the order their names are listed
// (planner_factory.cpp): the registry's first entries.
std::vector<EnginePlanner> shipped_planners();

// The registered planner `name` for formation `f`, with f's
// leader.planner_options when `name` is f's own planner, else the defaults.
// Throws std::invalid_argument for a name not registered.
std::unique_ptr<Planner> make_planner(const std::string& name, const Scene& scene,
                                      const FormationEntry& f, const Formation& formation);

// Leader steering shared by the planners: turn toward `desired` heading at
// `speed`. The turn rate is limited so that no follower's slot has to move
// faster than a share of max_speed (the outer slots sweep the widest arc), and
// the turn radius never drops below min_turn_radius, where the followers'
// internal dynamics (docs/design.md §3) stay calm.
struct SteeringLimits {
  double max_speed = 10;
  double max_turn_rate = 5;       // rad/s, the robot's limit
  double min_turn_radius = 15;    // scene units
  double heading_gain = 2.0;      // 1/s
  double slot_speed_share = 0.8;  // of max_speed, for the fastest slot in a turn
  // The slots' convex hull in the leader's frame: the fastest slot in a turn
  // is one of its corners.
  std::vector<Vec2> slot_hull;
  // The largest turn rate at forward speed v, left (side > 0) or right.
  double turn_rate_limit(double v, double side) const;
  // Turning in place (v = 0): the outermost slot moves at its speed share,
  // or among moving things at half of it, so that the followers keep speed
  // in hand to get out of a mover's way.
  double in_place_turn_rate(bool among_movers) const;
};
SteeringLimits steering_limits(const FormationSpec& spec, const Formation& formation);
// The turn-rate limits at one speed, for callers that steer many times at it.
struct TurnRates {
  double left = 0, right = 0;
};
TurnRates turn_rates(const SteeringLimits& limits, double speed);
// Inline: the planner's sweeps steer at every integration step.
inline Command steer_towards(const UnicycleState& leader, double desired_heading, double speed,
                             const TurnRates& rates, double heading_gain) {
  return {speed, std::clamp(heading_gain * wrap_angle(desired_heading - leader.theta), -rates.right,
                            rates.left)};
}
Command steer_towards(const UnicycleState& leader, double desired_heading, double speed,
                      const SteeringLimits& limits);

}  // namespace formsim
