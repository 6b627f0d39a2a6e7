// FreeRegionPlanner: Table 1's steps (docs/design.md §4), one function a
// step: detect (Step 1), look for a free region (Step 2), avoid (Step 3),
// go to the destination (Step 4), and the watch for a standstill that
// starts the recovery. decide() in free_region_planner.cpp calls them at
// each sensor update; the swept paths they test are in swept_paths.cpp.
#include "formsim/planning/free_region_planner.hpp"

#include "free_region_margins.hpp"

#include "formsim/sensing/obstacle_memory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace formsim {

namespace {
using namespace margins;
constexpr double kDeg = std::numbers::pi / 180.0;
// The widest deviation from the goal direction a timed crossing takes, and
// the candidates it tries: every kCrossingEvery-th of Table 1's.
constexpr double kMaxCrossingDeg = 90;
constexpr int kCrossingEvery = 2;
// A goal passed within this of straight behind the leader is backed onto.
constexpr double kReverseConeDeg = 20;
// leader.nearer_heading_deg looks for a nearer heading only past a
// full-speed detour this wide.
constexpr double kNearerFromDeg = 60;
// Does anything in sight move? A track that stands (another formation
// stopped, or a post that flickered in and out of the map) is waited for in
// vain.
bool something_moves(const ObstacleMemory& memory) {
  return std::any_of(memory.motion().tracks().begin(), memory.motion().tracks().end(),
                     [](const MotionTracker::Track& t) {
                       return t.moving_known && t.velocity.norm() > kStandingSpeed;
                     });
}
}  // namespace

bool FreeRegionPlanner::heading_clear(const Situation& at, double psi, double length, bool held,
                                      double speed, Witness* hint) const {
  // A new heading must be clear a little further than the one being held, so
  // that the choice does not flicker at the edge of an obstacle.
  const SweepSpec spec{held ? &region_ : &switch_region_, speed};
  // Step 1's goal heading is mostly Step 2's first candidate too: within a
  // decision (its holds fixed) the same question gets the same answer.
  const bool keep = deciding_ && !map_only_;
  if (keep)
    for (const HeadingAnswer& a : heading_answers_)
      if (a.decision == decision_ && a.region == spec.region && a.speed == speed && a.psi == psi &&
          a.length == length)
        return a.clear;
  const bool clear =
      verdict(spec, at.in.leader, psi, length, at.look, at.memory, false, hint) >= length;
  if (keep) {
    heading_answers_[heading_next_] = {decision_, spec.region, speed, psi, length, clear};
    heading_next_ = (heading_next_ + 1) % heading_answers_.size();
  }
  return clear;
}

bool FreeRegionPlanner::detect(const Situation& at) {
  const bool goal_clear =
      heading_clear(at, at.goal_dir, at.look, !avoiding_, speed_, hint_for(0, 0, 1));
  if (!goal_clear) {
    goal_clear_since_ = -1;
  } else if (goal_clear_since_ < 0) {
    goal_clear_since_ = at.in.time;
  }
  return goal_clear;
}

bool FreeRegionPlanner::finishing_turn(const Situation& at, bool was_rotating) const {
  // Re-deciding at every scan flickers between turning and driving a little
  // (hysteresis). A long turn stays open to a better heading, and so does
  // every turn while something moves: what was blocked may clear.
  return was_rotating && at.memory.motion().tracks().empty() &&
         std::abs(wrap_angle(chosen_ - at.in.leader.theta)) <= params_.commit_turn_deg * kDeg &&
         rotation_clear(at.here, chosen_, at.memory);
}

