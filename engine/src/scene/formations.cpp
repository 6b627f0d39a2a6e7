#include "formsim/scene/formations.hpp"

namespace formsim {

std::vector<AgentSpec> all_agents(const Scene& scene) {
  std::vector<AgentSpec> out;
  for (const FormationEntry& e : scene.formations)
    out.insert(out.end(), e.agents.begin(), e.agents.end());
  return out;
}

std::size_t first_agent(const Scene& scene, std::size_t k) {
  std::size_t n = 0;
  for (std::size_t j = 0; j < k && j < scene.formations.size(); ++j)
    n += scene.formations[j].agents.size();
  return n;
}

}  // namespace formsim
