#include "formsim/control/formation_control.hpp"

#include <algorithm>
#include <cmath>

namespace formsim {

namespace {

// relative() with the two headings' unit vectors given: a follower with two
// leaders computes its own once.
Relative relative_to(const UnicycleState& leader, const Vec2& e_leader,
                     const UnicycleState& follower, const Vec2& e_follower, double delta) {
  const Vec2 r = follower.p + delta * e_follower - leader.p;
  Relative rel;
  rel.l = r.norm();
  const double inv = rel.l > 0 ? 1.0 / rel.l : 0.0;
  // r in the leader's frame gives psi, in the follower's frame gamma.
  rel.cos_psi = rel.l > 0 ? (e_leader.x() * r.x() + e_leader.y() * r.y()) * inv : 1.0;
  rel.sin_psi = (e_leader.x() * r.y() - e_leader.y() * r.x()) * inv;
  rel.cos_gamma = rel.l > 0 ? (e_follower.x() * r.x() + e_follower.y() * r.y()) * inv : 1.0;
  rel.sin_gamma = (e_follower.x() * r.y() - e_follower.y() * r.x()) * inv;
  return rel;
}

// Eq. (2) with the bearing psi measured in a frame turning at w_frame: the
// leader's own (sbc_with), or the formation leader's for a follower of a
// follower (sbc_command_in_frame). The leader's velocity enters through
// rel's angles to the leader's heading either way.
Command sbc_from(const UnicycleState& leader, const Relative& rel, double psi, double w_frame,
                 const SbcTarget& t, double delta, const Gains& gains) {
  const double cg = rel.cos_gamma, sg = rel.sin_gamma;
  // docs/design.md §3: b1 makes l' = k1 (l_d - l) + l_d'; b2 makes psi' = k2 e_psi + psi_d'.
  const double b1 = gains.k1 * (t.l_d - rel.l) + t.l_d_dot + leader.v * rel.cos_psi;
  const double b2 = rel.l * (gains.k2 * wrap_angle(t.psi_d - psi) + t.psi_d_dot) -
                    leader.v * rel.sin_psi + rel.l * w_frame;
  // [cos g, sin g; -sin g, cos g] [v; delta w] = [b1; b2] is a rotation: invert by transpose.
  return {b1 * cg - b2 * sg, (b1 * sg + b2 * cg) / delta};
}

Command sbc_with(const UnicycleState& leader, const Relative& rel, const SbcTarget& t, double delta,
                 const Gains& gains) {
  return sbc_from(leader, rel, rel.psi(), leader.w, t, delta, gains);
}

}  // namespace

Relative relative(const UnicycleState& leader, const UnicycleState& follower, double delta) {
  return relative_to(leader, heading(leader.theta), follower, heading(follower.theta), delta);
}

Command sbc_command(const UnicycleState& leader, const UnicycleState& follower, const SbcTarget& t,
                    double delta, const Gains& gains) {
  return sbc_command(leader, heading(leader.theta), follower, heading(follower.theta), t, delta,
                     gains);
}

Command sbc_command(const UnicycleState& leader, const Vec2& e_leader,
                    const UnicycleState& follower, const Vec2& e_follower, const SbcTarget& t,
                    double delta, const Gains& gains) {
  return sbc_with(leader, relative_to(leader, e_leader, follower, e_follower, delta), t, delta,
                  gains);
}

Command sbc_command_in_frame(const UnicycleState& leader, const Vec2& e_leader,
                             const UnicycleState& follower, const Vec2& e_follower,
                             const Vec2& e_frame, double w_frame, const SbcTarget& t, double delta,
                             const Gains& gains) {
  const Relative rel = relative_to(leader, e_leader, follower, e_follower, delta);
  const Vec2 r = follower.p + delta * e_follower - leader.p;
  const double psi = std::atan2(e_frame.x() * r.y() - e_frame.y() * r.x(),
                                e_frame.x() * r.x() + e_frame.y() * r.y());
  return sbc_from(leader, rel, psi, w_frame, t, delta, gains);
}

SscResult ssc_command(const UnicycleState& li, const UnicycleState& lj, const UnicycleState& f,
                      double l_ik_d, double l_jk_d, const SbcTarget& fallback_i,
                      const SbcTarget& fallback_j, double delta, const Gains& gains, double guard) {
  return ssc_command(li, heading(li.theta), lj, heading(lj.theta), f, heading(f.theta), l_ik_d,
                     l_jk_d, fallback_i, fallback_j, delta, gains, guard);
}

SscResult ssc_command(const UnicycleState& li, const Vec2& e_i, const UnicycleState& lj,
                      const Vec2& e_j, const UnicycleState& f, const Vec2& ef, double l_ik_d,
                      double l_jk_d, const SbcTarget& fallback_i, const SbcTarget& fallback_j,
                      double delta, const Gains& gains, double guard) {
  const Relative ri = relative_to(li, e_i, f, ef, delta);
  const Relative rj = relative_to(lj, e_j, f, ef, delta);
  // sin(g_jk - g_ik), by the difference formula.
  const double det = rj.sin_gamma * ri.cos_gamma - rj.cos_gamma * ri.sin_gamma;
  if (std::abs(det) < guard) {
    // Collinear leaders and follower: eq. (3) is singular; hold formation on the nearer leader.
    const bool use_i = ri.l <= rj.l;
    return {use_i ? sbc_with(li, ri, fallback_i, delta, gains)
                  : sbc_with(lj, rj, fallback_j, delta, gains),
            true};
  }
  const double b1 = gains.k1 * (l_ik_d - ri.l) + li.v * ri.cos_psi;
  const double b2 = gains.k2 * (l_jk_d - rj.l) + lj.v * rj.cos_psi;
  // Eq. (3): [cos g_ik, sin g_ik; cos g_jk, sin g_jk] [v; delta w] = [b1; b2].
  SscResult res;
  res.command.v = (b1 * rj.sin_gamma - b2 * ri.sin_gamma) / det;
  res.command.w = (b2 * ri.cos_gamma - b1 * rj.cos_gamma) / (delta * det);
  return res;
}

}  // namespace formsim