void FreeRegionPlanner::go_to_destination(const Situation& at) {
  // Step 4 (or plain Step 1 when nothing was ever in the way).
  step_ = avoiding_ || std::abs(wrap_angle(at.goal_dir - at.in.leader.theta)) > 5 * kDeg
              ? TableStep::GoToDestination
              : TableStep::Detect;
  avoiding_ = false;
  chosen_ = at.goal_dir;
  command_speed_ = speed_;
  verified_ = {at.look, speed_};  // detect()'s test
  if (goal_reachable(at.in.leader, speed_)) return;
  verified_ = {};
  // The goal lies inside the turning circle: at full speed the leader would
  // orbit it. Slow down to turn tighter, or else turn in place to face it.
  const double slow = params_.slow_factor * speed_;
  UnicycleState turned = at.in.leader;
  turned.theta = at.goal_dir;
  if (goal_reachable(at.in.leader, slow) && heading_clear(at, at.goal_dir, at.look, true, slow)) {
    command_speed_ = slow;
    verified_ = {at.look, slow};
  } else if (verdict({&region_, slow}, turned, at.goal_dir, at.look, at.look, at.memory, false) >=
                 at.look &&
             rotation_clear(at.here, at.goal_dir, at.memory)) {
    rotating_ = true;
    command_speed_ = 0;
  }
}

