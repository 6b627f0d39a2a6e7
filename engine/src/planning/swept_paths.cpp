// FreeRegionPlanner's swept paths: the leader's path toward a heading
// integrated with its steering law (eq. 1), cut into segments whose swept
// free regions are tested against the known shapes, the way out at a path's
// end, and the turn in place. The decisions that ask for them (Table 1) are
// in free_region_planner.cpp.
#include "formsim/planning/free_region_planner.hpp"

#include "formsim/control/sincos.hpp"
#include "formsim/sensing/obstacle_memory.hpp"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace formsim {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

// A path's heading psi, with its cosine and sine once one step needs them.
struct PsiTrig {
  double psi;
  bool made = false;
  double cos_psi = 0, sin_psi = 0;
};

// One unsaturated step of eq. (1) in the proportional tail of a turn toward
// psi: the pose moves `len` along its mid-step heading psi - x. There x is
// small, and cos x and sin x by their series (within 3e-15 below 0.1) spare
// the step a call to sincos; psi's own cosine and sine come once per path.
Vec2 tail_step(PsiTrig& t, double x, double len) {
  if (std::abs(x) >= 0.1) return len * heading(t.psi - x);
  if (!t.made) {
    sincos_of(t.psi, t.sin_psi, t.cos_psi);
    t.made = true;
  }
  const double cos_psi = t.cos_psi, sin_psi = t.sin_psi;
  // Multiplied by the reciprocals: a division costs several multiplications.
  const double x2 = x * x;
  const double c =
      1 - x2 * 0.5 * (1 - x2 * (1.0 / 12) * (1 - x2 * (1.0 / 30) * (1 - x2 * (1.0 / 56))));
  const double s = x * (1 - x2 * (1.0 / 6) * (1 - x2 * (1.0 / 20) * (1 - x2 * (1.0 / 42))));
  return len * Vec2(cos_psi * c + sin_psi * s, sin_psi * c - cos_psi * s);
}
}  // namespace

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
    if (a.memory == &memory && a.version == memory.shapes_version() && a.c == c &&
        a.length == length)
      return a.nothing;
  const bool any = memory.any_shape_within(c, length + reach_);
  near_answers_[near_next_] = {&memory, memory.shapes_version(), c, length, !any};
  near_next_ = (near_next_ + 1) % near_answers_.size();
  return !any;
}

bool FreeRegionPlanner::sweep_ok(const FreeRegion& outer, const Pose& a, const Pose& b,
                                 const ObstacleMemory& memory, int* shape) const {
  const bool switching = &outer == &switch_region_;
  if (test_ == RegionTest::Paper) {
    // Eq. (7) on the points alone; a heading not yet held needs a wider berth.
    Eq7Test t = eq7_;
    if (switching) t.threshold = paper_switch_threshold_;
    return points_clear(region_, a, b, memory, t);
  }
  if (!sweep_clear(outer, a, b, memory, {switching ? &near_switch_ : &near_, false, crossed()},
                   shape))
    return false;
  // A shape the switch margin already meets here cannot be blamed on the new
  // heading; it is held to the touch region, so a switch never brings it nearer.
  if (switching && !switch_band_.empty() &&
      !sweep_clear(touch_region_, a, b, memory, {&switch_band_, true, crossed()}))
    return false;
  // Shapes already inside the epsilon band only have to stay clear of the bodies.
  if (!(hold_hard_.empty() ||
        sweep_clear(hard_region_, a, b, memory, {&hold_hard_, true, crossed()})) ||
      !(hold_body_.empty() ||
        sweep_clear(body_region_, a, b, memory, {&hold_body_, true, crossed()})))
    return false;
  // Shapes between the bodies only have to stay clear of each agent's disk.
  if (!hold_disks_.empty())
    for (const FreeRegion& disk : slot_disks_)
      if (!sweep_clear(disk, a, b, memory, {&hold_disks_, true, crossed()})) return false;
  return true;
}

bool FreeRegionPlanner::segment_ok(const FreeRegion& outer, const Pose& a, const Pose& b,
                                   const ObstacleMemory& memory, int* shape) const {
  // Between decisions, or while a crossing's test leaves tracks out, the
  // holds are not this decision's: no answer is kept.
  if (!deciding_ || map_only_) return sweep_ok(outer, a, b, memory, shape);
  auto same = [](const Pose& x, const Pose& y) { return x.p == y.p && x.theta == y.theta; };
  for (std::size_t i = 0; i < segment_count_; ++i) {
    const SegmentAnswer& s = segment_answers_[i];
    if (s.region == &outer && same(s.a, a) && same(s.b, b)) return s.ok;
  }
  const bool ok = sweep_ok(outer, a, b, memory, shape);
  segment_answers_[segment_next_] = {&outer, a, b, ok};
  segment_next_ = (segment_next_ + 1) % kSegmentAnswers;
  segment_count_ = std::min(segment_count_ + 1, kSegmentAnswers);
  return ok;
}

