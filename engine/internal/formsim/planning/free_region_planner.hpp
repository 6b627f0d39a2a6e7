// The paper's planner (Section 3, Table 1): the leader looks for a heading
// along which the whole formation's free region stays clear of what it has
// sensed, and leads the followers through it.
//
// Table 1 as explicit states, decided at every sensor update:
//   Detect            no known obstacle meets the free region swept along the
//                     goal direction: keep moving in formation;
//   LookForFreeRegion no candidate heading is clear: slow down, widen the
//                     search, follow the boundary (the longest clear heading),
//                     or stop and keep looking;
//   Avoid             steer along the clear heading of smallest deviation;
//   GoToDestination   the goal direction has stayed clear for a while
//                     (hysteresis): turn back toward the goal.
// `leader_only` is the same planner with the free region shrunk to the
// leader's own disk plus epsilon (the paper's Figure 5).
#pragma once

#include "formsim/planning/free_region.hpp"
#include "formsim/planning/planner.hpp"
#include "formsim/planning/route.hpp"

#include <array>
#include <cstdint>
#include <optional>

namespace formsim {

struct FreeRegionParams {
  double horizon = 6.0;            // s: look-ahead L = speed * horizon + region length
  double heading_step_deg = 5;     // candidate spacing
  double max_deviation_deg = 180;  // widest search
  double hold_time = 1.0;          // s the goal direction must stay clear to return
  double segment = 6.0;            // path sampling for the swept region, scene units
  double segment_turn_deg = 6.0;   // ... and the most one segment of it turns
  double slow_factor = 0.5;        // speed while following the boundary
  double commit_turn_deg = 30;  // a turn in place this close to its end is finished (25 flickers)
  double repulsion_gain = 2.0;  // potential field, measured to the free region
  double recover_after = 3.0;   // s stopped with nothing clear (and nothing moving) before recovery
  double max_wait = 5.0;        // s waiting for a mover to pass before going round it
};

class FreeRegionPlanner : public Planner {
 public:
  FreeRegionPlanner(const Scene& scene, const FormationEntry& f, const Formation& formation,
                    bool leader_only, FreeRegionParams params = {});
  bool uses_sensor() const override { return true; }
  Command plan(const PlannerInput& in, PlannerView& view) override;
  const std::vector<Vec2>* reshape_target() const override {
    return reshaped_.empty() ? nullptr : &reshaped_;
  }
  double reshape() const override { return beta_; }
  double reshape_rate() const override { return beta_rate_; }
  // formation.reshape: the slots the formation reshapes to (shrunk to
  // min_spacing, or a column min_spacing apart behind the leader).
  static std::vector<Vec2> reshaped_slots(const FormationSpec& f, const std::vector<Vec2>& slots);

  const FreeRegion& region() const { return region_; }
  // Length along heading `psi` from `from` that the swept free region stays clear,
  // following the leader's own steering law (so the formation's swing in the
  // turn is part of the sweep). Returns `length` when wholly clear.
  double clear_length(const UnicycleState& from, double psi, double length,
                      const ObstacleMemory& memory, std::vector<Vec2>* footprint) const;

 private:
  // What blocked a candidate's path at the last decision: the segment, and
  // the known shape that met its sweep (both tested first the next time).
  struct Witness {
    int segment = -1;
    int shape = -1;
  };
  // What a swept path is tested with: the outer region its sweep must keep
  // clear, and the speed it is driven at (which sets the turn rate).
  struct SweepSpec {
    const FreeRegion* region;
    double speed;
  };
  // One decision's givens, the same for all of Table 1's steps.
  struct Situation {
    const PlannerInput& in;
    const ObstacleMemory& memory;
    Pose here;
    double goal_dir = 0;
    double look = 0;  // look-ahead L
  };

