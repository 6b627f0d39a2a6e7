#include "formsim/scene/scene_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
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
      // An SBC follower keeping its bearing in the formation leader's frame
      // holds its slot through turns (docs/design.md §3); one keeping it to
      // its own leader's heading, or separations alone, swings off it.
      const bool framed =
          a.role == Role::Sbc && entry.formation.chain_bearing == ChainBearing::Formation;
      out.push_back(path + " (" + a.id + ") follows " + refs +
                    (one ? ", not the leader" : ", neither the leader") + ": its error adds to " +
                    (one ? refs + "'s" : "theirs") + " (" + std::to_string(nearest + 1) +
                    " links from the leader)" + (framed ? "" : ", and it swings wide in turns"));
    }
    // The shape is the start poses'; formation.spacing is d, the unit of the
    // formation error and of the turn radius, and should be their side: the
    // shortest link from a follower to one of its references.
    const std::string prefix = single ? "" : "formations[" + std::to_string(k) + "].";
    const double d = entry.formation.spacing;
    double side = -1;
    std::string from, to;
    for (const AgentSpec& a : entry.agents) {
      if (a.slot) continue;
      for (const std::string& l : a.leaders) {
        const auto ref = std::find_if(entry.agents.begin(), entry.agents.end(),
                                      [&](const AgentSpec& b) { return b.id == l; });
        if (ref == entry.agents.end() || ref->slot) continue;
        const double gap = std::hypot(a.x - ref->x, a.y - ref->y);
        if (side < 0 || gap < side) {
          side = gap;
          from = a.id;
          to = l;
        }
      }
    }
    if (side > 0 && d > 0 && std::abs(side - d) > 0.1 * d) {
      char buf[128];
      std::snprintf(buf, sizeof buf, ": the start poses' side is %.3g (%s to %s), not %.3g", side,
                    from.c_str(), to.c_str(), d);
      out.push_back(prefix + "formation.spacing" + buf +
                    ": the formation keeps the start poses' shape, and spacing (d) is the unit of "
                    "its error and of its turn radius (0.75 d); set it to their side");
    }
  }
  return out;
}

}  // namespace formsim
