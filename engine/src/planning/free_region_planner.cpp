#include "formsim/planning/free_region_planner.hpp"

#include "formsim/sensing/obstacle_memory.hpp"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace formsim {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
// A shape this close to the free region counts as touching it: sliding along
// an obstacle's edge must not read as a collision.
constexpr double kTouch = 0.5;
// A heading not already held must be clear with the region grown by this
// much on every side (hysteresis).
constexpr double kSwitchMargin = 1.0;
// The last inner region: the bodies plus this.
constexpr double kBodyMargin = 0.1;
// Flank points a drawn footprint is expected to hold at most (two per tested
// pose); a longer one only grows the buffers once.
constexpr std::size_t kFootprintReserve = 256;

// One unsaturated step of eq. (1) in the proportional tail of a turn toward
// psi: the pose moves `len` along its mid-step heading psi - x. There x is
// small, and cos x and sin x by their series (within 3e-15 below 0.1) spare
// the step a call to sincos; psi's own cosine and sine come once per path.
Vec2 tail_step(double psi, double cos_psi, double sin_psi, double x, double len) {
  if (std::abs(x) >= 0.1) return len * heading(psi - x);
  // Multiplied by the reciprocals (exact enough; a division costs several multiplications).
  const double x2 = x * x;
  const double c = 1 - x2 * 0.5 * (1 - x2 * (1.0 / 12) * (1 - x2 * (1.0 / 30) * (1 - x2 * (1.0 / 56))));
  const double s = x * (1 - x2 * (1.0 / 6) * (1 - x2 * (1.0 / 20) * (1 - x2 * (1.0 / 42))));
  return len * Vec2(cos_psi * c + sin_psi * s, sin_psi * c - cos_psi * s);
}
}

FreeRegionPlanner::FreeRegionPlanner(const Scene& scene, const Formation& formation,
                                     bool leader_only, FreeRegionParams params)
    : leader_only_(leader_only),
      params_(params),
      grow_(scene.formation.agent_radius + scene.formation.epsilon),
      epsilon_(scene.formation.epsilon),
      goal_(scene.leader.goal),
      speed_(scene.leader.speed),
      tolerance_(scene.leader.goal_tolerance),
      limits_(steering_limits(scene, formation)) {
  // The inner region keeps a third of epsilon: the hard limit for obstacles the
  // formation is already closer to than epsilon (it may still move away from them).
  const double hard_grow = scene.formation.agent_radius + scene.formation.epsilon / 3;
  const double body_grow = scene.formation.agent_radius + kBodyMargin;
  // leader_only is the paper's Figure 5: only the leader's own disk plus
  // epsilon must stay clear.
  const std::vector<Vec2> slots = leader_only_ ? std::vector<Vec2>{Vec2(0, 0)} : formation.slots();
  const auto shape = leader_only_ || scene.leader.free_region_shape == "circle"
                         ? FreeRegion::Shape::Circle
                         : FreeRegion::Shape::Rectangle;
  auto grown = [&](double grow) { return make_free_region(slots, grow, shape); };
  region_ = grown(grow_);
  hard_region_ = grown(hard_grow);
  body_region_ = grown(body_grow);
  touch_region_ = grown(grow_ + kTouch);
  switch_region_ = grown(grow_ + kSwitchMargin);
  // The farthest any tested region reaches from the leader (the switch region
  // is the largest), plus the margin Box2D's fat AABBs already give.
  std::vector<Vec2> corners;
  switch_region_.outline({Vec2(0, 0), 0}, corners);
  for (const Vec2& q : corners) reach_ = std::max(reach_, q.norm());
  reach_ += 0.5;
  test_ = scene.leader.free_region_test == "paper" ? RegionTest::Paper : RegionTest::Exact;
  // Eq. (7)'s threshold d + 2 eps, with eps measured from the agents' surfaces,
  // and never below the region's own circumradius (so the test stays conservative).
  const double circum = std::max((Vec2(region_.xmax, region_.ymax) - region_.middle()).norm(),
                                 (Vec2(region_.xmin, region_.ymin) - region_.middle()).norm());
  paper_threshold_ = leader_only_ ? grow_ : std::max(scene.formation.spacing + 2 * grow_, circum);
  region_length_ = region_.shape == FreeRegion::Shape::Circle ? 2 * region_.radius
                                                              : region_.xmax - region_.xmin;
  // Room for a long footprint up front: no allocation in the steady state.
  left_.reserve(kFootprintReserve);
  right_.reserve(kFootprintReserve);
  segments_.reserve(kFootprintReserve / 2);
  const int n = static_cast<int>(params_.max_deviation_deg / params_.heading_step_deg);
  hints_.assign(static_cast<std::size_t>(kPhases * (n + 1) * 2), -1);
  const AgentSpec& lead = scene.agents.front();
  chosen_ = steer_heading_ = lead.theta_deg * kDeg;
  command_speed_ = sweep_speed_ = speed_;
}