  void decide(const PlannerInput& in, PlannerView& view);
  // The slots blended `beta` of the way to the reshaped ones.
  std::vector<Vec2> slots_at(double beta) const;
  // The regions about slots_at(beta) (and eq. (7)'s threshold).
  void build_regions(double beta);
  // Eq. (7)'s threshold for region r: the radius of its cells' circles.
  double eq7_threshold(const FreeRegion& r) const;
  // Table 1, one function a step. Step 1: is the goal direction's swept
  // region clear?
  bool detect(const Situation& at);
  // Step 2: the clear heading of smallest deviation, at shorter look-aheads
  // and lower speed when none is clear; else a turn in place, or else the
  // boundary (the heading clear the longest).
  void look_for_free_region(const Situation& at);
  // Step 3: steer along the chosen heading, with the potential field.
  void avoid(const Situation& at, PlannerView& view);
  // Step 4: turn back toward the goal, slower (or in place) when the goal
  // lies inside the turning circle.
  void go_to_destination(const Situation& at);
  // Step 4 backwards: is the goal just behind, nearer backing than turning
  // round would make it, with the region's way back clear?
  bool reverses_onto_goal(const Situation& at);
  // The last part of a turn in place is finished before anything else is chosen.
  bool finishing_turn(const Situation& at, bool was_rotating) const;
  // Is heading psi clear over `length` at `speed`? A heading not yet `held`
  // must clear the switch region (hysteresis).
  bool heading_clear(const Situation& at, double psi, double length, bool held, double speed,
                     Witness* hint = nullptr) const;
  // The exact test's holds at the decision's pose: which known shapes the
  // region grazes already, and the inner region each is held to instead.
  // Shapes `touching` meets count as grazed (the touch region; in recovery a wider one).
  void hold_shapes(const Pose& here, const ObstacleMemory& memory, const FreeRegion& touching);
  // formation.reshape: how far to reshape (0: whole, 1: reshaped).
  void choose_reshape(const Situation& at);
  // Moves the commanded blend toward the chosen one, one step of dt.
  void ramp_reshape(double dt);
  // Starts the recovery when Table 1 has stood still too long.
  void watch_for_standstill(const Situation& at);
  // How far straight back the region's sweep (with this decision's holds)
  // stays clear, up to half the region's length; 0 below kMinBackOut.
  double back_out_clear(const Situation& at) const;
  double clear_length(const SweepSpec& spec, const UnicycleState& from, double psi, double length,
                      const ObstacleMemory& memory, std::vector<Vec2>* footprint) const;
  // `hint`, when given, names the segment that blocked this candidate last
  // time (-1: none), and the shape that blocked it: tested first when only
  // a yes-or-no verdict is wanted (not `measure`); it is updated on return.
  double sweep_path(const SweepSpec& spec, const UnicycleState& from, double psi, double length,
                    const ObstacleMemory& memory, std::vector<Vec2>* left, std::vector<Vec2>* right,
                    Pose* end_pose, bool measure, Witness* hint = nullptr) const;
  // Does steering at the goal at speed v pass within its tolerance?
  bool goal_reachable(const UnicycleState& from, double v) const;
  // Can the region swing about the leader from `from` to heading psi?
  bool rotation_clear(const Pose& from, double psi, const ObstacleMemory& memory) const;
  bool has_exit(const SweepSpec& spec, const Pose& end, double exit_len,
                const ObstacleMemory& memory) const;
  // Clear length of a candidate over `look`, just under `look` when its end is a
  // trap: no way out reaching as far as `full_look` would, plus a turn. Without
  // `measure` a blocked candidate gets some length under `look`, not the exact one.
  double verdict(const SweepSpec& spec, const UnicycleState& from, double psi, double look,
                 double full_look, const ObstacleMemory& memory, bool measure,
                 Witness* hint = nullptr) const;
  // Followers as they are and will be (follower_prediction.cpp): how far the
  // leader may go toward psi before a follower, driven by its own law
  // (eqs. 2-3) from where it stands, would meet a known shape (its body
  // plus a hair); `length` when none would.
  double followers_clear(const SweepSpec& spec, const UnicycleState& from, double psi,
                         double length, const ObstacleMemory& memory) const;
  // One step of dt of the prediction (predicted_): the leader on command u,
  // the followers by their own laws (eqs. 2-3), each moved by eq. (1).
  void advance_predicted(const Command& u, double dt) const;
  // Does predicted agent i's disk (follower_radius_; 0: not tested), swept
  // from where it was last tested (tested_, then moved on), meet one of the
  // known shapes near_followers_ lists?
  bool predicted_meets_shape(std::size_t i, const ObstacleMemory& memory) const;
  // Before a prediction's tests: each agent last tested where it stands.
  void start_predicted_tests() const;
  // Is any follower farther than `tolerance` from its slot (leader frame)?
  bool off_slot(double tolerance) const;
  double off_slot_by() const;  // the farthest follower's distance from its slot (0: unknown)
  // Is the track of this key told moving (margins::told_moving), or, told
  // so before, is its estimated speed still above a standstill's? Under
  // sensor noise the two standard deviations come and go with the
  // estimate: without the hysteresis a patrol coming up its lane is timed
  // as a disk that stands every few scans.
  bool told_moving(int track_key) const;
  // Keeps the tracks told moving (told_moving_keys_) at each decision.
  void update_told_moving(const ObstacleMemory& memory);
  // The moving tracks within `reach` of c, as disks moving at constant
  // velocity from this decision's time (follower_prediction.cpp). With
  // `timing`, as time_for_movers wants them: every track, those not clearly
  // moving now as disks that stand, each growing with its uncertainty.
  void gather_movers(const Vec2& c, double reach, const ObstacleMemory& memory,
                     bool timing = false) const;
  // Would an agent's disk at p, t seconds ahead, come nearer to mover m than
  // the margin allows (or, already within it, nearer than it started)?
  bool meets_mover(std::size_t agent, std::size_t m, const Vec2& p, double t) const;
  // How much more than the margin the agent keeps from mover m there
  // (negative: nearer); at t = 0 it records the starting gap instead.
  double mover_excess(std::size_t agent, std::size_t m, const Vec2& p, double t) const;
  // Would something moving meet the formation if it stood where it is for
  // the next few seconds? Then stopping to wait is no option.
  bool standing_threatened(const ObstacleMemory& memory) const;
  // leader.speed_for_movers (mover_timing.cpp): the speed along the steered
  // heading at which no agent meets a moving track over the next seconds.
  void time_for_movers(const Situation& at);
  // The moving tracks that could meet the formation within that function's
  // horizon (movers_), the known shapes near it (near_followers_), and what
  // time_clear starts from (follower_radius_, mover_start_gap_): false when
  // no such track moves. With `standing_too`, each moving track is also
  // taken as standing where it is now.
  bool gather_timed(const Situation& at, bool standing_too = false) const;
  // Would the formation, waiting here, stay clear of every moving track
  // over that horizon (false also when none is near)?
  bool waiting_clear(const Situation& at) const;
  // With nothing clear of the movers' swept shapes: is heading psi clear of
  // the map over `length` (held: with the held region's margin), and its
  // crossing timed clear of every mover at one of the speeds tried? That
  // speed, or -1 (mover_timing.cpp). A crossing not held must keep a
  // margin more (hysteresis). `gathered`: the movers are gathered for it
  // (gather_timed), and stay so until a test of the map.
  double timed_crossing(const Situation& at, double psi, double length, bool held, bool& gathered);
  // Which tracks a crossing may be timed against (crossed_tracks_); false
  // when none.
  bool find_crossed(const ObstacleMemory& memory) const;
  // What time_clear finds.
  struct Timing {
    double clear = 0;  // s before the first agent comes too near (the horizon: never)
    // The least excess over the margin (mover_excess) over the horizon;
    // -inf when an agent meets a known shape.
    double score = 0;
  };
  // The formation predicted with the leader steering at steer_heading_, its
  // speed ramped toward v (or, with `turn`, turning in place toward
  // chosen_), against the movers and the known shapes time_for_movers gathered.
  // With `first_only`, it stops where an agent first comes too near (the
  // score is then not the least over the horizon); too near is `slack`
  // nearer than the margin.
  Timing time_clear(double v, bool turn, double horizon, const ObstacleMemory& memory,
                    bool first_only, double slack = 0) const;
  // The witness hint of candidate heading goal + sgn * k steps in search `phase`.
  Witness* hint_for(int phase, int k, double sgn) const;
  // The region `outer` swept from a to b, with the holds of this decision;
  // `shape` as sweep_clear's witness, for the region's own sweep.
  bool sweep_ok(const FreeRegion& outer, const Pose& a, const Pose& b, const ObstacleMemory& memory,
                int* shape = nullptr) const;
  // sweep_ok, remembered within one decision: the candidates' first segments
  // coincide wherever their turn is saturated from the start, and those are
  // most of a search that finds nothing clear.
  bool segment_ok(const FreeRegion& outer, const Pose& a, const Pose& b,
                  const ObstacleMemory& memory, int* shape = nullptr) const;
  // No known shape within reach of any path of `length` from c.
  bool nothing_near(const Vec2& c, double length, const ObstacleMemory& memory) const;
  double desired_with_repulsion(const PlannerInput& in, double psi) const;
  // turn_rates(limits_, v), remembered: the planner steers and sweeps at a few
  // speeds, and each costs a square root per hull corner and side.
  TurnRates rates_at(double v) const;

