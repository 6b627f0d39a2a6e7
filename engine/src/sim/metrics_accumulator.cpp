#include "formsim/sim/metrics_accumulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace formsim {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// Clearance is looked for this far at first; beyond it an agent is "far".
constexpr double kFar = 1e6;
// A turn rate this small either side of zero is going straight on: crossing
// it does not count as turning the other way.
constexpr double kStraightBand = 0.5 * std::numbers::pi / 180;
}  // namespace

MetricsAccumulator::MetricsAccumulator(const Scene& scene, const FormationEntry& f,
                                       const Formation& formation, const PhysicsWorld& physics,
                                       int first_agent)
    : entry_(f),
      formation_(formation),
      physics_(physics),
      first_(first_agent),
      dt_(scene.time.dt),
      slack_(0.25 * f.formation.spacing),
      // A margin over the nominal speed: the kinematic bodies' velocity
      // corrections (moving_obstacles.cpp) may exceed it by float rounding.
      obstacle_speed_(max_obstacle_speed(scene) > 0 ? 1.01 * max_obstacle_speed(scene) + 0.01
                                                    : 0.0) {
  const int n = static_cast<int>(f.agents.size());
  clearance_bound_.assign(n, -kInf);
  clearance_from_.assign(n, Vec2(0, 0));
  clearance_time_.assign(n, 0.0);
  clearance_before_ = clearance_after_ = kInf;
  std::vector<UnicycleState> start(n);
  for (int i = 0; i < n; ++i) {
    const Pose p = physics.agent_pose(first_ + i);
    start[i].p = p.p;
    start[i].theta = p.theta;
  }
  last_leader_ = start[0].p;
  stall_from_ = start[0].p;
  double sum_sq = 0;
  formation_.error(start, current_error_, sum_sq);
  update_clearance(0.0, start);
}

void MetricsAccumulator::update_clearance(double time, const std::vector<UnicycleState>& states) {
  if (!settled_ && time > entry_.formation.settle_time) {
    settled_ = true;
    // Every agent is asked afresh for the new phase's minimum.
    std::fill(clearance_bound_.begin(), clearance_bound_.end(), -kInf);
  }
  double& least = settled_ ? clearance_after_ : clearance_before_;
  for (std::size_t i = 0; i < states.size(); ++i) {
    // Both the agent and the obstacles may have come closer.
    const double moved =
        (states[i].p - clearance_from_[i]).norm() + obstacle_speed_ * (time - clearance_time_[i]);
    if (clearance_bound_[i] - moved > least) continue;
    // Looking `slack` beyond the minimum so far keeps the bound above it for
    // a while: an agent with nothing that close is not asked again every step
    // (with 300 agents, the outer ranks were). Exact below the minimum, so
    // the result is the same.
    const double upto = (std::isfinite(least) ? least : kFar) + slack_;
    const double c = physics_.clearance(first_ + static_cast<int>(i), upto);
    clearance_bound_[i] = c;
    clearance_from_[i] = states[i].p;
    clearance_time_[i] = time;
    if (c < upto) least = std::min(least, c);
  }
}

void MetricsAccumulator::after_step(double time, const std::vector<UnicycleState>& states,
                                    const std::vector<char>& saturated,
                                    const std::vector<ContactEvent>& contacts) {
  for (const ContactEvent& ev : contacts) {
    ++m_.contacts;
    if (ev.other_kind == ContactEvent::Other::Agent)
      ++m_.contacts_agent_agent;
    else
      ++m_.contacts_agent_obstacle;
  }
  time_ = time;
  const double w = states[0].w;
  w_tv_ += std::abs(w - last_w_);
  last_w_ = w;
  const int side = w > kStraightBand ? 1 : w < -kStraightBand ? -1 : 0;
  if (side != 0) {
    if (w_side_ != 0 && side != w_side_) ++w_sign_changes_;
    w_side_ = side;
  }
  if (!m_.reached_goal) {
    if ((states[0].p - stall_from_).norm() > slack_) {
      stall_from_ = states[0].p;
      stall_since_ = time;
    }
    m_.longest_stall = std::max(m_.longest_stall, time - stall_since_);
  }
  m_.path_length += (states[0].p - last_leader_).norm();
  last_leader_ = states[0].p;
  if (std::any_of(saturated.begin(), saturated.end(), [](char s) { return s != 0; }))
    m_.saturated_time += dt_;
  const bool shrunk = formation_.reshape() > 1e-9;
  if (shrunk) m_.reshaped_time += dt_;
  if (shrunk && !shrunk_) ++m_.reshapes;
  shrunk_ = shrunk;

  double sum_sq = 0;
  formation_.error(states, current_error_, sum_sq);
  if (time > entry_.formation.settle_time && !formation_.pairs().empty()) {
    error_sum_sq_ += sum_sq;
    error_samples_ += formation_.pairs().size();
    m_.formation_error_max = std::max(m_.formation_error_max, current_error_);
  }
  update_clearance(time, states);

  if (!m_.reached_goal &&
      (states[0].p - entry_.leader.goal).norm() <= entry_.leader.goal_tolerance) {
    m_.reached_goal = true;
    m_.time_to_goal = time;
  }
}

Metrics MetricsAccumulator::result() const {
  Metrics out = m_;
  out.min_clearance = min_clearance();
  if (std::isfinite(clearance_after_)) out.min_clearance_after_settle = clearance_after_;
  out.formation_error_rms =
      error_samples_ ? std::sqrt(error_sum_sq_ / static_cast<double>(error_samples_)) : 0.0;
  if (time_ > 0) {
    out.omega_tv_per_s = w_tv_ / time_;
    out.omega_sign_changes_per_s = w_sign_changes_ / time_;
  }
  return out;
}

}  // namespace formsim
