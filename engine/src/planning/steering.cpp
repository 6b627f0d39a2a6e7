#include "formsim/planning/planner.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace formsim {

SteeringLimits steering_limits(const Scene& scene) {
  SteeringLimits s;
  s.max_speed = scene.formation.max_speed;
  s.max_turn_rate = scene.formation.max_turn_rate_deg * std::numbers::pi / 180.0;
  s.min_turn_radius = 1.5 * scene.formation.spacing;
  return s;
}

Command steer_towards(const UnicycleState& leader, double desired, double speed,
                      const SteeringLimits& lim) {
  Command u;
  u.v = std::clamp(speed, 0.0, lim.max_speed);
  // Turn radius v/|w| >= min_turn_radius, and never above the robot's own limit.
  const double w_max = std::min(lim.max_turn_rate, u.v / lim.min_turn_radius);
  u.w = std::clamp(lim.heading_gain * wrap_angle(desired - leader.theta), -w_max, w_max);
  return u;
}

}  // namespace formsim
