#include "formsim/control/unicycle.hpp"

#include <numbers>

namespace formsim {

double wrap_angle(double a) {
  constexpr double two_pi = 2 * std::numbers::pi;
  a = std::fmod(a, two_pi);
  if (a <= -std::numbers::pi) a += two_pi;
  if (a > std::numbers::pi) a -= two_pi;
  return a;
}

Pose integrate_unicycle(const Pose& pose, const Command& u, double dt) {
  Pose out;
  out.theta = pose.theta + u.w * dt;
  if (std::abs(u.w) < 1e-12) {
    out.p = pose.p + u.v * dt * heading(pose.theta);
  } else {
    // Eq. (1) integrated along the arc of radius v/w.
    const double r = u.v / u.w;
    out.p = pose.p + r * Vec2(std::sin(out.theta) - std::sin(pose.theta),
                              -std::cos(out.theta) + std::cos(pose.theta));
  }
  return out;
}

}  // namespace formsim
