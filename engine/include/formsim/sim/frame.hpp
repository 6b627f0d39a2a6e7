// What the simulation shows the outside world after each step. The renderer,
// the recorder and the editor read frames; none of them touches Box2D.
#pragma once

#include "formsim/scene/obstacle_motion.hpp"
#include "formsim/scene/scene.hpp"
#include "formsim/sim/contact_event.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace formsim {

// The four steps of the paper's Table 1, plus the end state.
enum class TableStep { Detect, LookForFreeRegion, Avoid, GoToDestination, Arrived };
const char* to_string(TableStep step);

struct AgentFrame {
  Vec2 p{0, 0};
  double theta = 0;  // rad
  double v = 0;      // commanded forward speed
  double w = 0;      // commanded turn rate, rad/s
  bool saturated = false;
};

// The planner's reasoning, for the overlays. Empty when the planner has none.
struct PlannerView {
  TableStep step = TableStep::GoToDestination;
  std::vector<Vec2> free_region;    // world polygon (rectangle corners or circle samples)
  std::vector<Vec2> swept_region;   // world polygon: the region swept over the look-ahead
  double goal_heading = 0;          // rad
  double chosen_heading = 0;        // rad
  std::vector<Vec2> sensed_points;  // the leader's obstacle memory
  std::vector<Vec2> last_scan;      // hits of the latest sensor update
  // What moves, as the leader predicts it: each tracked body swept over the
  // prediction horizon (world outlines), as the planner sees it.
  std::vector<std::vector<Vec2>> moving_sweeps;
  // The route layer's route, leader to goal (empty without one, or when the
  // way is straight), and its verdict that no route exists.
  std::vector<Vec2> route;
  bool unreachable = false;
  // The commanded shape while it differs from the scene's (formation.reshape):
  // each agent's slot, world frame, at the leader's pose, in agent order;
  // empty otherwise.
  std::vector<Vec2> commanded_slots;
};

struct Frame {
  std::uint64_t step = 0;
  double time = 0;
  std::vector<AgentFrame> agents;  // same order as Scene::agents
  int contacts_total = 0;
  std::vector<ContactEvent> new_contacts;      // begun during the last step
  std::vector<ObstacleShift> obstacle_shifts;  // where the moving obstacles are
  double formation_error = 0;                  // max over pairs |l - l_d| / d, now
  double min_clearance = 0;                    // smallest surface distance so far in the run
  // Each formation's leader's planner, in scene order: formation k's is
  // planners[k] (planner_of(frame, k)). A single formation has one.
  std::vector<PlannerView> planners = std::vector<PlannerView>(1);
  bool finished = false;
  bool reached_goal = false;  // every leader reached its goal
};

inline const PlannerView& planner_of(const Frame& frame, std::size_t k) {
  return frame.planners.at(k);
}

}  // namespace formsim
