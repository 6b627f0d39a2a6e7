#include "formsim/planning/planner.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace formsim {

namespace {

// Andrew's monotone chain; the slots are few, so this runs once per planner.
std::vector<Vec2> convex_hull(std::vector<Vec2> p) {
  std::sort(p.begin(), p.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (p.size() < 3) return p;
  auto cross = [](const Vec2& o, const Vec2& a, const Vec2& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Vec2> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

}  // namespace

SteeringLimits steering_limits(const Scene& scene, const Formation& formation) {
  SteeringLimits s;
  s.max_speed = scene.formation.max_speed;
  s.max_turn_rate = scene.formation.max_turn_rate_deg * std::numbers::pi / 180.0;
  s.min_turn_radius = 0.75 * scene.formation.spacing;
  s.slot_hull = convex_hull(formation.slots());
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

double SteeringLimits::in_place_turn_rate() const {
  double reach = 0;
  for (const Vec2& r : slot_hull) reach = std::max(reach, r.norm());
  const double w = 0.5 * slot_speed_share * max_speed / std::max(reach, 1e-9);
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
