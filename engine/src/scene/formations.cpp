#include "formsim/scene/formations.hpp"

namespace formsim {

std::size_t formation_count(const Scene& scene) {
  return scene.formations.empty() ? 1 : scene.formations.size();
}

Scene formation_view(const Scene& scene, std::size_t k) {
  if (scene.formations.empty()) return scene;
  Scene v = scene;
  v.formations.clear();
  const FormationEntry& e = scene.formations.at(k);
  if (e.formation) v.formation = *e.formation;
  v.agents = e.agents;
  v.leader = e.leader;
  return v;
}

std::vector<AgentSpec> all_agents(const Scene& scene) {
  if (scene.formations.empty()) return scene.agents;
  std::vector<AgentSpec> out;
  for (const FormationEntry& e : scene.formations)
    out.insert(out.end(), e.agents.begin(), e.agents.end());
  return out;
}

const LeaderSpec& leader_of(const Scene& scene, std::size_t k) {
  return scene.formations.empty() ? scene.leader : scene.formations[k].leader;
}

std::size_t first_agent(const Scene& scene, std::size_t k) {
  std::size_t n = 0;
  for (std::size_t j = 0; j < k && j < scene.formations.size(); ++j)
    n += scene.formations[j].agents.size();
  return n;
}

Scene combined_view(const Scene& scene) {
  if (scene.formations.empty()) return scene;
  Scene v = formation_view(scene, 0);
  v.formations = scene.formations;
  v.agents = all_agents(scene);
  return v;
}

}  // namespace formsim
