// A frame built from a scene without running it, for drawing tests.
#pragma once

#include "formsim/scene/scene.hpp"
#include "formsim/sim/frame.hpp"

#include <numbers>

namespace formsim::test {

// Formation 0's agents at their start poses, at rest.
inline Frame start_frame(const Scene& s) {
  Frame f;
  for (const auto& a : s.formations[0].agents) {
    AgentFrame af;
    af.p = Vec2(a.x, a.y);
    af.theta = a.theta_deg * std::numbers::pi / 180;
    f.agents.push_back(af);
  }
  return f;
}

}  // namespace formsim::test
