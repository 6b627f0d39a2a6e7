// Validation of a scene's formations: each formation is checked with the
// scene's shared parts as a single-formation scene would be, its key paths and
// lines mapped back to formations[k]; then what only the whole scene can get
// wrong: agent ids shared between formations, a follower of another
// formation's agent, start disks overlapping across formations.
#include "scene_validate_detail.hpp"

#include "formsim/scene/formations.hpp"
#include "formsim/scene/scene_io.hpp"

#include <map>

namespace formsim {

namespace {

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

// Formation k's own keys (agents, leader, maybe formation) under the paths a
// single-formation scene has; the shared keys (time, obstacles, ...) as they are.
SourceLines view_lines(const SourceLines& lines, const std::string& prefix) {
  SourceLines out;
  for (const auto& [path, line] : lines)
    if (!starts_with(path, "formations")) out[path] = line;
  for (const auto& [path, line] : lines)
    if (starts_with(path, prefix)) out[path.substr(prefix.size())] = line;
  return out;
}

}  // namespace

void validate_scene(const Scene& s, const std::string& file, const SourceLines& lines) {
  auto fail = [&](const std::string& path, const std::string& message) {
    throw SceneError(file, detail::line_for(lines, path), path, message);
  };
  if (s.formations.empty()) fail("formations", "must list at least one formation");
  // The single spelling's key paths are the file's own: no formations[0] prefix.
  if (s.spelt_single()) return detail::validate_one_formation(s, s.formations.front(), file, lines);

  // Which formation each id belongs to, before the per-formation checks, so
  // that a follower of another formation's agent is told so.
  std::map<std::string, std::size_t> owner;
  for (std::size_t k = 0; k < s.formations.size(); ++k) {
    const auto& agents = s.formations[k].agents;
    for (std::size_t i = 0; i < agents.size(); ++i) {
      const std::string p =
          "formations[" + std::to_string(k) + "].agents[" + std::to_string(i) + "]";
      const auto [it, fresh] = owner.emplace(agents[i].id, k);
      if (!fresh && it->second != k)
        fail(p + ".id", "agent id '" + agents[i].id + "' is already used in formations[" +
                            std::to_string(it->second) + "]; ids are unique across formations");
    }
  }
  for (std::size_t k = 0; k < s.formations.size(); ++k) {
    const auto& agents = s.formations[k].agents;
    for (std::size_t i = 0; i < agents.size(); ++i)
      for (std::size_t j = 0; j < agents[i].leaders.size(); ++j) {
        const auto it = owner.find(agents[i].leaders[j]);
        if (it == owner.end() || it->second == k) continue;
        const std::string p =
            "formations[" + std::to_string(k) + "].agents[" + std::to_string(i) + "]" +
            (agents[i].role == Role::Sbc ? ".leader" : ".leaders[" + std::to_string(j) + "]");
        fail(p, "'" + agents[i].id + "' follows '" + agents[i].leaders[j] + "' of formations[" +
                    std::to_string(it->second) +
                    "]; a follower's leaders are in its own formation");
      }
  }

  for (std::size_t k = 0; k < s.formations.size(); ++k) {
    const std::string prefix = "formations[" + std::to_string(k) + "].";
    const bool own_formation = s.formations[k].own_formation;
    try {
      detail::validate_one_formation(s, s.formations[k], file, view_lines(lines, prefix));
    } catch (const SceneError& e) {
      const std::string& p = e.key_path();
      const bool ours = starts_with(p, "agents") || starts_with(p, "leader") ||
                        (own_formation && starts_with(p, "formation"));
      if (!ours) throw;
      throw SceneError(e.file(), e.line(), prefix + p, e.message());
    }
  }

  // One physics world: one agent radius, and no start disks overlapping.
  const double r = s.formations[0].formation.agent_radius;
  const std::vector<AgentSpec> all = all_agents(s);
  for (std::size_t k = 0; k < s.formations.size(); ++k) {
    const FormationEntry& e = s.formations[k];
    const std::string prefix = "formations[" + std::to_string(k) + "].";
    if (e.formation.agent_radius != r)
      fail(e.own_formation ? prefix + "formation.agent_radius" : "formation.agent_radius",
           "all formations share one agent radius (that of formations[0]) in this version");
    for (std::size_t i = 0; i < e.agents.size(); ++i) {
      const AgentSpec& a = e.agents[i];
      for (std::size_t m = first_agent(s, k); m-- > 0;) {
        const AgentSpec& b = all[m];
        if ((Vec2(a.x, a.y) - Vec2(b.x, b.y)).norm() <= 2 * r)
          fail(prefix + "agents[" + std::to_string(i) + "].pose",
               "agent '" + a.id + "' starts overlapping agent '" + b.id + "' of another formation");
      }
    }
  }
}

}  // namespace formsim
