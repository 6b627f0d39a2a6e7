// The planner's swept look-ahead places its poses along a saturated turn in
// closed form (one arc of eq. 1 per stretch of constant turn rate). Here the
// drawn footprint is checked against the steering law integrated finely.
#include "formsim/control/formation.hpp"
#include "formsim/physics/world.hpp"
#include "formsim/planning/free_region_planner.hpp"
#include "formsim/registry.hpp"
#include "formsim/sensing/obstacle_memory.hpp"
#include "formsim/sensing/range_sensor.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace formsim {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

// Eq. (1) by the midpoint rule in steps of h: no closed form anywhere.
Pose integrate_finely(Pose pose, const Command& u, double dt) {
  const int n = 400;
  const double h = dt / n;
  for (int i = 0; i < n; ++i) {
    const double mid = pose.theta + 0.5 * h * u.w;
    pose.p += h * u.v * Vec2(std::cos(mid), std::sin(mid));
    pose.theta += h * u.w;
  }
  return pose;
}

// The footprint the planner should draw with nothing in the way: the region's
// flanks at the start, at every segment's end in the turn and at the end,
// with the steering law applied every 0.2 s (its turn rate ramped from the
// leader's own by at most `turn_accel` rad/s^2, when given).
std::vector<Vec2> reference_footprint(const Scene& scene, const Formation& formation,
                                      const FreeRegion& region, const UnicycleState& from,
                                      double psi, double length, double turn_accel = 0) {
  const SteeringLimits lim = steering_limits(scene.formations[0].formation, formation);
  const double v = std::clamp(scene.formations[0].leader.speed, 0.0, lim.max_speed);
  const TurnRates rates = turn_rates(lim, v);
  const double dt = 0.2, segment = FreeRegionParams{}.segment;
  const double max_turn = FreeRegionParams{}.segment_turn_deg * kDeg;
  std::vector<Vec2> left, right;
  Pose pose{from.p, from.theta};
  region.append_flanks(pose, left, right);
  UnicycleState s = from;
  double travelled = 0, since = 0, turned = 0, last_w = from.w;
  while (travelled < length && std::abs(wrap_angle(psi - s.theta)) > 1e-3) {
    Command u = steer_towards(s, psi, v, rates, lim.heading_gain);
    if (turn_accel > 0) u.w = std::clamp(u.w, last_w - turn_accel * dt, last_w + turn_accel * dt);
    last_w = u.w;
    pose = integrate_finely(pose, u, dt);
    s.theta = pose.theta;
    travelled += u.v * dt;
    since += u.v * dt;
    turned += std::abs(u.w) * dt;
    // A segment ends after `segment` of travel or `segment_turn_deg` of turn.
    if (since >= segment || turned >= max_turn || travelled >= length) {
      region.append_flanks(pose, left, right);
      since = turned = 0;
    }
  }
  // The turn's end, when the turn ended between segments' ends.
  if (since > 0 && travelled < length) region.append_flanks(pose, left, right);
  if (travelled < length)
    region.append_flanks({pose.p + (length - travelled) * heading(pose.theta), pose.theta}, left,
                         right);
  left.insert(left.end(), right.rbegin(), right.rend());
  return left;
}

TEST(SweepPath, TurnFootprintMatchesFineIntegration) {
  Scene scene = registry::paper_triangle_base();
  scene.formations[0].formation.max_turn_accel_deg = 0;  // the turn at once
  const Formation formation(scene.formations[0]);
  const FreeRegionPlanner planner(scene, scene.formations[0], formation, false);
  const ObstacleMemory empty(0, 0);
  const UnicycleState from{{50, 80}, 10 * kDeg, 0, 0};
  for (double turn : {0.0, 4.0, 30.0, -75.0, 120.0, -175.0}) {
    const double psi = from.theta + turn * kDeg;
    std::vector<Vec2> drawn;
    EXPECT_EQ(planner.clear_length(from, psi, 60, empty, &drawn), 60);
    const std::vector<Vec2> ref =
        reference_footprint(scene, formation, planner.region(), from, psi, 60);
    ASSERT_EQ(drawn.size(), ref.size()) << "turn " << turn;
    // A large turn takes several segments, so there is a saturated arc to check.
    if (std::abs(turn) >= 30) {
      EXPECT_GE(drawn.size(), 4 * 4u);
    }
    for (std::size_t i = 0; i < ref.size(); ++i)
      EXPECT_LT((drawn[i] - ref[i]).norm(), 1e-6) << "turn " << turn << " point " << i;
  }
}

