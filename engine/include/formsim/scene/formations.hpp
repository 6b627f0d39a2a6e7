// A scene's formations seen as one list of agents: the order of the physics
// world's agents and of Frame::agents, formation by formation.
#pragma once

#include "formsim/scene/scene.hpp"

#include <cstddef>
#include <vector>

namespace formsim {

// Every formation's agents in one list, formation by formation.
std::vector<AgentSpec> all_agents(const Scene& scene);

// The index in all_agents of formation k's first agent.
std::size_t first_agent(const Scene& scene, std::size_t k);

}  // namespace formsim
