// Random scenes a formation can solve, for tests and `formsim generate`.
// Obstacles are scattered so that the surfaces of any two stand further
// apart than the free region is wide: some route always exists, but the
// leader still has to find it. The same seed gives the same scene on every
// platform (no std:: distributions, whose output is implementation-defined).
#pragma once

#include "formsim/scene/scene.hpp"

#include <cstdint>
#include <vector>

namespace formsim::registry {

Scene generated_scene(std::uint64_t seed);
// The `traps` family: two or three traps across the straight way to the
// goal (a gate of two posts, a pocket of three walls open toward the start,
// or a wall with a door), each narrower than the formation but not than the
// leader, within 55 units of the way; above and below them the formation
// always has room to go round. A local rule gets caught in them; a route
// goes round.
Scene traps_scene(std::uint64_t seed);
// The traps family's pockets alone: U-shaped traps on the way.
Scene pockets_scene(std::uint64_t seed);
// Walls across the whole field, each with one door the formation fits,
// consecutive doors on opposite halves.
Scene mazes_scene(std::uint64_t seed);
// The open field of the same seed with another formation (triangle, column,
// line abreast, diamond, wedge with an SSC or an SBC rear rank, by seed % 6).
Scene shapes_scene(std::uint64_t seed);
// Patrols crossing the way back and forth, and scattered posts.
Scene moving_scene(std::uint64_t seed);

// Every family `formsim generate --family` offers, by name: its scenes are
// named FAMILY-SEED (the open family's generated-SEED).
struct Family {
  const char* name;
  const char* help;
  Scene (*make)(std::uint64_t seed);
};
const std::vector<Family>& families();

// For the scaling benchmarks: a formation of `agents` (a leader in
// front plus followers in a grid of slots behind it, lanes d apart and ranks
// sqrt(3)/2 d apart; each follower is an sbc on the agent ahead of it, or an
// ssc of the agent ahead and its neighbour nearer the middle lane; 3 agents
// give the paper's triangle) heading +x along a clear corridor, with
// `obstacles` small circles (radius 0.5..1.5) scattered over the rest of a
// fixed 3000 x 1200 field, so the sensor sees them on either side. The
// scene validates (validate_scene); the goal is 2800 units ahead, so the
// formation runs for minutes of simulated time before it finishes.
Scene scaling_scene(int agents, int obstacles, std::uint64_t seed = 1);

}  // namespace formsim::registry
