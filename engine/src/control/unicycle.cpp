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
  // The series to h^4 is within 1.3e-14 of sin(h)/h below 0.02 (the next term
  // is h^6 / 5040), and spares a sine at every step of the planner's sweeps.
  const double half = 0.5 * u.w * dt;
  const double h2 = half * half;
  const double sinc = std::abs(half) < 0.02 ? 1.0 - h2 / 6.0 * (1.0 - h2 / 20.0) : std::sin(half) / half;
  Pose out;
  out.theta = pose.theta + u.w * dt;
  out.p = pose.p + (u.v * dt * sinc) * heading(pose.theta + half);
  return out;
}

}  // namespace formsim
