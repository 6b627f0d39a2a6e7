// Accumulates the run metrics step by step, without per-step allocation.
#pragma once

#include "formsim/control/formation.hpp"
#include "formsim/physics/contact_log.hpp"
#include "formsim/physics/world.hpp"
#include "formsim/sim/metrics.hpp"

#include <vector>

namespace formsim {

class MetricsAccumulator {
 public:
  MetricsAccumulator(const Scene& scene, const Formation& formation, const PhysicsWorld& physics);

  void after_step(double time, const std::vector<UnicycleState>& states,
                  const std::vector<char>& saturated, const std::vector<ContactEvent>& contacts);

  int contacts() const { return m_.contacts; }
  bool reached_goal() const { return m_.reached_goal; }
  double min_clearance() const { return m_.min_clearance; }
  double current_formation_error() const { return current_error_; }
  Metrics result() const;

 private:
  void update_clearance(double time, const std::vector<UnicycleState>& states);

  const Scene& scene_;
  const Formation& formation_;
  const PhysicsWorld& physics_;
  Metrics m_;
  double dt_;
  Vec2 last_leader_;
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
};

}  // namespace formsim