bool FreeRegionPlanner::nothing_near(const Vec2& c, double length,
                                     const ObstacleMemory& memory) const {
  // Any path of `length` from c keeps the leader within that distance, and the
  // region within `reach_` more: no known shape there, no test to run.
  // Eq. (7) reads the sensed points instead, so it gets no shortcut.
  if (test_ == RegionTest::Paper) return false;
  // A decision asks again and again about the same few discs (every candidate
  // from the leader, every way out from one end): the answers are kept until
  // the known shapes change.
  for (const NearAnswer& a : near_answers_)
    if (a.memory == &memory && a.version == memory.shapes_version() && a.c == c && a.length == length)
      return a.nothing;
  const double r = length + reach_;
  b2AABB box;
  box.lowerBound.Set(static_cast<float>(c.x() - r), static_cast<float>(c.y() - r));
  box.upperBound.Set(static_cast<float>(c.x() + r), static_cast<float>(c.y() + r));
  bool any = false;
  memory.for_each_shape_in(box, [&](const b2Fixture& f) {
    const b2AABB& a = f.GetAABB(0);
    const double dx = std::max({a.lowerBound.x - c.x(), 0.0, c.x() - a.upperBound.x});
    const double dy = std::max({a.lowerBound.y - c.y(), 0.0, c.y() - a.upperBound.y});
    any = any || dx * dx + dy * dy <= r * r;
  });
  near_answers_[near_next_] = {&memory, memory.shapes_version(), c, length, !any};
  near_next_ = (near_next_ + 1) % near_answers_.size();
  return !any;
}

bool FreeRegionPlanner::sweep_ok(const Pose& a, const Pose& b, const ObstacleMemory& memory) const {
  const bool switching = active_ == &switch_region_;
  if (!sweep_clear(*active_, a, b, memory, test_, paper_threshold_,
                   {switching ? &near_switch_ : &near_, false}))
    return false;
  // A shape the switch margin already meets here cannot be blamed on the new
  // heading; it is held to the touch region, so a switch never brings it nearer.
  if (switching && test_ == RegionTest::Exact && !switch_band_.empty() &&
      !sweep_clear(touch_region_, a, b, memory, test_, 0, {&switch_band_, true}))
    return false;
  // Shapes already inside the epsilon band only have to stay clear of the bodies.
  return (hold_hard_.empty() ||
          sweep_clear(hard_region_, a, b, memory, RegionTest::Exact, 0, {&hold_hard_, true})) &&
         (hold_body_.empty() ||
          sweep_clear(body_region_, a, b, memory, RegionTest::Exact, 0, {&hold_body_, true}));
}

double FreeRegionPlanner::clear_length(const UnicycleState& from, double psi, double length,
                                       const ObstacleMemory& memory,
                                       std::vector<Vec2>* footprint) const {
  if (!footprint) return sweep_path(from, psi, length, memory, nullptr, nullptr, nullptr, true);
  left_.clear();
  right_.clear();
  const double len = sweep_path(from, psi, length, memory, &left_, &right_, nullptr, true);
  footprint->assign(left_.begin(), left_.end());
  footprint->insert(footprint->end(), right_.rbegin(), right_.rend());
  return len;
}

