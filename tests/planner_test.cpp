// Tests of the leader's steering limits and of the free-region planner's
// ways out of tight spots: slowing down when the goal lies inside the turning
// circle, and turning in place when nothing else is free.
#include "formsim/planning/planner.hpp"
#include "formsim/control/formation.hpp"
#include "formsim/generator.hpp"
#include "formsim/registry.hpp"
#include "formsim/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

namespace formsim {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

// Every slot's speed in a steady turn at (v, w): |v e_x + w x r| in the leader's frame.
double fastest_slot(const std::vector<Vec2>& slots, double v, double w) {
  double fastest = 0;
  for (const Vec2& r : slots) fastest = std::max(fastest, Vec2(v - w * r.y(), w * r.x()).norm());
  return fastest;
}

TEST(Steering, NoSlotOutrunsItsShareOfMaxSpeed) {
  const Scene scene = registry::paper_triangle_base();
  const Formation formation(scene.formations[0]);
  const SteeringLimits lim = steering_limits(scene.formations[0].formation, formation);
  for (double v = 0.5; v <= 9.5; v += 0.5)
    for (double side : {1.0, -1.0}) {
      // Above 0.8 max_speed / 1.25 the leader itself is that fast: the bound
      // then grows with v, so that it can still turn.
      const double share = std::max(lim.slot_speed_share * lim.max_speed, 1.25 * v);
      const double w = lim.turn_rate_limit(v, side);
      ASSERT_GT(w, 0) << "v " << v;
      // The bound is tight for some slot (else the turn could be sharper) ...
      const double fastest = fastest_slot(formation.slots(), v, side * w);
      const bool radius_bound = v / w <= lim.min_turn_radius * (1 + 1e-9);
      EXPECT_LE(fastest, share + 1e-9) << "v " << v << " side " << side;
      if (!radius_bound) {
        EXPECT_NEAR(fastest, share, 1e-6) << "v " << v;
      }
      // ... and the turn radius never drops below the floor.
      EXPECT_GE(v / w, lim.min_turn_radius * (1 - 1e-9));
    }
}

TEST(Steering, TurnRateMatchesTheSideOfTheTurn) {
  // A formation wholly on the leader's right: turning left swings it outward,
  // so the left turn must be the gentler one.
  Scene scene = registry::paper_triangle_base();
  scene.formations[0].agents[1].y = scene.formations[0].agents[0].y - 5;
  scene.formations[0].agents[2].y = scene.formations[0].agents[0].y - 25;
  const Formation formation(scene.formations[0]);
  const SteeringLimits lim = steering_limits(scene.formations[0].formation, formation);
  EXPECT_LT(lim.turn_rate_limit(5, 1), lim.turn_rate_limit(5, -1));
  const Command left = steer_towards({{0, 0}, 0, 5, 0}, 90 * kDeg, 5, lim);
  const Command right = steer_towards({{0, 0}, 0, 5, 0}, -90 * kDeg, 5, lim);
  EXPECT_GT(left.w, 0);
  EXPECT_LT(right.w, 0);
  EXPECT_LT(left.w, -right.w);
}

TEST(Steering, InPlaceTurnKeepsTheOuterSlotSlow) {
  const Scene scene = registry::paper_triangle_base();
  const Formation formation(scene.formations[0]);
  const SteeringLimits lim = steering_limits(scene.formations[0].formation, formation);
  // Among movers the outer slot keeps half its share in hand.
  const double among = lim.in_place_turn_rate(true);
  EXPECT_GT(among, 0);
  EXPECT_NEAR(fastest_slot(formation.slots(), 0, among), 0.5 * lim.slot_speed_share * lim.max_speed,
              1e-9);
  // With nothing moving in sight it may use the whole share.
  const double alone = lim.in_place_turn_rate(false);
  EXPECT_NEAR(fastest_slot(formation.slots(), 0, alone), lim.slot_speed_share * lim.max_speed,
              1e-9);
}

// The paper's triangle in a walled field, no obstacles, free_region planner.
Scene walled(double x, double theta_deg, Vec2 goal) {
  Scene s = registry::paper_triangle_base();
  s.time.duration = 120;
  s.bounds = Bounds{0, 0, 240, 220};
  const double c = std::cos(theta_deg * kDeg), sn = std::sin(theta_deg * kDeg);
  const Vec2 lead(x, 110);
  auto place = [&](AgentSpec& a, double bx, double by) {
    a.x = lead.x() + c * bx - sn * by;
    a.y = lead.y() + sn * bx + c * by;
    a.theta_deg = theta_deg;
  };
  s.formations[0].agents[0].x = lead.x();
  s.formations[0].agents[0].y = lead.y();
  s.formations[0].agents[0].theta_deg = theta_deg;
  place(s.formations[0].agents[1], -17.3, 10);
  place(s.formations[0].agents[2], -17.3, -10);
  s.formations[0].leader.goal = goal;
  s.formations[0].leader.planner = "free_region";
  return s;
}

struct Outcome {
  Metrics metrics;
  int turning_in_place = 0;  // steps with v = 0 and w != 0
  int stops = 0;             // times the leader went from driving to standing
};

Outcome run(const Scene& scene) {
  Simulation sim(scene);
  Outcome out;
  bool driving = false;
  while (!sim.finished()) {
    sim.step();
    const AgentFrame& lead = sim.frame().agents.front();
    if (lead.v == 0 && lead.w != 0) ++out.turning_in_place;
    if (lead.v == 0 && driving) ++out.stops;
    driving = lead.v > 0;
  }
  out.metrics = sim.metrics();
  return out;
}

TEST(FreeRegionPlanner, TurnsInPlaceWhenCorneredByAWall) {
  // Facing the right wall 30 units away with the goal behind: a U-turn even at
  // the tightest radius would put the region into the wall, so the leader must
  // stop and swing the formation round first.
  const Outcome o = run(walled(210, 0, Vec2(40, 110)));
  EXPECT_TRUE(o.metrics.reached_goal);
  EXPECT_EQ(o.metrics.contacts, 0);
  EXPECT_GT(o.turning_in_place, 0);
  EXPECT_LT(o.metrics.formation_error_rms, 0.05);
}

TEST(FreeRegionPlanner, ReachesAGoalInsideItsTurningCircle) {
  // The goal 15 units off the leader's left side: steering at it at full speed
  // would orbit it for ever.
  const Outcome o = run(walled(120, 0, Vec2(125, 125)));
  EXPECT_TRUE(o.metrics.reached_goal);
  EXPECT_EQ(o.metrics.contacts, 0);
  ASSERT_TRUE(o.metrics.time_to_goal.has_value());
  EXPECT_LT(*o.metrics.time_to_goal, 30);
}

TEST(FreeRegionPlanner, FinishesATurnInPlaceInsteadOfFlickering) {
  // Among the cluttered scene's posts the leader turns in place; deciding
  // afresh at every scan made it stop and go at 5 Hz (161 stops without the
  // turn commitment, 10 with it, under the oracle sensor model). A turn,
  // once nearly done, is finished.
  Scene scene = registry::shipped("cluttered");
  scene.formations[0].leader.sensor.model = SensorModel::Oracle;
  // The paper's leader, whose command changes at once: under the default
  // rate limits it threads these posts without turning in place.
  scene.formations[0].formation.max_turn_accel_deg = 0;
  scene.formations[0].formation.max_accel = 0;
  const Outcome o = run(scene);
  EXPECT_EQ(o.metrics.contacts, 0);
  EXPECT_TRUE(o.metrics.reached_goal);
  EXPECT_GT(o.turning_in_place, 0);
  EXPECT_LE(o.stops, 25);
}

TEST(FreeRegionPlanner, ATurnInPlaceKeepsItsSide) {
  // In a U-shaped pocket the clear headings lie on both sides, about 90
  // degrees off the goal's direction. Chosen afresh at every scan from the
  // swinging heading, the turn in place went one way, then the other, a
  // dozen times over 20 s; a turn under way keeps its heading while it stays open.
  Simulation sim(registry::pockets_scene(503));
  int reversals = 0, last_side = 0;
  while (!sim.finished()) {
    sim.step();
    const AgentFrame& lead = sim.frame().agents.front();
    if (lead.v != 0 || std::abs(lead.w) < 0.05) continue;
    const int side = lead.w > 0 ? 1 : -1;
    if (last_side != 0 && side != last_side) ++reversals;
    last_side = side;
  }
  EXPECT_TRUE(sim.metrics().reached_goal);
  EXPECT_EQ(sim.metrics().contacts, 0);
  EXPECT_LE(reversals, 2);
}

TEST(FreeRegionPlanner, AWallBehindTheFormationLeavesNewHeadingsOpen) {
  // The paper's followers start 3.2 from the left wall, inside the switch
  // margin of the region's rear corners as soon as the formation turns: that
  // wall once blocked every new heading and held the leader at half speed
  // for its first second. A shape the margin already meets is held only to
  // the touch margin, so the start runs at full speed.
  // (The speed ramps from rest at formation.max_accel, then holds.)
  const Scene scene = registry::shipped("paper");
  const double speed = scene.formations[0].leader.speed;
  Simulation sim(scene);
  while (sim.frame().time < 3.0) {
    sim.step();
    const double t = sim.frame().time;
    ASSERT_NEAR(sim.frame().agents.front().v,
                std::min(speed, leader_accel(scene.formations[0].formation, false) * t), 1e-9)
        << "at t = " << t;
    ASSERT_NE(sim.frame().planners.front().step, TableStep::LookForFreeRegion)
        << "at t = " << sim.frame().time;
  }
}

}  // namespace
TEST(FreeRegionPlanner, DrawingAidsOffChangeNothingButTheView) {
  // A headless run skips the overlays (SimOptions::overlays): the planner's
  // decisions, and so every pose, must be the same bit for bit, and the view
  // must hold none of the regions, points or sweeps.
  for (const char* name : {"paper", "moving-crossing"}) {
    const Scene scene = registry::shipped(name);
    Simulation drawn(scene), headless(scene, SimOptions{{}, false});
    bool any_drawn = false, any_sweep = false;
    while (!drawn.finished()) {
      drawn.step();
      headless.step();
      const Frame &a = drawn.frame(), &b = headless.frame();
      ASSERT_EQ(a.agents.size(), b.agents.size());
      for (std::size_t i = 0; i < a.agents.size(); ++i) {
        ASSERT_EQ(a.agents[i].p.x(), b.agents[i].p.x()) << name << " step " << a.step;
        ASSERT_EQ(a.agents[i].p.y(), b.agents[i].p.y()) << name << " step " << a.step;
        ASSERT_EQ(a.agents[i].theta, b.agents[i].theta) << name << " step " << a.step;
      }
      ASSERT_EQ(a.planners.front().step, b.planners.front().step);
      EXPECT_TRUE(
          b.planners.front().free_region.empty() && b.planners.front().swept_region.empty() &&
          b.planners.front().sensed_points.empty() && b.planners.front().moving_sweeps.empty());
      any_drawn = any_drawn || (!a.planners.front().free_region.empty() &&
                                !a.planners.front().swept_region.empty() &&
                                !a.planners.front().sensed_points.empty());
      any_sweep = any_sweep || !a.planners.front().moving_sweeps.empty();
    }
    EXPECT_TRUE(headless.finished());
    EXPECT_TRUE(any_drawn) << name;
    if (std::string(name) == "moving-crossing") {
      EXPECT_TRUE(any_sweep);
    }
  }
}

}  // namespace formsim

