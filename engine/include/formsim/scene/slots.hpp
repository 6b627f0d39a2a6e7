// The desired shape of a formation, from the scene alone: every agent's slot
// in the leader's frame, and how well conditioned an SSC follower's law
// (eq. 3) is at that shape. Shared by the controllers and the validator.
#pragma once

#include "formsim/scene/scene.hpp"

#include <vector>

namespace formsim {

// Below this |sin(g_jk - g_ik)| the SSC law (eq. 3) is too close to singular
// and falls back to SBC on the nearer leader (docs/design.md §3).
inline constexpr double kSscGuard = 0.2;

// Slot of each agent in the leader's frame (x forward): its `slot` key, or
// its start pose seen from the leader (agents[0]). The leader's is (0, 0).
std::vector<Vec2> formation_slots(const std::vector<AgentSpec>& agents);

// sin(g_jk - g_ik), eq. (3)'s determinant, with the formation at rest in its
// desired shape: every heading equal, so gamma is the bearing of the
// follower's offset point q_k = slot_k + (delta, 0) from each leader, and the
// value is the sine of the angle at q_k between the two leaders. Zero when
// the three are collinear or a leader's slot coincides with q_k.
double ssc_conditioning(const Vec2& slot_i, const Vec2& slot_j, const Vec2& slot_k, double delta);

}  // namespace formsim
