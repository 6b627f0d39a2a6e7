// The unicycle model of eq. (1): x' = v cos(theta), y' = v sin(theta), theta' = w.
#pragma once

#include "formsim/control/sincos.hpp"
#include "formsim/scene/scene.hpp"

#include <cmath>
#include <numbers>

namespace formsim {

struct Pose {
  Vec2 p{0, 0};
  double theta = 0;  // rad
};

// A unicycle's pose and the command it is executing.
struct UnicycleState {
  Vec2 p{0, 0};
  double theta = 0;
  double v = 0;
  double w = 0;
};

struct Command {
  double v = 0;
  double w = 0;
};

inline Vec2 heading(double theta) {
  double s = 0, c = 0;
  sincos_of(theta, s, c);
  return {c, s};
}

// Wraps an angle to (-pi, pi]. Inline: the planner's sweeps wrap at every
// integration step, and most angles are in range already (fmod would return
// them unchanged); a call would spill every live register around it.
double wrap_angle_by_fmod(double a);
inline double wrap_angle(double a) {
  return a > -std::numbers::pi && a <= std::numbers::pi ? a : wrap_angle_by_fmod(a);
}

// sin(h) / h; below |h| = 0.02 by its series to h^4 (within 1.3e-14), which
// spares a sine at every step of the planner's sweeps.
inline double sinc(double h) {
  // The next term of the series is h^6 / 5040.
  const double h2 = h * h;
  if (std::abs(h) < 0.02) return 1.0 - h2 / 6.0 * (1.0 - h2 / 20.0);
  double s = 0, c = 0;
  sincos_of(h, s, c);
  return s / h;
}

// Exact integral of eq. (1) over dt with constant (v, w): arcs, or a line for w = 0.
Pose integrate_unicycle(const Pose& pose, const Command& u, double dt);

}  // namespace formsim