double FreeRegionPlanner::sweep_path(const UnicycleState& from, double psi, double length,
                                     const ObstacleMemory& memory, std::vector<Vec2>* left,
                                     std::vector<Vec2>* right, Pose* end_pose, bool measure,
                                     int* hint) const {
  const bool open = !left && nothing_near(from.p, length, memory);
  const double v = std::clamp(sweep_speed_, 0.0, limits_.max_speed);
  const TurnRates rates = rates_at(v);
  Pose pose{from.p, from.theta};
  UnicycleState s = from;
  double travelled = 0, since_test = 0;
  const double dt = 0.2;
  const double ds_max = params_.segment;
  bool turning = true, complete = false;
  segments_.clear();
  auto continues = [&](double theta) { return std::abs(wrap_angle(psi - theta)) > 1e-3; };
  const double cos_psi = std::cos(psi), sin_psi = std::sin(psi);
  // Appends the path's next tested segments; false once the path is complete.
  // The turn is integrated with the leader's own steering law: the formation
  // rotates about the leader, so the region's placements carry its swing.
  // While the turn rate stays saturated the steps make one arc of eq. (1):
  // only the headings and distances are stepped (as the steering law sees
  // them), and the pose is placed once, in closed form, when a test is due
  // or the rate changes.
  auto extend = [&]() -> bool {
    if (complete) return false;
    while (turning && travelled < length && continues(s.theta)) {
      const Command u = steer_towards(s, psi, v, rates, limits_.heading_gain);
      const double ds = u.v * dt;
      double theta = pose.theta + u.w * dt;
      int steps = 1;
      travelled += ds;
      since_test += ds;
      // Only a saturated rate can hold for the next step: a proportional one
      // changes with the heading error at every step.
      const bool saturated = u.w == rates.left || u.w == -rates.right;
      while (saturated && u.v > 0 && since_test < ds_max && travelled < length && continues(theta)) {
        s.theta = theta;
        if (steer_towards(s, psi, v, rates, limits_.heading_gain).w != u.w) break;
        theta += u.w * dt;
        travelled += ds;
        since_test += ds;
        ++steps;
      }
      if (saturated) {
        pose.p = integrate_unicycle(pose, u, steps * dt).p;
      } else {
        // integrate_unicycle's chord, its mid-step heading written from psi.
        const double half = 0.5 * u.w * dt;
        pose.p += tail_step(psi, cos_psi, sin_psi, wrap_angle(psi - pose.theta) - half, u.v * dt * sinc(half));
      }
      pose.theta = theta;
      s.p = pose.p;
      s.theta = pose.theta;
      if (u.v <= 0) turning = false;
      if (since_test >= ds_max || travelled >= length) {
        segments_.push_back({pose, pose, std::max(0.0, travelled - since_test), 0, true, false});
        since_test = 0;
        return true;
      }
    }
    turning = false;
    complete = true;
    if (travelled >= length) return false;
    // Straight on: one sweep covers the rest exactly (a pure translation).
    const double rest = length - travelled;
    const Pose end{pose.p + rest * heading(pose.theta), pose.theta};
    if (test_ == RegionTest::Paper) {
      // Eq. (7) looks at the region's centre: sample it along the way.
      const int n = std::max(1, static_cast<int>(std::ceil(rest / ds_max)));
      for (int i = 1; i <= n; ++i) {
        const Pose p = i == n ? end : Pose{pose.p + (rest * i / n) * heading(pose.theta), pose.theta};
        segments_.push_back({p, pose, travelled + rest * (i - 1) / n, 0, i == n, false});
      }
    } else {
      segments_.push_back({end, pose, travelled, rest, true, true});
    }
    return true;
  };

  auto record = [&](const Pose& p) {
    if (left) region_.append_flanks(p, *left, *right);
  };
  const Pose start{from.p, from.theta};
  auto clear = [&](std::size_t i) {
    return open || sweep_ok(i == 0 ? start : segments_[i - 1].end, segments_[i].end, memory);
  };
  // A blocked segment's length, or for the straight run when measuring, how
  // far it is clear, by halving.
  auto blocked_at = [&](std::size_t i) {
    const Segment& g = segments_[i];
    if (!g.straight || !measure) return g.clear_before;
    const Pose& a = i == 0 ? start : segments_[i - 1].end;
    double lo = 0, hi = g.rest;
    for (int it = 0; it < 6; ++it) {
      const double mid = 0.5 * (lo + hi);
      const Pose p{g.base.p + mid * heading(g.base.theta), g.base.theta};
      (open || sweep_ok(a, p, memory) ? lo : hi) = mid;
    }
    return g.clear_before + lo;
  };

  // Witness first: a yes-or-no verdict holds whichever segment blocks, so the
  // segment that blocked this candidate last time is tested before the rest.
  std::size_t tested = segments_.max_size();
  if (hint && *hint >= 0 && !open && !measure) {
    const auto h = static_cast<std::size_t>(*hint);
    while (segments_.size() <= h && extend()) {
    }
    if (h < segments_.size()) {
      if (!clear(h)) return segments_[h].clear_before;
      tested = h;
    }
  }
  record(start);
  for (std::size_t i = 0;; ++i) {
    if (i >= segments_.size() && !extend()) break;
    if (i != tested && !clear(i)) {
      if (hint) *hint = static_cast<int>(i);
      return blocked_at(i);
    }
    if (segments_[i].record) record(segments_[i].end);
  }
  if (hint) *hint = -1;
  if (end_pose) *end_pose = segments_.empty() ? start : segments_.back().end;
  return length;
}

