#include "formsim/planning/planner.hpp"

#include "formsim/scene/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace formsim {

SteeringLimits steering_limits(const FormationSpec& spec, const Formation& formation) {
  SteeringLimits s;
  s.max_speed = spec.max_speed;
  s.max_turn_rate = spec.max_turn_rate_deg * std::numbers::pi / 180.0;
  s.min_turn_radius = 0.75 * spec.spacing;
  s.slot_hull = geom::convex_hull(formation.slots());
  return s;
}

double SteeringLimits::turn_rate_limit(double v, double side) const {
  double w = std::min(max_turn_rate, v / min_turn_radius);
  // A slot r (leader frame) moves at v e_x + w x r; keep its speed below s:
  // (v - w r_y)^2 + (w r_x)^2 <= s^2, a quadratic in w for each hull corner.
  // s is never below 1.25 v, so the leader can always turn a little.
  const double s = std::max(slot_speed_share * max_speed, 1.25 * v);
  for (const Vec2& r : slot_hull) {
    const double a = r.squaredNorm();
    if (a < 1e-9) continue;  // the leader's own slot
    const double ry = side > 0 ? r.y() : -r.y();
    const double b = v * ry;  // half the linear coefficient, sign flipped
    const double c = v * v - s * s;
    w = std::min(w, (b + std::sqrt(b * b - a * c)) / a);
  }
  return w;
}

double SteeringLimits::in_place_turn_rate(bool among_movers) const {
  double reach = 0;
  for (const Vec2& r : slot_hull) reach = std::max(reach, r.norm());
  const double share = among_movers ? 0.5 * slot_speed_share : slot_speed_share;
  const double w = share * max_speed / std::max(reach, 1e-9);
  return std::min(max_turn_rate, w);
}

TurnRates turn_rates(const SteeringLimits& lim, double speed) {
  const double v = std::clamp(speed, 0.0, lim.max_speed);
  return {lim.turn_rate_limit(v, 1), lim.turn_rate_limit(v, -1)};
}

Command steer_towards(const UnicycleState& leader, double desired, double speed,
                      const SteeringLimits& lim) {
  const double v = std::clamp(speed, 0.0, lim.max_speed);
  return steer_towards(leader, desired, v, turn_rates(lim, v), lim.heading_gain);
}

}  // namespace formsim
