#include "formsim/control/formation_control.hpp"

#include <algorithm>
#include <cmath>

namespace formsim {

Relative relative(const UnicycleState& leader, const UnicycleState& follower, double delta) {
  const Vec2 q = follower.p + delta * heading(follower.theta);
  const Vec2 r = q - leader.p;
  Relative rel;
  rel.l = r.norm();
  rel.psi = wrap_angle(std::atan2(r.y(), r.x()) - leader.theta);
  rel.gamma = wrap_angle(leader.theta + rel.psi - follower.theta);
  return rel;
}

Command sbc_command(const UnicycleState& leader, const UnicycleState& follower,
                    const SbcTarget& t, double delta, const Gains& gains) {
  const Relative rel = relative(leader, follower, delta);
  const double cg = std::cos(rel.gamma), sg = std::sin(rel.gamma);
  // DESIGN.md §3: b1 makes l' = k1 (l_d - l) + l_d'; b2 makes psi' = k2 e_psi + psi_d'.
  const double b1 = gains.k1 * (t.l_d - rel.l) + t.l_d_dot + leader.v * std::cos(rel.psi);
  const double b2 = rel.l * (gains.k2 * wrap_angle(t.psi_d - rel.psi) + t.psi_d_dot) -
                    leader.v * std::sin(rel.psi) + rel.l * leader.w;
  // [cos g, sin g; -sin g, cos g] [v; delta w] = [b1; b2] is a rotation: invert by transpose.
  return {b1 * cg - b2 * sg, (b1 * sg + b2 * cg) / delta};
}

SscResult ssc_command(const UnicycleState& li, const UnicycleState& lj,
                      const UnicycleState& f, double l_ik_d, double l_jk_d,
                      const SbcTarget& fallback_i, const SbcTarget& fallback_j, double delta,
                      const Gains& gains, double guard) {
  const Relative ri = relative(li, f, delta);
  const Relative rj = relative(lj, f, delta);
  const double det = std::sin(rj.gamma - ri.gamma);
  if (std::abs(det) < guard) {
    // Collinear leaders and follower: eq. (3) is singular; hold formation on the nearer leader.
    const bool use_i = ri.l <= rj.l;
    return {use_i ? sbc_command(li, f, fallback_i, delta, gains)
                  : sbc_command(lj, f, fallback_j, delta, gains),
            true};
  }
  const double b1 = gains.k1 * (l_ik_d - ri.l) + li.v * std::cos(ri.psi);
  const double b2 = gains.k2 * (l_jk_d - rj.l) + lj.v * std::cos(rj.psi);
  // Eq. (3): [cos g_ik, sin g_ik; cos g_jk, sin g_jk] [v; delta w] = [b1; b2].
  SscResult res;
  res.command.v = (b1 * std::sin(rj.gamma) - b2 * std::sin(ri.gamma)) / det;
  res.command.w = (b2 * std::cos(ri.gamma) - b1 * std::cos(rj.gamma)) / (delta * det);
  return res;
}

bool saturate(Command& u, double max_v, double max_w) {
  const Command before = u;
  u.v = std::clamp(u.v, -max_v, max_v);
  u.w = std::clamp(u.w, -max_w, max_w);
  return u.v != before.v || u.w != before.w;
}

}  // namespace formsim