namespace formsim {
namespace {
// The farthest a follower strays from its slot (leader frame) while the
// leader, from rest on the slots, turns one way a quarter turn and back the
// other way a half turn at its steering limits, then drives on for 3 s.
double hardest_turn_swing(const Scene& scene) {
  const Formation formation(scene.formations[0]);
  const SteeringLimits lim = steering_limits(scene.formations[0].formation, formation);
  const std::vector<Vec2>& slots = formation.slots();
  const double v = scene.formations[0].leader.speed, dt = scene.time.dt;
  double worst = 0;
  for (double side : {1.0, -1.0}) {
    std::vector<UnicycleState> s(slots.size());
    for (std::size_t i = 0; i < slots.size(); ++i) s[i].p = slots[i];
    std::vector<char> saturated(slots.size());
    double turned = 0, t_straight = 0;
    int phase = 0;
    while (phase < 3) {
      double w = 0;
      if (phase < 2) {
        const double dir = phase == 0 ? side : -side;
        w = dir * lim.turn_rate_limit(v, dir);
        turned += std::abs(w) * dt;
        if (turned >= (phase == 0 ? 0.5 : 1.0) * std::numbers::pi) {
          ++phase;
          turned = 0;
        }
      } else if ((t_straight += dt) >= 3.0) {
        phase = 3;
      }
      s[0].v = v;
      s[0].w = w;
      formation.command_followers(s, saturated);
      for (UnicycleState& a : s) {
        const Pose p = integrate_unicycle({a.p, a.theta}, {a.v, a.w}, dt);
        a.p = p.p;
        a.theta = p.theta;
      }
      const double c = std::cos(s[0].theta), sn = std::sin(s[0].theta);
      for (std::size_t i = 1; i < s.size(); ++i) {
        const Vec2 d = s[i].p - s[0].p;
        worst = std::max(worst,
                         (Vec2(c * d.x() + sn * d.y(), -sn * d.x() + c * d.y()) - slots[i]).norm());
      }
    }
  }
  return worst;
}
}  // namespace

// docs/design.md §4.8: followers of the leader itself swing in its hardest
// turns by less than the epsilon band, and so does a column whose followers
// keep their bearings in the leader's frame (formation.chain_bearing:
// formation); with each bearing to its own leader's heading (eq. 2 as
// written), the column's tail swings far beyond it.
TEST(FollowerSwing, WithinEpsilonUnlessAChainKeepsEachLeadersBearing) {
  for (const char* name : {"paper", "formation-wedge", "formation-diamond"}) {
    const Scene scene = registry::shipped(name);
    const double swing = hardest_turn_swing(scene);
    EXPECT_GT(swing, 0.5) << name;
    EXPECT_LT(swing, scene.formations[0].formation.epsilon) << name;
  }
  Scene column = registry::shipped("formation-column");
  const double eps = column.formations[0].formation.epsilon;
  EXPECT_LT(hardest_turn_swing(column), eps);  // 1.96
  column.formations[0].formation.chain_bearing = ChainBearing::Leader;
  EXPECT_GT(hardest_turn_swing(column), 3 * eps);  // 14.8
}

}  // namespace formsim