  bool leader_only_;
  const Formation& formation_;
  bool chained_ = false;          // some follower follows followers only (a chain)
  bool predict_ = true;           // leader.predict_followers
  bool predict_movers_ = false;   // leader.predict_movers
  bool speed_for_movers_ = true;  // leader.speed_for_movers
  FreeRegionParams params_;
  std::vector<Vec2> slots_;  // leader frame, at scale 1
  FreeRegion::Shape shape_ = FreeRegion::Shape::Rectangle;
  double hard_grow_ = 0, body_grow_ = 0;
  // formation.reshape: the reshaped slots (empty: rigid), the commanded
  // blend toward them and its rate, the one chosen, the regions' own.
  std::vector<Vec2> reshaped_;
  double beta_ = 0, beta_rate_ = 0, target_beta_ = 0, regions_beta_ = 0;
  bool restore_allowed_ = false;
  double lateral_whole_ = 0, lateral_reshaped_ = 0;
  FreeRegion region_;
  FreeRegion hard_region_;     // bodies plus a third of epsilon
  FreeRegion body_region_;     // bodies plus a hair
  FreeRegion touch_region_;    // the free region plus a touching margin
  FreeRegion switch_region_;   // what a heading not yet held must clear
  FreeRegion recover_region_;  // in recovery, the shapes it meets are held
  FreeRegion deep_region_;     // in a deep recovery, the same
  double deep_reach_ = 0;      // how far beyond the free region that reaches
  // Known shapes the free region grazes at the decision's pose, and which of
  // them are held to the hard or the body region instead (see decide()).
  std::vector<const b2Fixture*> near_, hold_hard_, hold_body_, hold_disks_;
  std::vector<const b2Fixture*> scratch_hard_, scratch_body_, scratch_disks_;
  // Each agent's disk plus a hair, at its slot (leader frame).
  std::vector<FreeRegion> slot_disks_;
  // Shapes the switch region meets here, and those of them the touch region
  // does not (held to the touch region when switching heading).
  std::vector<const b2Fixture*> near_switch_, switch_band_;
  // clear_length's flanks of the drawn footprint, kept to reuse their storage.
  mutable std::vector<Vec2> left_, right_;
  // One swept path's tested segments: each from the previous one's end (or
  // the start) to `end`. A straight run (`straight`) starts at `base` and
  // goes `rest` further; `clear_before` is the length known clear before it.
  struct Segment {
    Pose end, base;
    double clear_before = 0, rest = 0;
    bool record = true, straight = false;
  };
  mutable std::vector<Segment> segments_;
  // Per candidate (search phase, deviation k, side): the segment and the
  // shape that blocked it at the last decision (sweep_path's hint).
  static constexpr int kPhases = 4;
  mutable std::vector<Witness> hints_;
  // has_exit's witness hints, one per exit heading.
  static constexpr std::size_t kExitHeadings = 13;
  mutable std::array<Witness, kExitHeadings> exit_hints_{};
  // The exit heading that found the last way out, tried first by the next
  // has_exit (the answer is whether any heading is clear, so the order is free).
  mutable std::size_t exit_first_ = 0;
  RegionTest test_;
  double paper_threshold_;
  double paper_switch_threshold_;  // what a heading not yet held must clear
  Eq7Test eq7_;                    // eq. (7) at the decision's pose (paper test)
  double region_length_;
  double reach_ = 0;  // farthest point of any tested region from the leader
  double grow_;
  double epsilon_;
  Vec2 goal_;
  double speed_;
  double tolerance_;
  SteeringLimits limits_;
  // The turn rate in place at the last decision (faster with nothing
  // tracked in sight): plan() turns at it and the predictions assume it.
  double in_place_rate_ = 0;
  // formation.max_turn_accel_deg (rad/s^2), 0 without: the swept paths ramp
  // the turn rate as the leader's command does.
  double turn_accel_ = 0;
  // leader.nearer_heading_deg (rad), 0 without.
  double nearer_heading_ = 0;
  double accel_ = 0;  // formation.max_accel, as turn_accel_
  struct RatesAt {
    double v = -1;
    TurnRates rates;
  };
  mutable std::array<RatesAt, 3> rates_cache_{};
  mutable std::size_t rates_next_ = 0;
  // heading_clear's last answers in the decision numbered `decision`.
  struct HeadingAnswer {
    std::uint64_t decision = 0;
    const FreeRegion* region = nullptr;
    double speed = 0, psi = 0, length = 0;
    bool clear = false;
  };
  mutable std::array<HeadingAnswer, 2> heading_answers_{};
  mutable std::size_t heading_next_ = 0;
  std::uint64_t decision_ = 0;  // decisions so far (the one under way, while deciding_)
  // nothing_near's last answers, with the memory state they hold for.
  struct NearAnswer {
    const ObstacleMemory* memory = nullptr;
    std::uint64_t version = 0;
    Vec2 c{0, 0};
    double length = -1;
    bool nothing = false;
  };
  mutable std::array<NearAnswer, 2> near_answers_{};
  mutable std::size_t near_next_ = 0;
  // segment_ok's answers in the decision under way (deciding_; cleared at
  // its start, as the holds they depend on are set anew).
  struct SegmentAnswer {
    const FreeRegion* region = nullptr;
    Pose a, b;
    bool ok = false;
  };
  static constexpr std::size_t kSegmentAnswers = 16;
  mutable std::array<SegmentAnswer, kSegmentAnswers> segment_answers_{};
  mutable std::size_t segment_count_ = 0, segment_next_ = 0;
  bool deciding_ = false;
  // While timed_crossing tests the map: per track, whether its sweep is
  // left out (the crossing is timed against it instead).
  mutable bool map_only_ = false;
  mutable std::vector<char> crossed_tracks_;
  const std::vector<char>* crossed() const { return map_only_ ? &crossed_tracks_ : nullptr; }