void FreeRegionPlanner::look_for_free_region(const Situation& at) {
  // Smallest deviation from the goal direction first, on the side already
  // taken when both are free. If none is clear over the whole look-ahead,
  // widen the search to shorter look-aheads at lower speed.
  const double goal_dir = at.goal_dir, look = at.look;
  const double slow = params_.slow_factor * speed_;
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
  // A look-ahead `scale` of the full one, never longer than it (it stops at the goal).
  auto look_at = [&](double scale) {
    return std::min(look, std::max(look * scale, 0.5 * region_length_ + params_.segment));
  };
  // The candidates move with the goal direction: the one within half a
  // step of the heading followed is that heading, still held.
  auto held_at = [&](double psi) {
    return avoiding_ && std::abs(wrap_angle(psi - chosen_)) < 0.5 * params_.heading_step_deg * kDeg;
  };
  // Search phase p (0: the full look-ahead at cruising speed; 1 and 2:
  // shorter ones, driven slower, turning tighter: steering.cpp) among the
  // headings within max_dev of the goal direction; true when one is clear.
  constexpr double kScales[] = {1.0, 0.6, 0.35};
  auto search = [&](int p, double max_dev) {
    const double l = look_at(kScales[p]), v = p == 0 ? speed_ : slow;
    bool hit = false;
    each_heading([&](double psi, int k, double sgn) {
      if (k * params_.heading_step_deg * kDeg > max_dev) return true;
      if (!heading_clear(at, psi, l, held_at(psi), v, hint_for(p, k, sgn))) return false;
      best_psi = psi;
      found_look = l;
      verified_ = {l, v};
      return hit = true;
    });
    return hit;
  };
  int phase = 0;
  while (phase < 3 && !(found = search(phase, std::numeric_limits<double>::infinity()))) ++phase;
  // leader.nearer_heading_deg: a heading that much nearer the goal direction,
  // clear at a shorter look-ahead at half speed (a door beside the formation
  // toward the goal, whose turn the full speed's wider one cannot take),
  // before a detour more than kNearerFromDeg wide. With a route its
  // waypoints lead to the door.
  if (found && phase == 0 && nearer_heading_ > 0 && !route_) {
    const double dev = std::abs(wrap_angle(best_psi - goal_dir));
    if (dev > kNearerFromDeg * kDeg)
      for (int p = 1; p < 3; ++p)
        if (search(p, dev - nearer_heading_)) break;
  }
  // Turning in place, from heading psi after the turn.
  auto can_turn_to = [&](double psi, Witness* hint) {
    const double l = look_at(0.6);
    UnicycleState turned = at.in.leader;
    turned.theta = psi;
    return verdict({&region_, slow}, turned, psi, l, look, at.memory, false, hint) >= l &&
           rotation_clear(at.here, psi, at.memory);
  };
  // A turn in place under way is finished rather than left for an arc onto
  // its own heading or a worse one: the arc, begun from a heading still far
  // round, soon stops to turn the rest (two stops instead of one). A heading
  // nearer the goal direction is taken at once, and so is any while
  // something moves.
  if (found && rotation_held_ && at.memory.motion().tracks().empty() &&
      std::abs(wrap_angle(best_psi - goal_dir)) + 0.5 * params_.heading_step_deg * kDeg >
          std::abs(wrap_angle(chosen_ - goal_dir)) &&
      can_turn_to(chosen_, nullptr)) {
    found = false;
    rotating_ = true;
    best_psi = chosen_;
    verified_ = {};
  }
  // Nothing clear of the movers' swept shapes, which say where a body will
  // pass but not when: with the speed timed against movers, a heading clear
  // of the map whose crossing is timed clear (ahead of a patrol, or behind
  // it) is taken at the speed that clears it, nearest the goal direction
  // first. Farther round than kMaxCrossingDeg is no crossing but a retreat,
  // time_for_movers' escape.
  double timed_v = -1;
  if (!found && !rotating_ && speed_for_movers_ && test_ == RegionTest::Exact &&
      find_crossed(at.memory)) {
    bool gathered = false;
    each_heading([&](double psi, int k, double) {
      if (k * params_.heading_step_deg > kMaxCrossingDeg) return true;
      if (k % kCrossingEvery != 0) return false;
      timed_v = timed_crossing(at, psi, look, held_at(psi), gathered);
      best_psi = psi;
      return timed_v >= 0;
    });
    found = crossing_ = timed_v >= 0;
    if (!found) best_psi = chosen_;
  }
  // Still nothing: turn in place toward the clear heading nearest the goal
  // direction, when the region can swing round there (the last resort before
  // following the boundary; it gets the formation out of corners and pockets).
  // Not when something moving would meet the formation standing: then it
  // drives the way that stays clear the longest.
  const bool threatened = !found && !rotating_ && standing_threatened(at.memory);
  // Something moving is near but would not meet the formation standing here:
  // let it pass rather than edge toward its way. With the speed timed
  // against movers (mover_timing.cpp), waiting is tested there the same way
  // (a formation coming head-on is no patrol that passes), and lasts at most
  // params_.max_wait until a free region is found again: a slow mover taking
  // its time to pass (another formation edging round this one) is gone round.
  if (found) waiting_since_ = -1;
  const bool patient = waiting_since_ < 0 || at.in.time - waiting_since_ < params_.max_wait;
  const bool wait_here =
      !found && !rotating_ && !threatened &&
      (predict_movers_ ? !movers_.empty() : speed_for_movers_ && patient && waiting_clear(at));
  if (wait_here && waiting_since_ < 0) waiting_since_ = at.in.time;
  if (!found && !rotating_ && !threatened && !wait_here) {
    // Hysteresis: a turn in place already under way keeps its heading while
    // that stays open; choosing afresh from the swinging heading would
    // flip between the two sides at every scan. While something moves, what was
    // blocked may clear, so the turn stays open to a better heading.
    if (rotation_held_ && at.memory.motion().tracks().empty() && can_turn_to(chosen_, nullptr)) {
      rotating_ = true;
      best_psi = chosen_;
    } else {
      each_heading([&](double psi, int k, double sgn) {
        if (k == 0 || std::abs(wrap_angle(psi - at.in.leader.theta)) < 10 * kDeg ||
            !can_turn_to(psi, hint_for(3, k, sgn)))
          return false;
        rotating_ = true;
        best_psi = psi;
        return true;
      });
    }
  }
  // Or else follow the boundary: the heading that stays clear the longest.
  // Threatened where it stands: the heading that keeps clear longest at
  // cruising speed, the one held unless another is clearly better.
  const double flee = threatened ? speed_ : slow;
  if (!found && !rotating_ && !wait_here)
    each_heading([&](double psi, int, double) {
      double len = verdict({&region_, flee}, at.in.leader, psi, look, look, at.memory, true);
      if (threatened && std::abs(wrap_angle(psi - chosen_)) < 1e-9) len += 0.1 * look;
      if (len > best_len) {
        best_len = len;
        best_psi = psi;
      }
      return false;
    });
  avoiding_ = true;
  chosen_ = best_psi;
  if (rotating_) {
    step_ = TableStep::LookForFreeRegion;
    command_speed_ = 0;
  } else if (found) {
    step_ = TableStep::Avoid;
    command_speed_ = timed_v >= 0 ? timed_v : found_look >= look ? speed_ : slow;
  } else {
    // No free region: follow the longest clear heading slowly, or stop and keep looking.
    // A long formation (a diamond's rear a wall's breadth from the arena's
    // edge) can have most of a region's length clear ahead, and nothing
    // else: in the deep recovery, with no way back either, it drives on a
    // segment's length or more. Where it can back out, it does (a dead
    // end's way out lies behind).
    // The back-out is tested only when that is all that decides.
    auto drives_on = [&] {
      return best_len > 0.5 * region_length_ ||
             (recovering_deep_ && best_len > params_.segment && back_out_clear(at) <= 0);
    };
    step_ = TableStep::LookForFreeRegion;
    command_speed_ = threatened ? (best_len > 0 ? flee : 0.0) : (drives_on() ? slow : 0.0);
  }
}

