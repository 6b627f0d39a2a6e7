// The formation graph: every agent's slot in the leader's frame, each
// follower's desired separation and bearing derived from the slots, and the
// per-tick follower commands (SBC or SSC) in graph order.
#pragma once

#include "formsim/control/formation_control.hpp"
#include "formsim/scene/scene.hpp"

#include <Eigen/Core>

#include <vector>

namespace formsim {

struct FollowerLaw {
  Role role = Role::Leader;
  int leader_i = -1;   // sbc: the leader; ssc: the first leader
  int leader_j = -1;   // ssc: the second leader
  SbcTarget target_i;  // desired (l, psi) from leader_i (also the SSC fallback)
  SbcTarget target_j;  // ssc: desired (l, psi) from leader_j
  // sbc after a follower: the bearing in the formation leader's frame
  // (formation.chain_bearing: formation).
  bool formation_frame = false;
};

class Formation {
 public:
  // The scene must be valid. Slots default to the start poses seen from the leader.
  explicit Formation(const FormationEntry& f);

  int size() const { return static_cast<int>(slots_.size()); }
  int leader() const { return 0; }
  // Slot of each agent in the leader's frame (x forward); the leader's is (0, 0).
  const std::vector<Vec2>& slots() const { return slots_; }
  // The commanded shape: the slots blended `beta` (0..1) of the way to
  // `target` (leader frame), beta changing at `rate` per second (the desired
  // separations' rate in eqs. (2) and (3)). The formation error is measured
  // against it.
  void set_reshape(const std::vector<Vec2>& target, double beta, double rate);
  double reshape() const { return beta_; }
  const FollowerLaw& law(int agent) const { return laws_[agent]; }
  double spacing() const { return spacing_; }

  // Desired centre distance of every agent pair (i < j), for the formation error.
  struct Pair {
    int i, j;
    double desired;
  };
  const std::vector<Pair>& pairs() const { return pairs_; }
  // max over pairs |actual - desired| / d, and the sum of squares for the RMS.
  // All n(n-1)/2 pairs (docs/design.md's metric), row by row in SIMD-sized runs:
  // 300 agents are 44,850 square roots per step. Not for concurrent calls on
  // one Formation (it keeps its scratch rows).
  void error(const std::vector<UnicycleState>& states, double& max_err, double& sum_sq) const;

  // Commands every follower in graph order: followers see their leaders'
  // commands of this tick (SSC needs v of both leaders). states[leader] must
  // hold the leader's command already. Writes v, w into states; returns the
  // number of SSC followers that fell back to SBC; `saturated` is set per agent.
  int command_followers(std::vector<UnicycleState>& states, std::vector<char>& saturated) const;

 private:
  void set_targets(const std::vector<Vec2>* target, double rate);
  std::vector<Vec2> slots_;
  std::vector<Vec2> base_slots_;  // the scene's
  double beta_ = 0;
  bool moving_ = false;  // the targets carry a rate
  std::vector<FollowerLaw> laws_;
  std::vector<Pair> pairs_;
  Eigen::ArrayXd desired_;                // pairs_[k].desired, in the same order
  mutable Eigen::ArrayXd xs_, ys_, row_;  // error()'s scratch
  mutable std::vector<Vec2> headings_;    // command_followers()'s: heading(theta) per agent
  double spacing_;
  double delta_;
  Gains gains_;
  double max_v_, max_w_;
};

}  // namespace formsim
