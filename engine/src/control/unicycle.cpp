#include "formsim/control/unicycle.hpp"

#include <numbers>

namespace formsim {

double wrap_angle(double a) {
  // Most angles are in range already: skip fmod (the planner's sweeps wrap
  // at every integration step). fmod would return them unchanged.
  if (a > -std::numbers::pi && a <= std::numbers::pi) return a;
  constexpr double two_pi = 2 * std::numbers::pi;
  a = std::fmod(a, two_pi);
  if (a <= -std::numbers::pi) a += two_pi;
  if (a > std::numbers::pi) a -= two_pi;
  return a;
}

Pose integrate_unicycle(const Pose& pose, const Command& u, double dt) {
  // Eq. (1) integrated exactly along the arc, written as chord length times the
  // mean heading so that tiny turn rates lose no precision (sin x / x form).
  const double half = 0.5 * u.w * dt;
  const double sinc = std::abs(half) < 1e-4 ? 1.0 - half * half / 6.0 : std::sin(half) / half;
  Pose out;
  out.theta = pose.theta + u.w * dt;
  out.p = pose.p + (u.v * dt * sinc) * heading(pose.theta + half);
  return out;
}

}  // namespace formsim
