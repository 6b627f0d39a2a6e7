// Every contact that begins touching, agent-obstacle and agent-agent. The
// physics logs them; frames and observers hand them out, so the type is public.
#pragma once

#include "formsim/scene/scene.hpp"

#include <cstdint>
#include <vector>

namespace formsim {

struct ContactEvent {
  enum class Other { Agent, Obstacle, Wall };
  std::uint64_t step = 0;
  double time = 0;
  int agent = 0;  // index into Scene::agents
  Other other_kind = Other::Obstacle;
  int other = 0;     // agent index, obstacle index, or wall index (0..3: bottom, right, top, left)
  Vec2 point{0, 0};  // world point of the first manifold point
};

const char* to_string(ContactEvent::Other kind);

}  // namespace formsim