TEST(SweepPath, UnderATurnAccelerationLimitTheRateRampsFromTheLeaders) {
  // formation.max_turn_accel_deg: the path starts turning at the leader's
  // own rate (here 6 deg/s the other way) and changes it by at most 20
  // deg/s each second, as the leader's command will.
  Scene scene = registry::paper_triangle_base();
  scene.formations[0].formation.max_turn_accel_deg = 20;
  const Formation formation(scene.formations[0]);
  const FreeRegionPlanner planner(scene, scene.formations[0], formation, false);
  Scene plain_scene = registry::paper_triangle_base();
  plain_scene.formations[0].formation.max_turn_accel_deg = 0;
  const FreeRegionPlanner plain(plain_scene, plain_scene.formations[0], formation, false);
  const ObstacleMemory empty(0, 0);
  const UnicycleState from{{50, 80}, 10 * kDeg, 5, -6 * kDeg};
  for (double turn : {30.0, -75.0, 120.0}) {
    const double psi = from.theta + turn * kDeg;
    std::vector<Vec2> drawn, unlimited;
    EXPECT_EQ(planner.clear_length(from, psi, 60, empty, &drawn), 60);
    plain.clear_length(from, psi, 60, empty, &unlimited);
    const std::vector<Vec2> ref =
        reference_footprint(scene, formation, planner.region(), from, psi, 60, 20 * kDeg);
    ASSERT_EQ(drawn.size(), ref.size()) << "turn " << turn;
    double apart = 0;
    for (std::size_t i = 0; i < ref.size(); ++i) {
      EXPECT_LT((drawn[i] - ref[i]).norm(), 1e-6) << "turn " << turn << " point " << i;
      if (i < unlimited.size()) apart = std::max(apart, (drawn[i] - unlimited[i]).norm());
    }
    EXPECT_GT(apart, 0.1) << "turn " << turn;  // the ramp is not the instant turn
  }
}

// A measured length is one the tests found clear. A path that turns a few
// degrees, within a segment's travel, then runs straight: its straight run
// is measured by halving from the end of the turn, which holds only once
// the turn itself is tested. With a wall just beyond the region's front, a
// length counting the untested turn reaches past the wall, and a formation
// following the boundary on it drives into the wall.
TEST(SweepPath, AMeasuredLengthEndsBeforeAWallMetInTheTurn) {
  Scene scene = registry::paper_triangle_base();
  scene.formations[0].leader.speed = 2.5;  // the turn ends within a segment's travel
  const Formation formation(scene.formations[0]);
  const FreeRegionPlanner planner(scene, scene.formations[0], formation, false);
  const UnicycleState from{{50, 80}, 0, 2.5, 0};
  std::vector<Vec2> outline;
  planner.region().outline({from.p, from.theta}, outline);
  double front = 0;
  for (const Vec2& q : outline) front = std::max(front, q.x());
  for (double gap : {1.0, 2.0, 3.0, 20.0}) {
    Obstacle wall;
    wall.kind = Obstacle::Kind::Box;
    wall.center = {front + gap + 2, 80};
    wall.size = {4, 120};
    Scene walled = scene;
    walled.obstacles = {wall};
    const PhysicsWorld world(walled);
    ObstacleMemory memory(1, 4);
    RangeSensor sensor(walled.formations[0].leader.sensor, walled.time.dt);
    std::vector<Vec2> scan;
    sensor.scan(world, {from.p, from.theta}, memory, scan);
    ASSERT_GT(memory.known_shapes(), 0);
    for (double turn : {2.0, -3.0, 4.0}) {
      const double len = planner.clear_length(from, turn * kDeg, 60, memory, nullptr);
      EXPECT_LE(len, gap + 0.05) << "gap " << gap << " turn " << turn;
      if (gap > 10) {
        EXPECT_GT(len, gap - 2) << "turn " << turn;  // and no shorter than halving finds
      }
    }
  }
}

TEST(SweepPath, AnOpenWayIsAskedAgainOnceTheMemoryLearnsAShape) {
  // The planner keeps its answers to "is anything within reach?" for the
  // decision's many paths; a shape the sensor recognises must void them.
  const Scene scene = registry::shipped("paper");
  const Formation formation(scene.formations[0]);
  const FreeRegionPlanner planner(scene, scene.formations[0], formation, false);
  const PhysicsWorld world(scene);
  ObstacleMemory memory(static_cast<int>(scene.obstacles.size()), 4);
  const UnicycleState from{{50, 110}, 0, 0, 0};
  // Nothing known yet: the way to gate 1 (x = 80) is open.
  EXPECT_EQ(planner.clear_length(from, 0, 60, memory, nullptr), 60);
  RangeSensor sensor(scene.formations[0].leader.sensor, scene.time.dt);
  std::vector<Vec2> scan;
  sensor.scan(world, {from.p, from.theta}, memory, scan);
  ASSERT_GT(memory.known_shapes(), 0);
  EXPECT_LT(planner.clear_length(from, 0, 60, memory, nullptr), 40);
}

}  // namespace
}  // namespace formsim