  // The route layer (leader.route: grid), whose waypoints stand in for the goal.
  std::optional<Route> route_;

  TableStep step_ = TableStep::Detect;
  double chosen_ = 0;  // heading being followed, world frame
  double command_speed_ = 0;
  double timed_speed_ = -1;   // time_for_movers' speed (-1: command_speed_ stands)
  bool escaping_ = false;     // time_for_movers drives out of a mover's way
  bool escape_back_ = false;  // ... backing straight
  double escape_heading_ = 0;
  double held_speed_ = -1;  // time_for_movers' speed when nothing was clear (-1: none)
  double goal_clear_since_ = -1;
  bool avoiding_ = false;
  bool rotating_ = false;       // turning in place toward chosen_
  bool rotation_held_ = false;  // it was at the start of this decision
  bool crossing_ = false;       // chosen_ is a timed crossing (timed_crossing)
  bool crossing_held_ = false;  // it was at the start of this decision
  double stopped_since_ = -1;   // stopped with nothing clear since then (-1: moving)
  double waiting_since_ = -1;   // waiting for a mover to pass since then (-1: not)
  bool recovering_ = false;
  // Still stopped a recover_after into the recovery: all the region could
  // swing over in a turn in place is held (watch_for_standstill).
  bool recovering_deep_ = false;
  // The keys of the tracks told moving (told_moving), sorted, and the next
  // decision's being gathered.
  std::vector<int> told_moving_keys_, told_moving_next_;
  // Still stopped a recover_after into the deep recovery: the leader backs
  // out straight, slowly, back_out_len_ from back_out_from_ (plan()).
  bool backing_out_ = false;
  Vec2 back_out_from_{0, 0};
  double back_out_len_ = 0;
  double back_out_off_slot_ = 0;  // off_slot_by() as it began
  // Backing onto a goal just behind, along a circle of this curvature
  // (reverses_onto_goal); cut short by the followers, not again until the
  // leader has driven on.
  bool reversing_ = false;
  double reverse_curvature_ = 0;
  double reverse_off_slot_ = 0;  // off_slot_by() as it began
  bool reverse_cut_ = false;
  Vec2 recover_from_{0, 0};
  int recoveries_ = 0;
  double steer_heading_ = 0;  // chosen_ with the repulsion applied
  bool push_held_ = false;    // the repulsion's push was taken at the last decision
  // This decision's test that found chosen_ clear over `length` at `speed`
  // (length 0: none), which the push's gate reuses instead of testing again.
  struct Verified {
    double length = 0, speed = 0;
  } verified_;
  // The agents at this decision (PlannerInput::agents), and followers_clear's
  // scratch copy of them.
  const std::vector<UnicycleState>* agents_ = nullptr;
  mutable std::vector<UnicycleState> predicted_;
  mutable std::vector<char> predicted_saturated_;
  mutable std::vector<float> follower_radius_;
  mutable std::vector<Vec2> tested_;
  mutable std::vector<int> near_followers_;  // the known shapes within their reach
  // Per predicted agent, those of near_followers_ whose boxes lie within
  // `reach` of `at`: its disk's tests read them while the disk stays inside.
  struct NearAgent {
    Vec2 at{0, 0};
    double reach = -1;  // none gathered
    std::vector<int> shapes;
  };
  mutable std::vector<NearAgent> near_agents_;
  // What moves near the formation at this decision, in space and time: the
  // swept shapes forget when a body is where, which a body crossing behind
  // the leader needs (docs/design.md §4.8).
  struct Mover {
    Vec2 c{0, 0};  // centre at decision time
    Vec2 v{0, 0};
    double r = 0;  // enclosing radius
    // The disk grows by grow0 + grow_rate * t over time t ahead (the timing's
    // uncertainty; 0 for followers_clear).
    double grow0 = 0, grow_rate = 0;
    // Its speed along v may be this much more or less (a segment of
    // centres, not one).
    double spread = 0;
  };
  // Where mover o's centre may be t seconds on, nearest p.
  static Vec2 nearest_centre(const Mover& o, const Vec2& p, double t);
  double now_ = 0;  // this decision's time
  mutable std::vector<Mover> movers_;
  mutable std::vector<double> mover_start_gap_;  // agent-major: gap at t = 0 to each mover
};

// Inline: every swept path and every steering command asks.
inline TurnRates FreeRegionPlanner::rates_at(double v) const {
  for (const RatesAt& r : rates_cache_)
    if (r.v == v) return r.rates;
  RatesAt& slot = rates_cache_[rates_next_];
  rates_next_ = (rates_next_ + 1) % rates_cache_.size();
  slot = {v, turn_rates(limits_, v)};
  return slot.rates;
}

}  // namespace formsim
