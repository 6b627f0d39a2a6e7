#include "formsim/scene/scene_io.hpp"

#include <algorithm>
#include <map>

namespace formsim {

std::vector<std::string> scene_warnings(const Scene& scene) {
  std::vector<std::string> out;
  const bool single = scene.spelt_single();
  for (std::size_t k = 0; k < scene.formations.size(); ++k) {
    const FormationEntry& entry = scene.formations[k];
    // Links from the leader, by id: a follower is one more than the nearest
    // of its references (the file's order lists an agent's leaders first).
    std::map<std::string, int> links;
    for (std::size_t i = 0; i < entry.agents.size(); ++i) {
      const AgentSpec& a = entry.agents[i];
      if (a.role == Role::Leader) {
        links[a.id] = 0;
        continue;
      }
      int nearest = 1 << 20;
      for (const std::string& l : a.leaders) {
        const auto it = links.find(l);
        if (it != links.end()) nearest = std::min(nearest, it->second);
      }
      links[a.id] = nearest + 1;
      if (nearest < 1 || nearest >= (1 << 20)) continue;
      std::string refs;
      for (const std::string& l : a.leaders) refs += (refs.empty() ? "" : ", ") + l;
      const std::string path =
          single ? "agents[" + std::to_string(i) + "]"
                 : "formations[" + std::to_string(k) + "].agents[" + std::to_string(i) + "]";
      const bool one = a.leaders.size() == 1;
      out.push_back(path + " (" + a.id + ") follows " + refs +
                    (one ? ", not the leader" : ", neither the leader") + ": its error adds to " +
                    (one ? refs + "'s" : "theirs") + " (" + std::to_string(nearest + 1) +
                    " links from the leader), and it swings wide in turns");
    }
  }
  return out;
}

}  // namespace formsim
