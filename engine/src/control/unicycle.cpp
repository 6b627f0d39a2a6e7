#include "formsim/control/unicycle.hpp"

#include <numbers>

namespace formsim {

double wrap_angle_by_fmod(double a) {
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
  Pose out;
  out.theta = pose.theta + u.w * dt;
  out.p = pose.p + (u.v * dt * sinc(half)) * heading(pose.theta + half);
  return out;
}

}  // namespace formsim
