#include "formsim/sim/goal_progress.hpp"

#include "formsim/scene/formations.hpp"

#include <algorithm>

namespace formsim {

double goal_progress(const Scene& scene, const Frame& frame) {
  if (scene.formations.empty()) return 0;
  double sum = 0;
  for (std::size_t k = 0; k < scene.formations.size(); ++k) {
    const FormationEntry& f = scene.formations[k];
    const std::size_t leader = first_agent(scene, k);
    if (f.agents.empty() || leader >= frame.agents.size()) continue;
    const double tol = f.leader.goal_tolerance;
    const double start = (Vec2(f.agents[0].x, f.agents[0].y) - f.leader.goal).norm() - tol;
    const double now = (frame.agents[leader].p - f.leader.goal).norm() - tol;
    sum += start <= 0 ? 1.0 : std::clamp(1.0 - now / start, 0.0, 1.0);
  }
  return sum / static_cast<double>(scene.formations.size());
}

}  // namespace formsim
