// FreeRegionPlanner's followers as they are and will be: the rigid free
// region holds the slots, but a follower drives by its own law (eqs. 2-3)
// from where it stands. A chain (a column, a wedge's rear rank) swings off
// its slot in turns, most of all when a turn reverses; this predicts each
// follower along a candidate path and tests its disk (docs/design.md §4.8).
#include "formsim/planning/free_region_planner.hpp"

#include "formsim/sensing/obstacle_memory.hpp"

#include "free_region_margins.hpp"
#include "region_overlap.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace formsim {

namespace {
// The followers' law is integrated finely (SBC's turn rate is divided by the
// offset delta), their disks tested every few steps, each test's disk grown
// by half the way moved since the last.
constexpr double kPredictDt = 0.05;
constexpr int kStepsPerTest = 4;
// How far beyond the free region a follower may swing, at most, for the
// test of whether anything is near at all.
constexpr double kSwingReach = 20.0;
// Standing still is tested this far ahead, in these steps; movers faster
// than kMaxMoverSpeed from further away are not considered.
constexpr double kStandHorizon = 8.0;
constexpr double kStandStep = 0.25;
constexpr double kMaxMoverSpeed = 15.0;
// The most a mover's predicted disk grows with its uncertainty.
constexpr double kMaxMoverGrowth = 5.0;
// A predicted agent's disk tests read the shapes within this much beyond
// its disk (gathered again as it moves on), and this slack.
constexpr double kNearReach = 6.0;
constexpr double kNearSlack = 1e-3;
}  // namespace

void FreeRegionPlanner::gather_movers(const Vec2& c, double reach, const ObstacleMemory& memory,
                                      bool timing) const {
  movers_.clear();
  for (const MotionTracker::Track& t : memory.motion().tracks()) {
    // For the timing, a track moves while its speed is told from a
    // standstill now; one whose estimate wanders about a surface (under
    // sensor noise) stands.
    const bool moves =
        timing ? told_moving(t.key) : t.moving_known && t.velocity.squaredNorm() >= 1e-6;
    if (!moves && !timing) continue;
    Mover m;
    const Vec2 seen_shift = moves ? Vec2(t.velocity * (now_ - t.seen_time)) : Vec2(0, 0);
    m.c = region_overlap::to_vec(b2Mul(t.seen, t.circle ? t.disk.m_p : t.polygon.m_centroid)) +
          seen_shift;
    m.r = t.enclosing_radius();
    if ((m.c - c).norm() - m.r > reach) continue;
    m.v = moves ? t.velocity : Vec2(0, 0);
    if (timing && t.estimated) {
      // Two standard deviations of the position, as the swept shapes have
      // it, and one of the velocity for every second ahead (two walled a
      // patrol's lane off for seconds longer than it needed).
      m.grow0 = 2 * t.sigma_pos;
      m.grow_rate = t.sigma_vel;
    }
    movers_.push_back(m);
  }
}

void FreeRegionPlanner::update_told_moving(const ObstacleMemory& memory) {
  const std::vector<int>& keys = told_moving_keys_;
  std::vector<int>& kept = told_moving_next_;  // its storage kept from decision to decision
  kept.clear();
  for (const MotionTracker::Track& t : memory.motion().tracks()) {
    const bool before = std::binary_search(keys.begin(), keys.end(), t.key);
    if (margins::told_moving(t) ||
        (before && t.moving_known && t.velocity.norm() > margins::kStandingSpeed))
      kept.push_back(t.key);
  }
  std::sort(kept.begin(), kept.end());
  told_moving_keys_.swap(kept);
}

bool FreeRegionPlanner::told_moving(int track_key) const {
  return std::binary_search(told_moving_keys_.begin(), told_moving_keys_.end(), track_key);
}

Vec2 FreeRegionPlanner::nearest_centre(const Mover& o, const Vec2& p, double t) {
  const Vec2 mean = o.c + t * o.v;
  if (o.spread <= 0 || t <= 0) return mean;
  // The centres at speeds |v| -/+ spread (none backwards), nearest p.
  const double speed = o.v.norm();
  const Vec2 u = o.v / speed;
  const double lo = std::max(0.0, speed - o.spread) * t, hi = (speed + o.spread) * t;
  return o.c + std::clamp((p - o.c).dot(u), lo, hi) * u;
}