bool FreeRegionPlanner::has_exit(const Pose& end, double exit_len,
                                 const ObstacleMemory& memory) const {
  // Not a trap: from the end of the look-ahead, some heading within 90 degrees
  // stays clear for `exit_len` (the dead-end pocket).
  if (nothing_near(end.p, exit_len, memory)) return true;
  UnicycleState s;
  s.p = end.p;
  s.theta = end.theta;
  for (double dev : {0.0, 15.0, -15.0, 30.0, -30.0, 45.0, -45.0, 60.0, -60.0, 75.0, -75.0, 90.0, -90.0})
    if (sweep_path(s, end.theta + dev * kDeg, exit_len, memory, nullptr, nullptr, nullptr, false) >=
        exit_len)
      return true;
  return false;
}

bool FreeRegionPlanner::goal_reachable(const UnicycleState& from, double v) const {
  // Steering at the goal with turn radius R, the leader passes within the goal
  // tolerance unless the goal lies inside its turning circle.
  const Vec2 to_goal = goal_ - from.p;
  const double side = wrap_angle(std::atan2(to_goal.y(), to_goal.x()) - from.theta) >= 0 ? 1.0 : -1.0;
  const double w = limits_.turn_rate_limit(v, side);
  if (w <= 0) return false;
  const double r = v / w;
  const Vec2 centre = from.p + side * r * Vec2(-std::sin(from.theta), std::cos(from.theta));
  return (goal_ - centre).norm() >= r - 0.5 * tolerance_;
}

bool FreeRegionPlanner::rotation_clear(const Pose& from, double psi,
                                       const ObstacleMemory& memory) const {
  // Turning in place swings the region about the leader: test it in steps of
  // at most 5 degrees, short enough that the hull of two placements covers the arc.
  if (nothing_near(from.p, 0, memory)) return true;
  const double turn = wrap_angle(psi - from.theta);
  const int n = std::max(1, static_cast<int>(std::ceil(std::abs(turn) / (5 * kDeg))));
  Pose last = from;
  for (int i = 1; i <= n; ++i) {
    const Pose next{from.p, from.theta + turn * i / n};
    if (!sweep_ok(last, next, memory)) return false;
    last = next;
  }
  return true;
}

int* FreeRegionPlanner::hint_for(int phase, int k, double sgn) const {
  const int n = static_cast<int>(hints_.size()) / (2 * kPhases) - 1;
  const int i = (phase * (n + 1) + std::clamp(k, 0, n)) * 2 + (sgn > 0 ? 1 : 0);
  return &hints_[static_cast<std::size_t>(i)];
}

