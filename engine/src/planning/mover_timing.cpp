// FreeRegionPlanner's speed against what moves (leader.speed_for_movers):
// Table 1 chooses where to go from the map and the movers' swept shapes,
// which say where a body will pass, not when. The speed along that heading
// is then chosen in time, as a path-velocity decomposition does: the
// formation, driven by its own laws (eqs. 1-3) from where it stands, is
// predicted at a few speeds, and the one nearest Table 1's at which no agent
// meets a moving track's predicted disk is taken (docs/design.md §4.10).
#include "formsim/planning/free_region_planner.hpp"

#include "free_region_margins.hpp"
#include "region_overlap.hpp"

#include "formsim/sensing/obstacle_memory.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

namespace formsim {

namespace {
// Far enough ahead for the whole formation to cross a patrol's lane at
// cruising speed, with the time to stop before it.
constexpr double kHorizon = 8.0;
constexpr double kDt = 0.05;
constexpr int kStepsPerTest = 4;
// Slower speeds tried, as fractions of Table 1's, nearest first.
constexpr std::array<double, 4> kSlower = {0.75, 0.5, 0.25, 0.0};
// Headings tried to get out of a mover's way, round from the steered one.
constexpr int kEscapeSteps = 6;
constexpr double kEscapeStepDeg = 30;
// What a choice already held (or Table 1's own speed) is worth over a new
// one when nothing is clear, in units of excess (hysteresis).
constexpr double kHold = 0.5;
constexpr double kDeg = std::numbers::pi / 180.0;
// The largest track a crossing is timed against (the points model's tracks
// are at most 10).
constexpr double kMaxCrossedRadius = 8.0;
}  // namespace

FreeRegionPlanner::Timing FreeRegionPlanner::time_clear(double v, bool turn, double horizon,
                                                        const ObstacleMemory& memory,
                                                        bool first_only, double slack) const {
  // From where the agents stand; which of them are tested against shapes,
  // and their starting gaps to the movers, are gather_timed's.
  predicted_ = *agents_;
  predicted_saturated_.assign(predicted_.size(), 0);
  start_predicted_tests();
  const double w_in_place = in_place_rate_;
  Timing out{horizon, std::numeric_limits<double>::infinity()};
  double last_v = predicted_[0].v, last_w = predicted_[0].w;
  int step = 0;
  for (double t = 0; t < horizon; t += kDt) {
    UnicycleState& lead = predicted_[0];
    // The command as plan() gives it (a stop at the goal), limited as the
    // run limits it (formation.max_accel, max_turn_accel_deg).
    const bool arrived = (goal_ - lead.p).norm() <= tolerance_;
    const double want = arrived ? 0.0 : v;
    const double vt =
        accel_ > 0 ? std::clamp(want, last_v - accel_ * kDt, last_v + accel_ * kDt) : want;
    // A negative speed backs straight (an escape, time_for_movers).
    Command u = arrived || v < 0 ? Command{vt, 0}
                : turn
                    ? Command{0, std::clamp(limits_.heading_gain * wrap_angle(chosen_ - lead.theta),
                                            -w_in_place, w_in_place)}
                    : steer_towards(lead, steer_heading_, vt, rates_at(vt), limits_.heading_gain);
    if (!turn) u.v = vt;
    if (turn_accel_ > 0)
      u.w = std::clamp(u.w, last_w - turn_accel_ * kDt, last_w + turn_accel_ * kDt);
    last_v = u.v;
    last_w = u.w;
    advance_predicted(u, kDt);
    if (++step % kStepsPerTest != 0) continue;
    const double at_t = t + kDt;
    for (std::size_t i = 0; i < predicted_.size(); ++i) {
      for (std::size_t m = 0; m < movers_.size(); ++m) {
        const double excess = mover_excess(i, m, predicted_[i].p, at_t);
        if (excess < -slack && out.clear >= horizon) {
          out.clear = at_t;
          if (first_only) return out;
        }
        out.score = std::min(out.score, excess);
      }
      if (predicted_meets_shape(i, memory)) {
        out.clear = std::min(out.clear, at_t);
        out.score = -std::numeric_limits<double>::infinity();
        return out;
      }
    }
  }
  return out;
}

bool FreeRegionPlanner::gather_timed(const Situation& at, bool standing_too) const {
  if (!agents_ || static_cast<int>(agents_->size()) != formation_.size() ||
      at.memory.motion().tracks().empty())
    return false;
  // The tracks that could come near the formation within the horizon. They
  // are tested here in time, their swept shapes not at all.
  const Vec2& c = at.in.leader.p;
  gather_movers(c, std::numeric_limits<double>::infinity(), at.memory, true);
  std::erase_if(movers_, [&](const Mover& m) {
    return (m.c - c).norm() - m.r - reach_ > kHorizon * (limits_.max_speed + m.v.norm());
  });
  if (std::none_of(movers_.begin(), movers_.end(),
                   [](const Mover& m) { return m.v.squaredNorm() > 0; }))
    return false;
  // Each moving track at any speed along its way within a standard
  // deviation of its estimate (a crossing behind a patrol taken for faster
  // than it is meets it), and also where it stands now: a track begun on a
  // static thing's noisy returns (its points then taken from the map)
  // moves only in its estimate.
  if (standing_too)
    for (std::size_t i = 0, n = movers_.size(); i < n; ++i)
      if (movers_[i].v.squaredNorm() > 0) {
        movers_[i].spread = movers_[i].grow_rate;
        Mover m = movers_[i];
        m.v = Vec2(0, 0);
        m.grow_rate = m.spread = 0;
        movers_.push_back(m);
      }
  const double reach = kHorizon * limits_.max_speed + reach_;
  b2AABB box;
  box.lowerBound.Set(static_cast<float>(c.x() - reach), static_cast<float>(c.y() - reach));
  box.upperBound.Set(static_cast<float>(c.x() + reach), static_cast<float>(c.y() + reach));
  at.memory.shapes_in(box, near_followers_);
  std::erase_if(near_followers_, [](int i) { return ObstacleMemory::is_sweep(i); });
  // What every candidate of this decision starts from (time_clear): an
  // agent's disk already on a known shape is not tested against shapes (it
  // can only move away), as in followers_clear; each agent's gap to each mover.
  const std::vector<UnicycleState>& agents = *agents_;
  const float body = static_cast<float>(body_grow_);
  follower_radius_.assign(agents.size(), 0.0f);
  for (std::size_t i = 0; i < agents.size(); ++i)
    if (!region_overlap::disk_meets(agents[i].p, body, at.memory, near_followers_))
      follower_radius_[i] = body;
  mover_start_gap_.assign(agents.size() * movers_.size(), 0.0);
  for (std::size_t i = 0; i < agents.size(); ++i)
    for (std::size_t m = 0; m < movers_.size(); ++m) mover_excess(i, m, agents[i].p, 0.0);
  return true;
}

bool FreeRegionPlanner::find_crossed(const ObstacleMemory& memory) const {
  // A track whose speed is told from a standstill and which is no larger
  // than a body the tracker follows well: one nearly as large as it
  // follows at all is more often a surface whose centre drifts with the
  // viewpoint under noise, taken for a mover, and its sweep stays.
  const auto& tracks = memory.motion().tracks();
  crossed_tracks_.assign(tracks.size(), 0);
  bool any = false;
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    crossed_tracks_[i] =
        told_moving(tracks[i].key) && tracks[i].enclosing_radius() < kMaxCrossedRadius ? 1 : 0;
    any = any || crossed_tracks_[i];
  }
  return any;
}

