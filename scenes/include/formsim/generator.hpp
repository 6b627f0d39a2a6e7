// Random scenes a formation can solve, for tests and `formsim generate`.
// Obstacles are scattered so that the surfaces of any two stand further
// apart than the free region is wide: some route always exists, but the
// leader still has to find it. The same seed gives the same scene on every
// platform (no std:: distributions, whose output is implementation-defined).
#pragma once

#include "formsim/scene/scene.hpp"

#include <cstdint>

namespace formsim::registry {

Scene generated_scene(std::uint64_t seed);

}  // namespace formsim::registry
