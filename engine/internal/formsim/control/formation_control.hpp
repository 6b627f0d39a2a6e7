// The followers' control laws, docs/design.md §3 (the paper's eqs. 2-3, corrected).
// Each follower is controlled at its offset point q = p + delta e(theta).
#pragma once

#include "formsim/control/unicycle.hpp"
#include "formsim/scene/scene.hpp"
#include "formsim/scene/slots.hpp"

#include <algorithm>
#include <cmath>

namespace formsim {

// Separation l and bearing psi of follower f's offset point seen from leader i
// (psi in i's frame), and gamma = theta_i + psi - theta_f. The laws only need
// their cosines and sines, which come from the offset vector itself (rotated
// into each frame), not from trigonometry; the angles are there on demand.
struct Relative {
  double l = 0;
  double cos_psi = 1, sin_psi = 0;
  double cos_gamma = 1, sin_gamma = 0;
  double psi() const { return std::atan2(sin_psi, cos_psi); }
  double gamma() const { return std::atan2(sin_gamma, cos_gamma); }
};
Relative relative(const UnicycleState& leader, const UnicycleState& follower, double delta);

struct SbcTarget {
  double l_d = 0;
  double psi_d = 0;
  double l_d_dot = 0;
  double psi_d_dot = 0;
};

// SBC, eq. (2) corrected, in the nonsingular form: closed loop e_l' = -k1 e_l,
// e_psi' = -k2 e_psi for any delta > 0 and l > 0. Unsaturated.
Command sbc_command(const UnicycleState& leader, const UnicycleState& follower,
                    const SbcTarget& target, double delta, const Gains& gains);

struct SscResult {
  Command command;
  bool guarded = false;  // collinear: SBC on the nearer leader was used instead
};

// SSC, eq. (3) corrected: holds l_ik and l_jk. Near collinearity
// (|sin(g_jk - g_ik)| < guard) it falls back to SBC on the nearer leader,
// holding the bearing `fallback_i` (or `fallback_j`) from that leader.
SscResult ssc_command(const UnicycleState& leader_i, const UnicycleState& leader_j,
                      const UnicycleState& follower, double l_ik_d, double l_jk_d,
                      const SbcTarget& fallback_i, const SbcTarget& fallback_j, double delta,
                      const Gains& gains, double guard = kSscGuard);

// The same two laws with each agent's heading unit vector (heading(theta))
// given: a formation computes every agent's once per step, however many
// laws read it, instead of once per law.
Command sbc_command(const UnicycleState& leader, const Vec2& e_leader,
                    const UnicycleState& follower, const Vec2& e_follower, const SbcTarget& target,
                    double delta, const Gains& gains);
SscResult ssc_command(const UnicycleState& leader_i, const Vec2& e_i, const UnicycleState& leader_j,
                      const Vec2& e_j, const UnicycleState& follower, const Vec2& e_follower,
                      double l_ik_d, double l_jk_d, const SbcTarget& fallback_i,
                      const SbcTarget& fallback_j, double delta, const Gains& gains,
                      double guard = kSscGuard);

// SBC keeping the bearing in another frame than the leader's: that of heading
// e_frame, turning at w_frame (docs/design.md §3). A follower of a follower
// takes the formation leader's, so that its slot does not swing with its
// own leader's heading (which eq. 2 leaves free: standing, or turning in
// place, a follower's heading stays wherever it is).
Command sbc_command_in_frame(const UnicycleState& leader, const Vec2& e_leader,
                             const UnicycleState& follower, const Vec2& e_follower,
                             const Vec2& e_frame, double w_frame, const SbcTarget& target,
                             double delta, const Gains& gains);

// Clips v to [-max_v, max_v] and w to [-max_w, max_w]; says whether it clipped.
inline bool saturate(Command& u, double max_v, double max_w) {
  const Command before = u;
  u.v = std::clamp(u.v, -max_v, max_v);
  u.w = std::clamp(u.w, -max_w, max_w);
  return u.v != before.v || u.w != before.w;
}

}  // namespace formsim
