// FreeRegionPlanner: its construction, the decision at each sensor update
// (decide(), which runs Table 1's steps of table1_steps.cpp), the holds on
// shapes already near, and the steering between decisions. The swept paths
// the steps test are in swept_paths.cpp.
#include "formsim/planning/free_region_planner.hpp"

#include "free_region_margins.hpp"

#include "formsim/sensing/obstacle_memory.hpp"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <tuple>
#include <utility>

namespace formsim {

namespace {
using namespace margins;
constexpr double kDeg = std::numbers::pi / 180.0;
// Flank points a drawn footprint is expected to hold at most (two per tested
// pose); a longer one only grows the buffers once.
constexpr std::size_t kFootprintReserve = 256;
}  // namespace

FreeRegionPlanner::FreeRegionPlanner(const Scene& scene, const FormationEntry& f,
                                     const Formation& formation, bool leader_only,
                                     FreeRegionParams params)
    : leader_only_(leader_only),
      formation_(formation),
      params_(params),
      grow_(f.formation.agent_radius + f.formation.epsilon),
      epsilon_(f.formation.epsilon),
      goal_(f.leader.goal),
      speed_(f.leader.speed),
      tolerance_(f.leader.goal_tolerance),
      limits_(steering_limits(f.formation, formation)) {
  // The inner region keeps a third of epsilon: the hard limit for obstacles the
  // formation is already closer to than epsilon (it may still move away from them).
  hard_grow_ = f.formation.agent_radius + f.formation.epsilon / 3;
  body_grow_ = f.formation.agent_radius + kBodyMargin;
  turn_accel_ = leader_turn_accel_deg(f.formation, false) * std::numbers::pi / 180;
  nearer_heading_ = f.leader.nearer_heading_deg * std::numbers::pi / 180;
  accel_ = leader_accel(f.formation, false);
  // leader_only is the paper's Figure 5: only the leader's own disk plus
  // epsilon must stay clear.
  slots_ = leader_only_ ? std::vector<Vec2>{Vec2(0, 0)} : formation.slots();
  shape_ = leader_only_ || f.leader.free_region_shape == RegionShape::Circle
               ? RegionShape::Circle
               : RegionShape::Rectangle;
  build_regions(0.0);
  predict_ = f.leader.predict_followers;
  predict_movers_ = f.leader.predict_movers;
  speed_for_movers_ = f.leader.speed_for_movers;
  for (int i = 1; i < formation.size(); ++i) {
    const FollowerLaw& law = formation.law(i);
    chained_ = chained_ || (law.leader_i != 0 && law.leader_j != 0);
  }
  test_ = f.leader.free_region_test;
  eq7_.hard = &hard_region_;
  eq7_.body = &body_region_;
  if (slot_disks_.size() > 1) eq7_.disks = &slot_disks_;
  // Room for a long footprint up front: no allocation in the steady state.
  left_.reserve(kFootprintReserve);
  right_.reserve(kFootprintReserve);
  segments_.reserve(kFootprintReserve / 2);
  const int n = static_cast<int>(params_.max_deviation_deg / params_.heading_step_deg);
  hints_.assign(static_cast<std::size_t>(kPhases * (n + 1) * 2), Witness{});
  if (!leader_only_ && f.leader.route == RouteKind::Grid) {
    // The half-widths across the leader's path that the route keeps clear:
    // the free region's (eq. (7)'s circle under the paper test), and the bodies'.
    auto lateral = [](const FreeRegion& r) {
      std::vector<Vec2> pts;
      r.outline({Vec2(0, 0), 0}, pts);
      double w = 0;
      for (const Vec2& q : pts) w = std::max(w, std::abs(q.y()));
      return w;
    };
    // For slots `pts`: (soft, hard).
    auto widths = [&](const std::vector<Vec2>& pts) {
      const FreeRegion r = make_free_region(pts, grow_, shape_);
      double soft = lateral(r), hard = lateral(make_free_region(pts, body_grow_, shape_));
      if (test_ == RegionTest::Paper) {
        // Eq. (7) passes nothing nearer its circles' centres than their
        // radius (but what it already holds): that is its formation's width.
        const Eq7Circles c = eq7_circles(r, params_.segment);
        const double side = c.first.y() + (c.across - 1) * c.cell.y();
        soft = std::max({soft, std::abs(c.first.y()) + c.radius, std::abs(side) + c.radius});
        hard = soft;
      }
      return std::pair<double, double>{soft, hard};
    };
    const auto [soft, hard] = widths(slots_);
    RouteParams rp;
    rp.stall_time = f.leader.stall_time;
    rp.sensor_range = f.leader.sensor.range;
    if (f.formation.reshape != ReshapeKind::None) {
      reshaped_ = reshaped_slots(f.formation, slots_);
      std::tie(rp.min_soft, rp.min_hard) = widths(reshaped_);
      rp.reshape_gain = f.formation.reshape_gain;
      // The slots' widest lateral reach, whole and reshaped: in between, the
      // free region's half-width is their blend plus r + eps.
      for (const Vec2& q : slots_) lateral_whole_ = std::max(lateral_whole_, std::abs(q.y()));
      for (const Vec2& q : reshaped_)
        lateral_reshaped_ = std::max(lateral_reshaped_, std::abs(q.y()));
    }
    route_.emplace(scene, f, soft, hard, speed_ * params_.horizon + region_length_, rp);
  }
  const AgentSpec& lead = f.agents.front();
  chosen_ = steer_heading_ = lead.theta_deg * kDeg;
  command_speed_ = speed_;
  in_place_rate_ = limits_.in_place_turn_rate(true);
}

bool FreeRegionPlanner::goal_reachable(const UnicycleState& from, double v) const {
  // Steering at the goal with turn radius R, the leader passes within the goal
  // tolerance unless the goal lies inside its turning circle.
  const Vec2 to_goal = goal_ - from.p;
  const double side =
      wrap_angle(std::atan2(to_goal.y(), to_goal.x()) - from.theta) >= 0 ? 1.0 : -1.0;
  const double w = limits_.turn_rate_limit(v, side);
  if (w <= 0) return false;
  const double r = v / w;
  const Vec2 centre = from.p + side * r * Vec2(-std::sin(from.theta), std::cos(from.theta));
  return (goal_ - centre).norm() >= r - 0.5 * tolerance_;
}

FreeRegionPlanner::Witness* FreeRegionPlanner::hint_for(int phase, int k, double sgn) const {
  const int n = static_cast<int>(hints_.size()) / (2 * kPhases) - 1;
  const int i = (phase * (n + 1) + std::clamp(k, 0, n)) * 2 + (sgn > 0 ? 1 : 0);
  return &hints_[static_cast<std::size_t>(i)];
}

double FreeRegionPlanner::desired_with_repulsion(const PlannerInput& in, double psi) const {
  // Potential field: attraction along the chosen free heading, repulsion from
  // known obstacles measured to the free region rather than to the leader.
  const double rho0 = std::max(epsilon_, 1.0);
  Vec2 away;
  const double rho =
      region_distance(region_, {in.leader.p, in.leader.theta}, *in.memory, rho0, away);
  if (rho >= rho0) return psi;
  const double push = params_.repulsion_gain * (1.0 / std::max(rho, 0.5) - 1.0 / rho0);
  const Vec2 f = heading(psi) + push * away;
  return std::atan2(f.y(), f.x());
}

void FreeRegionPlanner::hold_shapes(const Pose& here, const ObstacleMemory& memory,
                                    const FreeRegion& touching) {
  // Shapes the region grazes or meets already get the inner test (see sweep_ok).
  // Each such shape is held to the largest inner region it does not meet yet
  // (bodies plus eps/3, then bodies plus a hair, then the agents' own disks
  // plus a hair: the box about the bodies holds space between them that no
  // agent fills); one an agent's disk nearly touches already is not held at
  // all, so the formation can always move away.
  overlapping_shapes(touching, here, memory, near_);
  overlapping_shapes(switch_region_, here, memory, near_switch_);
  switch_band_.clear();
  for (const b2Fixture* f : near_switch_)
    if (std::find(near_.begin(), near_.end(), f) == near_.end()) switch_band_.push_back(f);
  hold_hard_.clear();
  hold_body_.clear();
  hold_disks_.clear();
  scratch_body_.clear();
  if (!near_.empty()) {
    overlapping_shapes(hard_region_, here, memory, scratch_hard_);
    overlapping_shapes(body_region_, here, memory, scratch_body_);
    auto listed = [](const std::vector<const b2Fixture*>& v, const b2Fixture* f) {
      return std::find(v.begin(), v.end(), f) != v.end();
    };
    for (const b2Fixture* f : near_) {
      if (!listed(scratch_hard_, f))
        hold_hard_.push_back(f);
      else if (!listed(scratch_body_, f))
        hold_body_.push_back(f);
    }
    if (hold_hard_.size() + hold_body_.size() < near_.size() && slot_disks_.size() > 1) {
      scratch_disks_.clear();
      for (const FreeRegion& disk : slot_disks_) {
        overlapping_shapes(disk, here, memory, scratch_hard_);
        scratch_disks_.insert(scratch_disks_.end(), scratch_hard_.begin(), scratch_hard_.end());
      }
      for (const b2Fixture* f : scratch_body_)
        if (listed(near_, f) && !listed(scratch_disks_, f)) hold_disks_.push_back(f);
    }
  }
}

void FreeRegionPlanner::decide(const PlannerInput& in, PlannerView& view) {
  deciding_ = true;
  ++decision_;
  segment_count_ = segment_next_ = 0;
  agents_ = in.agents;
  now_ = in.time;
  in_place_rate_ = limits_.in_place_turn_rate(!in.memory->motion().tracks().empty());
  update_told_moving(*in.memory);
  const Vec2 to_goal = goal_ - in.leader.p;
  const double full = speed_ * params_.horizon + region_length_;
  // With a route, the goal direction is its next waypoint's.
  const Vec2 target =
      route_ ? route_->target(in.leader.p, in.leader.theta, in.time, in.memory->grid()) : goal_;
  const Vec2 to_target = target - in.leader.p;
  const Situation at{in,
                     *in.memory,
                     {in.leader.p, in.leader.theta},
                     std::atan2(to_target.y(), to_target.x()),
                     std::max(std::min(full, to_goal.norm()), params_.segment)};
  view.goal_heading = at.goal_dir;
  if (route_) {
    view.route = route_->path();
    view.unreachable = route_->unreachable();
    if (!reshaped_.empty()) choose_reshape(at);
  }
  const bool was_rotating = rotating_;  // plan() clears it once the turn is done
  verified_ = {};
  rotation_held_ = was_rotating;
  crossing_held_ = crossing_;
  crossing_ = false;
  rotating_ = false;
  // Recovery ends once the formation has got going again.
  if (recovering_ && !backing_out_ && (in.leader.p - recover_from_).norm() > 0.5 * region_length_)
    recovering_ = recovering_deep_ = false;
  // Eq. (7) holds the points already within its threshold here instead.
  eq7_.here = at.here;
  eq7_.hold = recovering_deep_ ? paper_threshold_ + deep_reach_
              : recovering_    ? paper_threshold_ + kRecoverReach
                               : 0;
  if (test_ == RegionTest::Exact)
    hold_shapes(at.here, at.memory,
                recovering_deep_ ? deep_region_
                : recovering_    ? recover_region_
                                 : touch_region_);

  // Backing (out, or onto the goal) holds the decision: plan() drives it.
  auto end_early = [&](TableStep step) {
    step_ = step;
    command_speed_ = 0;
    view.chosen_heading = chosen_;
    deciding_ = false;
  };
  if (backing_out_) {
    // Until back_out_len_ is behind, or what lies behind is no longer clear.
    const double left = back_out_len_ - (in.leader.p - back_out_from_).norm();
    const Vec2 back = -heading(in.leader.theta);
    // Backing, a follower's heading under eqs. (2)-(3) is unstable (the
    // point it steers is then behind its axle): the back-out ends once one
    // is off its slot by half the epsilon band more than as it began.
    backing_out_ =
        left > 0.05 && off_slot_by() <= back_out_off_slot_ + 0.5 * epsilon_ &&
        sweep_ok(region_, at.here, {in.leader.p + left * back, in.leader.theta}, at.memory);
    if (backing_out_) return end_early(TableStep::LookForFreeRegion);
    recover_from_ = in.leader.p;  // the recovery goes on from here: backing out is no progress
  }
  if (command_speed_ > 0) reverse_cut_ = false;
  reversing_ = reverses_onto_goal(at);
  if (reversing_) return end_early(TableStep::GoToDestination);
  const bool goal_clear = detect(at);
  if (finishing_turn(at, was_rotating)) {
    rotating_ = true;
    command_speed_ = 0;
  } else if (goal_clear && (!avoiding_ || in.time - goal_clear_since_ >= params_.hold_time)) {
    go_to_destination(at);
  } else if (avoiding_ && goal_clear && heading_clear(at, chosen_, at.look, true, speed_)) {
    // Hysteresis: the goal direction is clear, but not yet for long; hold the
    // course, which is clear at cruising speed (a stop is not held).
    step_ = TableStep::Avoid;
    if (command_speed_ == 0) command_speed_ = speed_;
    verified_ = {at.look, speed_};
  } else {
    look_for_free_region(at);
  }
  avoid(at, view);
  watch_for_standstill(at);
  timed_speed_ = -1;
  if (crossing_) {
    // A timed crossing's speed is timed already, on its own heading.
    escaping_ = escape_back_ = false;
  } else if (speed_for_movers_) {
    time_for_movers(at);
  }
  deciding_ = false;
}

Command FreeRegionPlanner::plan(const PlannerInput& in, PlannerView& view) {
  if (in.scanned && in.memory) decide(in, view);
  if (!reshaped_.empty()) ramp_reshape(in.dt);
  view.step = step_;
  if (in.overlays) region_.outline({in.leader.p, in.leader.theta}, view.free_region);
  if ((goal_ - in.leader.p).norm() <= tolerance_) return {0, 0};
  if (backing_out_ || escape_back_) return {-params_.slow_factor * speed_, 0};
  if (reversing_) {
    const double v = -params_.slow_factor * speed_;
    return {v, v * reverse_curvature_};
  }
  if (rotating_) {
    const double err = wrap_angle(chosen_ - in.leader.theta);
    if (std::abs(err) > 2 * kDeg) {
      const double w = in_place_rate_;
      return {0, std::clamp(limits_.heading_gain * err, -w, w)};
    }
    rotating_ = false;  // facing the free heading: drive on it slowly
    command_speed_ = params_.slow_factor * speed_;
    steer_heading_ = chosen_;
  }
  const double v =
      std::clamp(timed_speed_ >= 0 ? timed_speed_ : command_speed_, 0.0, limits_.max_speed);
  return steer_towards(in.leader, steer_heading_, v, rates_at(v), limits_.heading_gain);
}

}  // namespace formsim