double FreeRegionPlanner::timed_crossing(const Situation& at, double psi, double length, bool held,
                                         bool& gathered) {
  // The timing first, then the map. The swept paths' follower prediction
  // shares the timing's scratch: after a test of the map it is gathered anew.
  if (!gathered && !gather_timed(at, true)) return -1;
  gathered = true;
  const double steered = steer_heading_;
  steer_heading_ = psi;
  // Cruising speed, or hurried (not to the formation's limit: the followers
  // need some to spare to keep their places).
  double speed = -1;
  // The crossing already driven may come kHold nearer than the margin, a
  // new one must keep kHold more (hysteresis: the estimate wavers).
  const bool kept = held && crossing_held_;
  for (const double v : {speed_, 1.5 * speed_}) {
    if (v > limits_.max_speed) continue;
    const Timing t = time_clear(v, false, kHorizon, at.memory, true, kept ? kHold : 0.0);
    if (t.clear >= kHorizon && (kept || t.score >= kHold)) {
      speed = v;
      break;
    }
  }
  steer_heading_ = steered;
  if (speed < 0) return -1;
  gathered = false;
  map_only_ = true;
  const bool clear = heading_clear(at, psi, length, held, speed_);
  map_only_ = false;
  return clear ? speed : -1;
}

bool FreeRegionPlanner::waiting_clear(const Situation& at) const {
  return gather_timed(at) && time_clear(0, false, kHorizon, at.memory, true).clear >= kHorizon;
}