double FreeRegionPlanner::mover_excess(std::size_t agent, std::size_t m, const Vec2& p,
                                       double t) const {
  // The mover where the tracker's mean estimate puts it t seconds on. Its
  // uncertainty is the swept shapes' to carry (motion_tracker.cpp), but for
  // the movers time_for_movers gathers: grown for followers_clear, it made a
  // formation standing well aside flee from a body that would pass it by.
  const Mover& o = movers_[m];
  const double grow = t > 0 ? std::min(o.grow0 + o.grow_rate * t, kMaxMoverGrowth) : 0.0;
  const double gap = (p - nearest_centre(o, p, t)).norm() - body_grow_ - o.r - grow;
  const std::size_t k = agent * movers_.size() + m;
  if (t <= 0) {
    mover_start_gap_[k] = gap;
    return std::numeric_limits<double>::infinity();
  }
  // The margin is half the epsilon band; one already within it may not lose
  // more than half of what it has, so it can still get out of the way.
  const double floor = std::min(0.5 * epsilon_, 0.5 * std::max(mover_start_gap_[k], 0.0));
  return gap - floor;
}

bool FreeRegionPlanner::meets_mover(std::size_t agent, std::size_t m, const Vec2& p,
                                    double t) const {
  return mover_excess(agent, m, p, t) < 0;
}

bool FreeRegionPlanner::standing_threatened(const ObstacleMemory& memory) const {
  if (!predict_movers_ || !agents_ || agents_->empty() || memory.motion().tracks().empty())
    return false;
  const std::vector<UnicycleState>& agents = *agents_;
  gather_movers(agents[0].p, reach_ + kStandHorizon * kMaxMoverSpeed, memory);
  mover_start_gap_.assign(agents.size() * movers_.size(), 0.0);
  for (std::size_t i = 0; i < agents.size(); ++i)
    for (std::size_t m = 0; m < movers_.size(); ++m) meets_mover(i, m, agents[i].p, 0.0);
  for (double t = kStandStep; t <= kStandHorizon; t += kStandStep)
    for (std::size_t i = 0; i < agents.size(); ++i)
      for (std::size_t m = 0; m < movers_.size(); ++m)
        if (meets_mover(i, m, agents[i].p, t)) return true;
  return false;
}

void FreeRegionPlanner::advance_predicted(const Command& u, double dt) const {
  predicted_[0].v = u.v;
  predicted_[0].w = u.w;
  formation_.command_followers(predicted_, predicted_saturated_);
  for (UnicycleState& a : predicted_) {
    const Pose p = integrate_unicycle({a.p, a.theta}, {a.v, a.w}, dt);
    a.p = p.p;
    a.theta = p.theta;
  }
}

void FreeRegionPlanner::start_predicted_tests() const {
  tested_.resize(predicted_.size());
  for (std::size_t i = 0; i < predicted_.size(); ++i) tested_[i] = predicted_[i].p;
  near_agents_.resize(predicted_.size());
  for (NearAgent& n : near_agents_) n.reach = -1;
}

bool FreeRegionPlanner::predicted_meets_shape(std::size_t i, const ObstacleMemory& memory) const {
  if (follower_radius_[i] <= 0) return false;
  const Vec2 mid = 0.5 * (predicted_[i].p + tested_[i]);
  const double half = 0.5 * (predicted_[i].p - tested_[i]).norm();
  tested_[i] = predicted_[i].p;
  const float radius = follower_radius_[i] + static_cast<float>(half);
  // A shape whose box is more than `reach` from `at` (box_gap's distance,
  // the larger of the axes') is further than reach - |mid - at| from mid,
  // and disk_meets would pass it by. (The slack covers the disk's float
  // centre and radius.) Gathered again once the disk leaves that reach.
  NearAgent& near = near_agents_[i];
  const Vec2 off = (mid - near.at).cwiseAbs();
  if (std::max(off.x(), off.y()) + radius > near.reach - kNearSlack) {
    near.at = mid;
    near.reach = radius + kNearReach;
    near.shapes.clear();
    for (const int index : near_followers_)
      if (!region_overlap::boxes_apart(mid, mid, near.reach, memory.shape(index).exact))
        near.shapes.push_back(index);
  }
  return region_overlap::disk_meets(mid, radius, memory, near.shapes);
}

bool FreeRegionPlanner::off_slot(double tolerance) const { return off_slot_by() > tolerance; }

double FreeRegionPlanner::off_slot_by() const {
  // Without this decision's agents, or other than the formation's, nothing to measure.
  if (!agents_ || static_cast<int>(agents_->size()) != formation_.size()) return 0;
  const UnicycleState& leader = (*agents_)[0];
  const double c = std::cos(leader.theta), sn = std::sin(leader.theta);
  const std::vector<Vec2>& slots = formation_.slots();
  double worst = 0;
  for (std::size_t i = 1; i < agents_->size() && i < slots.size(); ++i) {
    const Vec2 d = (*agents_)[i].p - leader.p;
    const Vec2 local(c * d.x() + sn * d.y(), -sn * d.x() + c * d.y());
    worst = std::max(worst, (local - slots[i]).squaredNorm());
  }
  return std::sqrt(worst);
}