double FreeRegionPlanner::verdict(const UnicycleState& from, double psi, double look,
                                  double full_look, const ObstacleMemory& memory, bool measure,
                                  int* hint) const {
  Pose end;
  const double len = sweep_path(from, psi, look, memory, nullptr, nullptr, &end, measure, hint);
  if (len < look) return len;
  // A path that ends at the goal, or whose look-ahead reaches it, needs no way out.
  if ((end.p - goal_).norm() <= std::max(tolerance_, params_.segment)) return look;
  // The way out must reach as far as a full look-ahead would have, plus a turn.
  const double exit_len = std::max(full_look - look, 0.0) + limits_.min_turn_radius + region_length_;
  return has_exit(end, exit_len, memory) ? look : 0.99 * look;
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

void FreeRegionPlanner::decide(const PlannerInput& in, PlannerView& view) {
  const Vec2 to_goal = goal_ - in.leader.p;
  const double dist = to_goal.norm();
  const double goal_dir = std::atan2(to_goal.y(), to_goal.x());
  const double full = speed_ * params_.horizon + region_length_;
  const double look = std::max(std::min(full, dist), params_.segment);
  const ObstacleMemory& memory = *in.memory;
  view.goal_heading = goal_dir;
  const bool was_rotating = rotating_;  // plan() clears it once the turn is done
  rotating_ = false;
  // Shapes the region grazes or meets already get the inner test (see sweep_ok).
  // Each such shape is held to the largest inner region it does not meet yet
  // (bodies plus eps/3, then bodies plus a hair); one the bodies nearly touch
  // already is not held at all, so the formation can always move away.
  const Pose here{in.leader.p, in.leader.theta};
  overlapping_shapes(touch_region_, here, memory, near_);
  overlapping_shapes(switch_region_, here, memory, near_switch_);
  switch_band_.clear();
  for (const b2Fixture* f : near_switch_)
    if (std::find(near_.begin(), near_.end(), f) == near_.end()) switch_band_.push_back(f);
  hold_hard_.clear();
  hold_body_.clear();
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
  }

  // A new heading must be clear a little further than the one being held, so
  // that the choice does not flicker at the edge of an obstacle.
  auto clear = [&](double psi, double length, bool held, int* hint = nullptr) {
    active_ = held ? &region_ : &switch_region_;
    const bool ok = verdict(in.leader, psi, length, look, memory, false, hint) >= length;
    active_ = &region_;
    return ok;
  };

  // Step 1: detect. Is the goal direction's swept region clear?
  const bool goal_clear = clear(goal_dir, look, !avoiding_, hint_for(0, 0, 1));
  if (!goal_clear) {
    goal_clear_since_ = -1;
  } else if (goal_clear_since_ < 0) {
    goal_clear_since_ = in.time;
  }

  if (was_rotating && memory.motion().tracks().empty() &&
      std::abs(wrap_angle(chosen_ - in.leader.theta)) <= params_.commit_turn_deg * kDeg &&
      rotation_clear(here, chosen_, memory)) {
    // The last part of a turn in place is finished before anything else is
    // chosen (hysteresis): re-deciding at every scan flickers between turning
    // and driving a little. A long turn stays open to a better heading, and
    // so does every turn while something moves: what was blocked may clear.
    rotating_ = true;
    command_speed_ = 0;
  } else if (goal_clear && (!avoiding_ || in.time - goal_clear_since_ >= params_.hold_time)) {
    // Step 4 (or plain Step 1 when nothing was ever in the way).
    step_ = avoiding_ || std::abs(wrap_angle(goal_dir - in.leader.theta)) > 5 * kDeg
                ? TableStep::GoToDestination
                : TableStep::Detect;
    avoiding_ = false;
    chosen_ = goal_dir;
    command_speed_ = speed_;
    if (!goal_reachable(in.leader, speed_)) {
      // The goal lies inside the turning circle: at full speed the leader would
      // orbit it. Slow down to turn tighter, or else turn in place to face it.
      const double slow = params_.slow_factor * speed_;
      sweep_speed_ = slow;
      UnicycleState turned = in.leader;
      turned.theta = goal_dir;
      if (goal_reachable(in.leader, slow) && clear(goal_dir, look, true)) {
        command_speed_ = slow;
      } else if (verdict(turned, goal_dir, look, look, memory, false) >= look &&
                 rotation_clear(here, goal_dir, memory)) {
        rotating_ = true;
        command_speed_ = 0;
      }
      sweep_speed_ = speed_;
    }
  } else if (avoiding_ && goal_clear && clear(chosen_, look, true)) {
    // Hysteresis: the goal direction is clear, but not yet for long; hold the course.
    step_ = TableStep::Avoid;
  } else {
    // Step 2: look for a free region, smallest deviation from the goal direction
    // first, on the side already taken when both are free. If none is clear over
    // the whole look-ahead, widen the search to shorter look-aheads at lower speed.
    const double side = wrap_angle(chosen_ - goal_dir) >= 0 ? 1.0 : -1.0;
    const int n = static_cast<int>(params_.max_deviation_deg / params_.heading_step_deg);
    double best_len = -1, best_psi = chosen_;
    bool found = false;
    double found_look = look;
    // Candidates by growing deviation k steps from the goal direction, the side
    // already taken first; f(psi, k, sgn) returns true to stop.
    auto each_heading = [&](auto&& f) {
      for (int k = 0; k <= n; ++k)
        for (double sgn : {side, -side})
          if (!(k == 0 && sgn != side) &&
              f(wrap_angle(goal_dir + sgn * k * params_.heading_step_deg * kDeg), k, sgn))
            return;
    };
    int phase = 0;
    for (double scale : {1.0, 0.6, 0.35}) {
      const double l = std::max(look * scale, 0.5 * region_length_ + params_.segment);
      // The shorter look-aheads are driven slower, and turn tighter (steering.cpp).
      sweep_speed_ = scale == 1.0 ? speed_ : params_.slow_factor * speed_;
      each_heading([&](double psi, int k, double sgn) {
        const bool held = avoiding_ && std::abs(wrap_angle(psi - chosen_)) < 1e-9;
        if (!clear(psi, l, held, hint_for(phase, k, sgn))) return false;
        best_psi = psi;
        found = true;
        found_look = l;
        return true;
      });
      if (found) break;
      ++phase;
    }
    // Still nothing: turn in place toward the clear heading nearest the goal
    // direction, when the region can swing round there (the last resort before
    // following the boundary; it gets the formation out of corners and pockets).
    if (!found) {
      sweep_speed_ = params_.slow_factor * speed_;
      const double l = std::max(look * 0.6, 0.5 * region_length_ + params_.segment);
      each_heading([&](double psi, int k, double sgn) {
        if (k == 0 || std::abs(wrap_angle(psi - in.leader.theta)) < 10 * kDeg) return false;
        UnicycleState turned = in.leader;
        turned.theta = psi;
        if (verdict(turned, psi, l, look, memory, false, hint_for(3, k, sgn)) < l ||
            !rotation_clear(here, psi, memory))
          return false;
        rotating_ = true;
        best_psi = psi;
        return true;
      });
    }
    // Or else follow the boundary: the heading that stays clear the longest.
    if (!found && !rotating_)
      each_heading([&](double psi, int, double) {
        const double len = verdict(in.leader, psi, look, look, memory, true);
        if (len > best_len) {
          best_len = len;
          best_psi = psi;
        }
        return false;
      });
    sweep_speed_ = speed_;
    avoiding_ = true;
    chosen_ = best_psi;
    if (rotating_) {
      step_ = TableStep::LookForFreeRegion;
      command_speed_ = 0;
    } else if (found) {
      step_ = TableStep::Avoid;
      command_speed_ = found_look >= look ? speed_ : params_.slow_factor * speed_;
    } else {
      // No free region: follow the longest clear heading slowly, or stop and keep looking.
      step_ = TableStep::LookForFreeRegion;
      command_speed_ = best_len > 0.5 * region_length_ ? params_.slow_factor * speed_ : 0.0;
    }
  }
  sweep_speed_ = command_speed_ > 0 ? command_speed_ : params_.slow_factor * speed_;
  // Step 3: avoid, steering by the potential field around the chosen heading.
  steer_heading_ = desired_with_repulsion(in, chosen_);

  view.chosen_heading = chosen_;
  if (in.overlays)
    clear_length(in.leader, chosen_, look, memory, &view.swept_region);
  sweep_speed_ = speed_;
}