void FreeRegionPlanner::time_for_movers(const Situation& at) {
  const bool was_escaping = escaping_, was_backing = escape_back_;
  escaping_ = escape_back_ = false;
  if (!gather_timed(at)) return;

  // Table 1's command first (its turn in place, or its speed, then slower
  // ones nearest first, then faster ones up to the formation's limit): the
  // first clear over the horizon is taken; when none is, the one that keeps
  // the most of its margin (then the one clear the longest).
  const bool turning = rotating_;
  const double nominal = command_speed_;
  std::array<double, 1 + kSlower.size() + 3> speeds{};
  std::size_t count = 0;
  speeds[count++] = nominal;
  if (!turning) {
    if (nominal > 0)
      for (const double f : kSlower) speeds[count++] = f * nominal;
    for (const double v : {speed_, 1.5 * speed_, limits_.max_speed})
      if (v > nominal + 1e-9 && v <= limits_.max_speed) speeds[count++] = v;
  }
  const double held_v = held_speed_;
  held_speed_ = -1;
  for (std::size_t k = 0; k < count; ++k)
    if (time_clear(speeds[k], turning, kHorizon, at.memory, true).clear >= kHorizon) {
      if (!turning) timed_speed_ = speeds[k];
      return;
    }
  // None is clear: the one that keeps the most of its margin. Table 1's own
  // speed and the one taken at the last decision are worth a little more: a
  // patrol coming head-on is Table 1's to steer round, and without
  // hysteresis the choice flips between going and standing.
  auto better = [](const Timing& a, const Timing& b) {
    return a.score > b.score + 1e-9 || (a.score >= b.score - 1e-9 && a.clear > b.clear + 1e-9);
  };
  double best_v = nominal;
  Timing best{-1, -std::numeric_limits<double>::infinity()};
  for (std::size_t k = 0; k < count; ++k) {
    Timing t = time_clear(speeds[k], turning, kHorizon, at.memory, false);
    if (speeds[k] == nominal || std::abs(speeds[k] - held_v) < 1e-9) t.score += kHold;
    if (best.clear < 0 || better(t, best)) {
      best = t;
      best_v = speeds[k];
    }
  }
  if (!turning) timed_speed_ = held_speed_ = best_v;
  // Nothing Table 1 would do here keeps clear: something moving would reach
  // the formation. Drive out of its way at cruising speed, on the heading
  // that keeps the most of its margin (the one taken at the last decision,
  // unless another is clearly better).
  const double along = turning ? at.in.leader.theta : steer_heading_;
  double best_psi = along;
  Timing best_escape = best;
  bool escape = false;
  for (int k = 1 - kEscapeSteps; k <= kEscapeSteps; ++k) {
    const bool held = k == 0 && was_escaping;
    if (k == 0 && !held && !turning) continue;  // tried above
    steer_heading_ = held ? escape_heading_ : wrap_angle(along + k * kEscapeStepDeg * kDeg);
    Timing t = time_clear(speed_, false, kHorizon, at.memory, false);
    // What is already being done is worth a little more (hysteresis).
    if (!held) t.score -= kHold;
    if (better(t, best_escape)) {
      best_escape = t;
      best_psi = steer_heading_;
      escape = true;
    }
  }
  steer_heading_ = along;
  // Or back straight out of its way: a formation waiting beside a patrol's
  // lane, the patrol coming on, may have no turn forward that keeps clear.
  Timing back = time_clear(-params_.slow_factor * speed_, false, kHorizon, at.memory, false);
  if (!was_backing) back.score -= kHold;
  if (better(back, best_escape)) {
    escape_back_ = true;
    rotating_ = false;
    held_speed_ = -1;
    return;
  }
  escaping_ = escape;
  if (escaping_) {
    rotating_ = false;
    steer_heading_ = escape_heading_ = best_psi;
    timed_speed_ = speed_;
    held_speed_ = -1;
  }
}

}  // namespace formsim