void FreeRegionPlanner::avoid(const Situation& at, PlannerView& view) {
  steer_heading_ = desired_with_repulsion(at.in, chosen_);
  // The push turns the formation about the leader, and its rear swings the
  // other way, toward what the front is pushed from: it is taken only where
  // the pushed heading's swept path (and the followers' prediction) stays as
  // clear as the chosen one's. Taking it anew needs the switch region's
  // margin, keeping it the region's (hysteresis: else it flips every scan).
  const bool pushed = steer_heading_ != chosen_ && command_speed_ > 0 && !rotating_;
  if (pushed) {
    const double v = command_speed_, look = at.look;
    // A heading found clear over the whole look-ahead at this speed (held or
    // new) is clear for the region over all of it.
    const double bar =
        verified_.length >= look && verified_.speed == v
            ? look
            : verdict({&region_, v}, at.in.leader, chosen_, look, look, at.memory, false);
    const FreeRegion* held = push_held_ ? &region_ : &switch_region_;
    push_held_ =
        verdict({held, v}, at.in.leader, steer_heading_, look, look, at.memory, false) >= bar;
    if (!push_held_) steer_heading_ = chosen_;
  } else {
    push_held_ = false;
  }
  view.chosen_heading = chosen_;
  if (at.in.overlays) {
    const double v = command_speed_ > 0 ? command_speed_ : params_.slow_factor * speed_;
    clear_length({&region_, v}, at.in.leader, chosen_, at.look, at.memory, &view.swept_region);
  }
}

