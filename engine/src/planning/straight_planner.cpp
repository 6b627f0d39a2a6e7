// `straight`: no avoidance. The leader drives at constant speed toward the
// goal, turning gently enough that the formation holds.
#include "formsim/planning/straight_planner.hpp"

#include <cmath>

namespace formsim {

StraightPlanner::StraightPlanner(const FormationEntry& f, const Formation& formation)
    : goal_(f.leader.goal),
      speed_(f.leader.speed),
      limits_(steering_limits(f.formation, formation)) {}

Command StraightPlanner::plan(const PlannerInput& in, PlannerView& view) {
  const Vec2 to_goal = goal_ - in.leader.p;
  const double goal_heading = std::atan2(to_goal.y(), to_goal.x());
  view.step = TableStep::GoToDestination;
  view.goal_heading = goal_heading;
  view.chosen_heading = goal_heading;
  return steer_towards(in.leader, goal_heading, speed_, limits_);
}

}  // namespace formsim
