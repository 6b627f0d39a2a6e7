// A scene with several formations seen as single-formation scenes,
// so that everything written for one formation (controllers, planners,
// validation, metrics) serves each of them unchanged.
#pragma once

#include "formsim/scene/scene.hpp"

#include <cstddef>
#include <vector>

namespace formsim {

// How many formations the scene has: 1 for a scene with top-level agents.
std::size_t formation_count(const Scene& scene);

// Formation k as a scene of its own: the scene's name, time, bounds and
// obstacles with formation k's agents, leader and formation parameters (the
// top-level ones unless it has its own). For a single-formation scene, k = 0
// gives the scene itself.
Scene formation_view(const Scene& scene, std::size_t k);

// Every formation's agents in one list, formation by formation: the order of
// the physics world's agents and of Frame::agents.
std::vector<AgentSpec> all_agents(const Scene& scene);

// Formation k's leader block (goal, speed, planner, sensor): the scene's own
// for a single-formation scene.
const LeaderSpec& leader_of(const Scene& scene, std::size_t k);

// The index in all_agents of formation k's first agent.
std::size_t first_agent(const Scene& scene, std::size_t k);

// The scene with all agents in `agents` and formation 0's leader and
// parameters in `leader` and `formation`, `formations` kept: for code that
// draws or records agents as one list (renderer, plot, trace). A
// single-formation scene is returned as it is.
Scene combined_view(const Scene& scene);

}  // namespace formsim