bool FreeRegionPlanner::reverses_onto_goal(const Situation& at) {
  // A goal the leader has just passed, within kReverseConeDeg of straight
  // behind it, is reached backing along the circle through it, tangent to
  // the leader's heading, where that is quicker than turning round (pi at
  // the in-place rate) and driving back: a line abreast beside a wall cannot
  // turn round at all. As in the back-out, the followers' laws back with the
  // leader, unstably (their steered points are then behind their axles): it
  // ends once one is off its slot by half the epsilon band more than as it
  // began, and is not begun again before the leader has driven on. A chain
  // (a follower of followers only) is not backed: it settles off its slots
  // (a column by a sixth of its spacing a link, under sensor noise).
  const double c = std::cos(at.here.theta), sn = std::sin(at.here.theta);
  const Vec2 d = goal_ - at.here.p;
  const double behind = -(c * d.x() + sn * d.y());
  const double left = -sn * d.x() + c * d.y();
  const double back = params_.slow_factor * speed_;
  if (chained_ || behind <= 0 || back <= 0 ||
      std::atan2(std::abs(left), behind) > kReverseConeDeg * kDeg)
    return false;
  // Curvature of that circle, signed to the left, and the arc's length.
  const double chord2 = behind * behind + left * left;
  const double k = 2 * left / chord2;
  const double chord = std::sqrt(chord2);
  const double arc =
      std::abs(k) < 1e-9 ? chord : 2 * std::asin(0.5 * chord * std::abs(k)) / std::abs(k);
  if (arc / back >= std::numbers::pi / in_place_rate_ + chord / speed_) return false;
  if (!reversing_) {
    if (reverse_cut_) return false;
    reverse_off_slot_ = off_slot_by();
  } else if (off_slot_by() > reverse_off_slot_ + 0.5 * epsilon_) {
    reverse_cut_ = true;
    return false;
  }
  // The arc, in pieces that neither run nor turn further than a swept path's
  // segments: the hull of two placements then covers the piece's sweep.
  // Backing a unit a second along it is eq. (1) with v = -1, w = -k.
  const double turn = std::abs(k) * arc;
  const int n = std::max({1, static_cast<int>(std::ceil(arc / params_.segment)),
                          static_cast<int>(std::ceil(turn / (params_.segment_turn_deg * kDeg)))});
  Pose last = at.here;
  for (int i = 1; i <= n; ++i) {
    const Pose next = integrate_unicycle(at.here, {-1.0, -k}, arc * i / n);
    if (!sweep_ok(region_, last, next, at.memory)) return false;
    last = next;
  }
  reverse_curvature_ = k;
  return true;
}

void FreeRegionPlanner::watch_for_standstill(const Situation& at) {
  // Table 1 found nothing clear and stopped. While something moves, that is
  // waiting for it to pass; with nothing moving, it would wait forever. The
  // recovery then holds everything within reach to the inner regions (as a
  // navigation stack's recovery clears its inflation): the formation may
  // pass nearer than epsilon, never through a body, until it has moved on.
  // Waiting for a mover counts once it has lasted params_.max_wait.
  const bool waited_out = waiting_since_ >= 0 && at.in.time - waiting_since_ >= params_.max_wait;
  const bool stopped =
      command_speed_ == 0 && !rotating_ && (waited_out || !something_moves(at.memory));
  if (!stopped) {
    stopped_since_ = -1;
    return;
  }
  if (stopped_since_ < 0) stopped_since_ = at.in.time;
  if (!recovering_ && at.in.time - stopped_since_ >= params_.recover_after) {
    recovering_ = true;
    ++recoveries_;
    recover_from_ = at.in.leader.p;
    stopped_since_ = -1;
  } else if (recovering_ && !recovering_deep_ && at.memory.motion().tracks().empty() &&
             at.in.time - stopped_since_ >= params_.recover_after) {
    // Still stopped, with nothing tracked in sight: what blocks lies beyond
    // the recovery's reach, where a turn in place swings the region's far
    // corners. The deep recovery holds all of that.
    recovering_deep_ = true;
    stopped_since_ = -1;
  } else if (recovering_deep_ && at.memory.motion().tracks().empty() &&
             at.in.time - stopped_since_ >= params_.recover_after) {
    // Still stopped: no heading forward, no turn in place. A unicycle backs
    // out (the followers' laws, eqs. 2-3, back with it), and decides again
    // from there.
    const double len = back_out_clear(at);
    if (len > 0) {
      backing_out_ = true;
      back_out_from_ = at.in.leader.p;
      back_out_len_ = len;
      back_out_off_slot_ = off_slot_by();
    }
    stopped_since_ = -1;
  }
}

double FreeRegionPlanner::back_out_clear(const Situation& at) const {
  // Straight back is a translation: the hull of the two placements is its sweep.
  const Vec2 back = -heading(at.here.theta);
  for (double d = 0.5 * region_length_; d >= kMinBackOut; d *= 0.5)
    if (sweep_ok(region_, at.here, {at.here.p + d * back, at.here.theta}, at.memory)) return d;
  return 0;
}

}  // namespace formsim