double FreeRegionPlanner::followers_clear(const SweepSpec& spec, const UnicycleState& from,
                                          double psi, double length,
                                          const ObstacleMemory& memory) const {
  // Only from where the formation really is, with the exact test; in
  // recovery the formation may pass nearer than the margins. While it
  // reshapes, its followers' targets move with the blend, which a
  // prediction of the formation as it is would not follow.
  if (beta_ > 0 || target_beta_ > 0 || !predict_ || !agents_ || agents_->size() < 2 ||
      leader_only_ || recovering_ || test_ != RegionTest::Exact ||
      static_cast<int>(agents_->size()) != formation_.size())
    return length;
  const UnicycleState& leader = (*agents_)[0];
  if ((leader.p - from.p).squaredNorm() > 1e-12 || leader.theta != from.theta) return length;
  // A follower of the leader itself, on its slot, swings in a turn by less
  // than the epsilon band the region keeps around it (docs/design.md §4.8):
  // the region holds it. A chain, or a follower off its slot by half the
  // band, is predicted.
  // What moves is predicted whatever the shape: the swept shapes say where a
  // body will pass, not when, and a follower crossing its way behind the
  // leader meets it then.
  if (predict_movers_)
    gather_movers(from.p, length + kSwingReach + reach_, memory);
  else
    movers_.clear();
  if (movers_.empty() && !chained_ && !off_slot(0.5 * epsilon_)) return length;
  // Nothing within reach of the path and the followers' swing: nothing to meet.
  if (movers_.empty() && nothing_near(from.p, length + kSwingReach, memory)) return length;
  // v = 0 is the turn in place toward psi (plan()), followed while the
  // followers settle; `length` is then returned unless a follower meets a shape.
  const double v = std::clamp(spec.speed, 0.0, limits_.max_speed);
  const double w_in_place = in_place_rate_;

  // The shapes any follower could reach on this path, gathered once.
  const double reach = length + kSwingReach + reach_;
  b2AABB box;
  box.lowerBound.Set(static_cast<float>(from.p.x() - reach),
                     static_cast<float>(from.p.y() - reach));
  box.upperBound.Set(static_cast<float>(from.p.x() + reach),
                     static_cast<float>(from.p.y() + reach));
  // (Not shapes_near: its cache serves the swept paths' queries.)
  memory.shapes_in(box, near_followers_);
  if (map_only_)
    std::erase_if(near_followers_, [&](int i) {
      return ObstacleMemory::is_sweep(i) && crossed_tracks_[memory.sweep_track(i)];
    });

  predicted_ = *agents_;
  predicted_saturated_.assign(predicted_.size(), 0);
  // The margins are the free region's: a follower's own disk need only stay
  // clear of the shapes, by a hair. One that touches one already is not
  // tested (it can only move away).
  follower_radius_.assign(predicted_.size(), 0.0f);
  const float body = static_cast<float>(body_grow_);
  for (std::size_t i = 1; i < predicted_.size(); ++i)
    if (!region_overlap::disk_meets(predicted_[i].p, body, memory, near_followers_))
      follower_radius_[i] = body;

  const TurnRates rates = rates_at(v);
  const double horizon =
      v > 0 ? length / v
            : std::abs(wrap_angle(psi - from.theta)) / std::max(w_in_place, 1e-9) + 2.0;
  // Where each follower's disk was last tested.
  start_predicted_tests();
  mover_start_gap_.assign(predicted_.size() * movers_.size(), 0.0);
  for (std::size_t i = 0; i < predicted_.size(); ++i)
    for (std::size_t m = 0; m < movers_.size(); ++m) meets_mover(i, m, predicted_[i].p, 0.0);
  double last_w = from.w;
  int step = 0;
  for (double t = 0; t < horizon; t += kPredictDt) {
    // The leader steers as the swept paths have it (swept_paths.cpp).
    UnicycleState& lead = predicted_[0];
    Command u = v > 0 ? steer_towards(lead, psi, v, rates, limits_.heading_gain)
                      : Command{0, std::clamp(limits_.heading_gain * wrap_angle(psi - lead.theta),
                                              -w_in_place, w_in_place)};
    if (turn_accel_ > 0)
      u.w = std::clamp(u.w, last_w - turn_accel_ * kPredictDt, last_w + turn_accel_ * kPredictDt);
    last_w = u.w;
    advance_predicted(u, kPredictDt);
    if (++step % kStepsPerTest != 0) continue;
    // Every agent, the leader too, against what moves, at the time it is there.
    const double at_t = t + kPredictDt;
    for (std::size_t i = 0; i < predicted_.size(); ++i)
      for (std::size_t m = 0; m < movers_.size(); ++m)
        if (meets_mover(i, m, predicted_[i].p, at_t))
          return std::max(0.0, v * (at_t - kStepsPerTest * kPredictDt));
    for (std::size_t i = 1; i < predicted_.size(); ++i)
      if (predicted_meets_shape(i, memory))
        return std::max(0.0, v * (t - kStepsPerTest * kPredictDt));
  }
  return length;
}

}  // namespace formsim
