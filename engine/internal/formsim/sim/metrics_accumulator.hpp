// Accumulates the run metrics step by step, without per-step allocation.
#pragma once

#include "formsim/control/formation.hpp"
#include "formsim/physics/world.hpp"
#include "formsim/sim/contact_event.hpp"
#include "formsim/sim/metrics.hpp"

#include <algorithm>
#include <vector>

namespace formsim {

class MetricsAccumulator {
 public:
  // Formation `f` of `scene`, whose agents are the physics world's agents
  // from `first_agent` on.
  MetricsAccumulator(const Scene& scene, const FormationEntry& f, const Formation& formation,
                     const PhysicsWorld& physics, int first_agent = 0);

  void after_step(double time, const std::vector<UnicycleState>& states,
                  const std::vector<char>& saturated, const std::vector<ContactEvent>& contacts);

  int contacts() const { return m_.contacts; }
  bool reached_goal() const { return m_.reached_goal; }
  double min_clearance() const { return std::min(clearance_before_, clearance_after_); }
  // The smallest clearance after formation.settle_time: where the agents
  // start (a wall just behind them) does not count. Infinite before then.
  double min_clearance_after_settle() const { return clearance_after_; }
  double current_formation_error() const { return current_error_; }
  // The formation error's sum of squares and sample count so far, so that
  // several formations' errors combine into one rms.
  double error_sum_sq() const { return error_sum_sq_; }
  std::uint64_t error_samples() const { return error_samples_; }
  Metrics result() const;

 private:
  void update_clearance(double time, const std::vector<UnicycleState>& states);

  const FormationEntry& entry_;
  const Formation& formation_;
  const PhysicsWorld& physics_;
  int first_;
  Metrics m_;
  double dt_;
  double slack_;  // clearance is looked for this far past the minimum so far
  Vec2 last_leader_;
  bool shrunk_ = false;  // the commanded shape was shrunk at the last step
  double last_w_ = 0;    // the leader's turn rate command at the last step
  int w_side_ = 0;       // the side it last turned to beyond the band: -1, 0 or 1
  double w_tv_ = 0;
  int w_sign_changes_ = 0;
  Vec2 stall_from_;         // where the leader last made progress
  double stall_since_ = 0;  // and when
  double time_ = 0;         // of the last step
  double current_error_ = 0;
  double error_sum_sq_ = 0;
  std::uint64_t error_samples_ = 0;
  // An agent's clearance falls by at most the distance it has moved plus the
  // distance the fastest obstacle can have moved, so it is recomputed only
  // when it could set a new minimum.
  double obstacle_speed_;
  std::vector<double> clearance_bound_;
  std::vector<Vec2> clearance_from_;
  std::vector<double> clearance_time_;
  // The minimum up to settle_time and after it; the bounds are checked
  // against the one of the current phase, so each stays exact.
  double clearance_before_;
  double clearance_after_;
  bool settled_ = false;
};

}  // namespace formsim
