#include "formsim/scene/slots.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>

namespace formsim {

std::vector<Vec2> formation_slots(const std::vector<AgentSpec>& agents) {
  std::vector<Vec2> slots;
  if (agents.empty()) return slots;
  const AgentSpec& lead = agents.front();
  const Eigen::Rotation2Dd to_leader(-lead.theta_deg * std::numbers::pi / 180.0);
  slots.reserve(agents.size());
  for (const AgentSpec& a : agents)
    slots.push_back(a.slot ? *a.slot : Vec2(to_leader * (Vec2(a.x, a.y) - Vec2(lead.x, lead.y))));
  slots[0] = Vec2(0, 0);
  return slots;
}

double ssc_conditioning(const Vec2& slot_i, const Vec2& slot_j, const Vec2& slot_k, double delta) {
  const Vec2 q = slot_k + Vec2(delta, 0);
  const Vec2 a = q - slot_i, b = q - slot_j;
  const double na = a.norm(), nb = b.norm();
  if (!(na > 0) || !(nb > 0)) return 0;
  // sin(angle(b) - angle(a)) = (a x b) / (|a| |b|).
  return (a.x() * b.y() - a.y() * b.x()) / (na * nb);
}

}  // namespace formsim