double FreeRegionPlanner::clear_length(const UnicycleState& from, double psi, double length,
                                       const ObstacleMemory& memory,
                                       std::vector<Vec2>* footprint) const {
  return clear_length({&region_, speed_}, from, psi, length, memory, footprint);
}

double FreeRegionPlanner::clear_length(const SweepSpec& spec, const UnicycleState& from, double psi,
                                       double length, const ObstacleMemory& memory,
                                       std::vector<Vec2>* footprint) const {
  if (!footprint)
    return sweep_path(spec, from, psi, length, memory, nullptr, nullptr, nullptr, true);
  left_.clear();
  right_.clear();
  const double len = sweep_path(spec, from, psi, length, memory, &left_, &right_, nullptr, true);
  footprint->assign(left_.begin(), left_.end());
  footprint->insert(footprint->end(), right_.rbegin(), right_.rend());
  return len;
}

double FreeRegionPlanner::sweep_path(const SweepSpec& spec, const UnicycleState& from, double psi,
                                     double length, const ObstacleMemory& memory,
                                     std::vector<Vec2>* left, std::vector<Vec2>* right,
                                     Pose* end_pose, bool measure, Witness* hint) const {
  const bool open = !left && nothing_near(from.p, length, memory);
  const double v = std::clamp(spec.speed, 0.0, limits_.max_speed);
  const TurnRates rates = rates_at(v);
  Pose pose{from.p, from.theta};
  UnicycleState s = from;
  double travelled = 0, since_test = 0;
  const double dt = 0.2;
  const double ds_max = params_.segment;
  bool turning = true, complete = false;
  segments_.clear();
  auto continues = [&](double theta) { return std::abs(wrap_angle(psi - theta)) > 1e-3; };
  // Under a turn acceleration limit the rate ramps from the leader's own.
  double last_w = from.w;
  auto steer = [&](const UnicycleState& at) {
    Command u = steer_towards(at, psi, v, rates, limits_.heading_gain);
    if (turn_accel_ > 0)
      u.w = std::clamp(u.w, last_w - turn_accel_ * dt, last_w + turn_accel_ * dt);
    return u;
  };
  PsiTrig trig{psi};
  // Appends the path's next tested segments; false once the path is complete.
  // The turn is integrated with the leader's own steering law: the formation
  // rotates about the leader, so the region's placements carry its swing.
  // While the turn rate stays saturated the steps make one arc of eq. (1):
  // only the headings and distances are stepped (as the steering law sees
  // them), and the pose is placed once, in closed form, when a test is due
  // or the rate changes.
  // A segment also ends after a few degrees of turn: the hull of its two
  // placements then stays within a few hundredths of the true sweep, where a
  // long turning segment both bridges the inside of the bend (blocking a way
  // that is clear) and cuts the outside corner's arc.
  const double max_turn = params_.segment_turn_deg * kDeg;
  double turned = 0;
  double arc_half = 0, arc_sinc = 1;  // sinc(0) = 1
  auto extend = [&]() -> bool {
    if (complete) return false;
    while (turning && travelled < length && continues(s.theta)) {
      const Command u = steer(s);
      last_w = u.w;
      const double ds = u.v * dt;
      double theta = pose.theta + u.w * dt;
      int steps = 1;
      travelled += ds;
      since_test += ds;
      // Only a saturated rate can hold for the next step: a proportional one
      // changes with the heading error at every step.
      const bool saturated = u.w == rates.left || u.w == -rates.right;
      turned += std::abs(u.w) * dt;
      while (saturated && u.v > 0 && since_test < ds_max && turned < max_turn &&
             travelled < length && continues(theta)) {
        s.theta = theta;
        if (steer(s).w != u.w) break;
        theta += u.w * dt;
        turned += std::abs(u.w) * dt;
        travelled += ds;
        since_test += ds;
        ++steps;
      }
      if (saturated) {
        // integrate_unicycle's arc; an arc's segments mostly take as many
        // steps each, so its chord factor sinc(half) is mostly the last one.
        const double t = steps * dt, half = 0.5 * u.w * t;
        if (half != arc_half) {
          arc_half = half;
          arc_sinc = sinc(half);
        }
        pose.p = pose.p + (u.v * t * arc_sinc) * heading(pose.theta + half);
      } else {
        // integrate_unicycle's chord, its mid-step heading written from psi.
        const double half = 0.5 * u.w * dt;
        pose.p += tail_step(trig, wrap_angle(psi - pose.theta) - half, u.v * dt * sinc(half));
      }
      pose.theta = theta;
      s.p = pose.p;
      s.theta = pose.theta;
      if (u.v <= 0) turning = false;
      if (since_test >= ds_max || turned >= max_turn || travelled >= length) {
        segments_.push_back({pose, pose, std::max(0.0, travelled - since_test), 0, true, false});
        since_test = 0;
        turned = 0;
        return true;
      }
    }
    // Measuring, the end of the turn is a test of its own: the straight
    // run's length is found by halving from there, which assumes all
    // before it clear (a yes-or-no verdict tests the two as one sweep).
    if (measure && turning && since_test > 0 && travelled < length) {
      turning = false;
      segments_.push_back({pose, pose, travelled - since_test, 0, true, false});
      since_test = 0;
      turned = 0;
      return true;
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
        const Pose p =
            i == n ? end : Pose{pose.p + (rest * i / n) * heading(pose.theta), pose.theta};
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
  auto clear = [&](std::size_t i, int* shape) {
    return open || segment_ok(*spec.region, i == 0 ? start : segments_[i - 1].end, segments_[i].end,
                              memory, shape);
  };
  // A blocked segment's length, or for the straight run when measuring, how
  // far it is clear, by halving.
  auto blocked_at = [&](std::size_t i) {
    const Segment& g = segments_[i];
    if (!g.straight || !measure) return g.clear_before;
    const Pose& a = i == 0 ? start : segments_[i - 1].end;
    double lo = 0, hi = g.rest;
    const Vec2 along = heading(g.base.theta);
    for (int it = 0; it < 6; ++it) {
      const double mid = 0.5 * (lo + hi);
      const Pose p{g.base.p + mid * along, g.base.theta};
      (open || sweep_ok(*spec.region, a, p, memory) ? lo : hi) = mid;
    }
    return g.clear_before + lo;
  };

  // Witness first: a yes-or-no verdict holds whichever segment blocks, so the
  // segment that blocked this candidate last time is tested before the rest.
  // And in it, the shape that blocked it is tested first.
  std::size_t tested = segments_.max_size();
  if (hint && hint->segment >= 0 && !open && !measure) {
    const auto h = static_cast<std::size_t>(hint->segment);
    while (segments_.size() <= h && extend()) {
    }
    if (h < segments_.size()) {
      if (!clear(h, &hint->shape)) return segments_[h].clear_before;
      tested = h;
    }
  }
  record(start);
  for (std::size_t i = 0;; ++i) {
    if (i >= segments_.size() && !extend()) break;
    int blocker = -1;
    if (i != tested && !clear(i, hint ? &blocker : nullptr)) {
      if (hint) *hint = {static_cast<int>(i), blocker};
      return blocked_at(i);
    }
    if (segments_[i].record) record(segments_[i].end);
  }
  if (hint) *hint = {};
  if (end_pose) *end_pose = segments_.empty() ? start : segments_.back().end;
  return length;
}

bool FreeRegionPlanner::has_exit(const SweepSpec& spec, const Pose& end, double exit_len,
                                 const ObstacleMemory& memory) const {
  // Not a trap: from the end of the look-ahead, some heading within 90 degrees
  // stays clear for `exit_len` (the dead-end pocket).
  if (nothing_near(end.p, exit_len, memory)) return true;
  UnicycleState s;
  s.p = end.p;
  s.theta = end.theta;
  // Each deviation's blocking segment is tested first (a witness hint, as
  // the candidates'): the exits of one decision's candidates, and of the
  // next decision's, end near each other and are mostly blocked alike, and
  // mostly open alike, so the deviation that was open last is tried first.
  static constexpr double kDevs[kExitHeadings] = {0.0,  15.0,  -15.0, 30.0,  -30.0, 45.0, -45.0,
                                                  60.0, -60.0, 75.0,  -75.0, 90.0,  -90.0};
  for (std::size_t j = 0; j < kExitHeadings; ++j) {
    const std::size_t i = j == 0 ? exit_first_ : j <= exit_first_ ? j - 1 : j;
    if (sweep_path(spec, s, end.theta + kDevs[i] * kDeg, exit_len, memory, nullptr, nullptr,
                   nullptr, false, &exit_hints_[i]) >= exit_len) {
      exit_first_ = i;
      return true;
    }
  }
  return false;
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
    if (!sweep_ok(region_, last, next, memory)) return false;
    last = next;
  }
  UnicycleState at;
  at.p = from.p;
  at.theta = from.theta;
  if (agents_ && !agents_->empty()) at.w = (*agents_)[0].w;
  // A follower of the leader itself turns with the region; one down a chain
  // (following followers only) swings far off its slot in a turn in place.
  return !chained_ || followers_clear({&region_, 0.0}, at, psi, 1.0, memory) >= 1.0;
}

double FreeRegionPlanner::verdict(const SweepSpec& spec, const UnicycleState& from, double psi,
                                  double look, double full_look, const ObstacleMemory& memory,
                                  bool measure, Witness* hint) const {
  Pose end;
  const double len =
      sweep_path(spec, from, psi, look, memory, nullptr, nullptr, &end, measure, hint);
  if (len < look) return len;
  const double followers = followers_clear(spec, from, psi, look, memory);
  if (followers < look) return followers;
  // A path that ends at the goal, or whose look-ahead reaches it, needs no way out.
  if ((end.p - goal_).norm() <= std::max(tolerance_, params_.segment)) return look;
  // The way out must reach as far as a full look-ahead would have, plus a turn.
  const double exit_len =
      std::max(full_look - look, 0.0) + limits_.min_turn_radius + region_length_;
  return has_exit(spec, end, exit_len, memory) ? look : 0.99 * look;
}

}  // namespace formsim