Command FreeRegionPlanner::plan(const PlannerInput& in, PlannerView& view) {
  if (in.scanned && in.memory) decide(in, view);
  view.step = step_;
  if (in.overlays) region_.outline({in.leader.p, in.leader.theta}, view.free_region);
  if ((goal_ - in.leader.p).norm() <= tolerance_) return {0, 0};
  if (rotating_) {
    const double err = wrap_angle(chosen_ - in.leader.theta);
    if (std::abs(err) > 2 * kDeg) {
      const double w = limits_.in_place_turn_rate();
      return {0, std::clamp(limits_.heading_gain * err, -w, w)};
    }
    rotating_ = false;  // facing the free heading: drive on it slowly
    command_speed_ = params_.slow_factor * speed_;
    steer_heading_ = chosen_;
  }
  const double v = std::clamp(command_speed_, 0.0, limits_.max_speed);
  return steer_towards(in.leader, steer_heading_, v, rates_at(v), limits_.heading_gain);
}

TurnRates FreeRegionPlanner::rates_at(double v) const {
  for (const RatesAt& r : rates_cache_)
    if (r.v == v) return r.rates;
  RatesAt& slot = rates_cache_[rates_next_];
  rates_next_ = (rates_next_ + 1) % rates_cache_.size();
  slot = {v, turn_rates(limits_, v)};
  return slot.rates;
}

}  // namespace formsim
