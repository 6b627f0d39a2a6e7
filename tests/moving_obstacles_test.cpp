// Moving obstacles: the motion's kinematics, the kinematic bodies
// that follow it, the contacts they make, the loader and the saver, and the
// leader's velocity estimate from its scans.
#include "formsim/generator.hpp"
#include "formsim/physics/world.hpp"
#include "formsim/registry.hpp"
#include "formsim/scene/obstacle_motion.hpp"
#include "formsim/scene/scene_io.hpp"
#include "formsim/sensing/obstacle_memory.hpp"
#include "formsim/sensing/range_sensor.hpp"
#include "formsim/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace formsim {
namespace {

Obstacle moving_circle(Vec2 c, double r, ObstacleMotion m) {
  return {Obstacle::Kind::Circle, c, r, Vec2::Zero(), 0, {}, m};
}

ObstacleMotion velocity(Vec2 v) {
  ObstacleMotion m;
  m.kind = ObstacleMotion::Kind::Velocity;
  m.velocity = v;
  return m;
}

ObstacleMotion waypoints(std::vector<Vec2> w, double speed, bool loop) {
  ObstacleMotion m;
  m.kind = ObstacleMotion::Kind::Waypoints;
  m.waypoints = std::move(w);
  m.speed = speed;
  m.loop = loop;
  return m;
}

void expect_near(const Vec2& a, const Vec2& b, double tol) {
  EXPECT_NEAR(a.x(), b.x(), tol);
  EXPECT_NEAR(a.y(), b.y(), tol);
}

TEST(ObstacleMotion, ConstantVelocity) {
  const Obstacle o = moving_circle({10, 10}, 2, velocity({3, -1}));
  expect_near(motion_offset(o, 0), {0, 0}, 0);
  expect_near(motion_offset(o, 2.5), {7.5, -2.5}, 1e-12);
  EXPECT_DOUBLE_EQ(motion_speed(o), std::sqrt(10.0));
}

TEST(ObstacleMotion, WaypointsLoopAndStop) {
  // From (0, 0) to (10, 0) to (10, 10), and back to the start when looping.
  Obstacle o = moving_circle({0, 0}, 1, waypoints({{10, 0}, {10, 10}}, 2, true));
  EXPECT_NEAR(motion_path_length(o), 20 + std::sqrt(200.0), 1e-12);
  expect_near(motion_offset(o, 2.5), {5, 0}, 1e-12);   // on the first leg
  expect_near(motion_offset(o, 7.5), {10, 5}, 1e-12);  // on the second
  const double lap = motion_path_length(o) / 2;
  expect_near(motion_offset(o, lap + 2.5), {5, 0}, 1e-9);  // round again
  o.motion->loop = false;
  expect_near(motion_offset(o, 100), {10, 10}, 1e-12);  // stays at the last waypoint
  // A polygon moves by its vertex mean.
  Obstacle p;
  p.kind = Obstacle::Kind::Polygon;
  p.points = {{0, 0}, {4, 0}, {4, 4}, {0, 4}};
  p.motion = waypoints({{2, 12}}, 1, false);
  expect_near(obstacle_reference(p), {2, 2}, 0);
  expect_near(motion_offset(p, 4), {0, 4}, 1e-12);
}

Scene one_agent_scene() {
  Scene s;
  s.formations[0].agents = {{"A1", Role::Leader, {}, 0, 0, 0, std::nullopt}};
  return s;
}

TEST(MovingObstacles, KinematicBodyFollowsItsPathWithoutDrift) {
  Scene s = one_agent_scene();
  s.obstacles.push_back(moving_circle({50, 50}, 3, waypoints({{80, 50}, {80, 80}}, 4, true)));
  PhysicsWorld w(s);
  std::vector<ObstacleShift> shifts;
  const double dt = 0.01;
  for (int k = 1; k <= 3000; ++k) {
    w.set_command(0, {0, 0});
    w.step(dt, static_cast<std::uint64_t>(k), k * dt);
    if (k % 500 == 0) {
      w.obstacle_shifts(shifts);
      ASSERT_EQ(shifts.size(), 1u);
      EXPECT_EQ(shifts[0].obstacle, 0);
      expect_near(shifts[0].offset, motion_offset(s.obstacles[0], k * dt), 1e-3);
    }
  }
}

TEST(MovingObstacles, ContactsWithAgentsAreCounted) {
  // A disk driven into a standing agent: Box2D reports kinematic-dynamic contacts.
  Scene s = one_agent_scene();
  s.obstacles.push_back(moving_circle({20, 0}, 3, velocity({-5, 0})));
  // And one that crosses a static obstacle: no contact, it passes through.
  Obstacle wall;
  wall.kind = Obstacle::Kind::Box;
  wall.center = Vec2(0, 40);
  wall.size = Vec2(4, 4);
  s.obstacles.push_back(wall);
  s.obstacles.push_back(moving_circle({-20, 40}, 2, velocity({5, 0})));
  PhysicsWorld w(s);
  std::vector<ContactEvent> all;
  for (int k = 1; k <= 600; ++k) {
    w.set_command(0, {0, 0});
    w.step(0.01, static_cast<std::uint64_t>(k), k * 0.01);
    all.insert(all.end(), w.new_contacts().begin(), w.new_contacts().end());
  }
  // It pushes the agent along, which may touch, part and touch again.
  ASSERT_GE(all.size(), 1u);
  for (const ContactEvent& ev : all) {
    EXPECT_EQ(ev.agent, 0);
    EXPECT_EQ(ev.other_kind, ContactEvent::Other::Obstacle);
    EXPECT_EQ(ev.other, 0);
  }
}

TEST(MovingObstacles, LeaderEstimatesTheVelocityFromItsScans) {
  Scene s = one_agent_scene();
  s.obstacles.push_back(moving_circle({30, -10}, 3, velocity({0, 3})));
  PhysicsWorld w(s);
  SensorSpec spec;
  spec.range = 60;
  spec.rays = 180;
  RangeSensor sensor(spec, 0.01, 1);
  ObstacleMemory memory(static_cast<int>(s.obstacles.size()), 0);
  std::vector<Vec2> scan;
  for (int k = 0; k <= 100; ++k) {
    if (k > 0) {
      w.set_command(0, {0, 0});
      w.step(0.01, static_cast<std::uint64_t>(k), k * 0.01);
    }
    if (k % 10 == 0) {
      sensor.scan(w, {Vec2(0, 0), 0.0}, memory, scan);
      memory.update_motion(k * 0.01, Vec2(0, 0), 5.0);
    }
  }
  // A moving body is tracked, not remembered as a static shape.
  EXPECT_TRUE(memory.points().empty());
  ASSERT_EQ(memory.motion().tracks().size(), 1u);
  const auto& t = memory.motion().tracks()[0];
  ASSERT_TRUE(t.moving_known);
  expect_near(t.velocity, {0, 3}, 0.05);
  // The planner sees its predicted sweep: where the disk will be while the
  // leader could reach it, `window` either side of its arrival.
  ASSERT_FALSE(memory.moving_points().empty());
  const Vec2 now(30, -10 + 3 * 1.0);
  const double arrival = now.norm() / (5.0 + std::max(0.0, -Vec2(0, 3).dot(now) / now.norm()));
  const double window = memory.motion().params().window;
  double lowest = 1e9, highest = -1e9;
  for (const Vec2& p : memory.moving_points()) {
    lowest = std::min(lowest, p.y());
    highest = std::max(highest, p.y());
  }
  // The hits are on the disk's near side, within its radius of its centre.
  EXPECT_NEAR(lowest, now.y() + 3 * std::max(0.0, arrival - window), 4.0);
  EXPECT_NEAR(highest, now.y() + 3 * (arrival + window), 4.0);
  EXPECT_GT(highest - lowest, 3 * 2 * window - 1.0);
}

// A scene file up to its obstacles: the obstacle entries start on line 9.
const std::string kHead = R"(version: 1
name: motion
time: {dt: 0.01, duration: 10}
formation: {spacing: 20}
agents:
  - {id: A1, role: leader, pose: [0, 0, 0]}
leader: {goal: [90, 0]}
obstacles:
)";

TEST(MovingObstacles, SceneFileRoundTrips) {
  const std::string text = kHead + R"(  - circle: {center: [40, 30], radius: 3}
    motion: {velocity: [0, -2.5]}
  - box: {center: [60, -30], size: [4, 6]}
    motion: {waypoints: [[60, 30], [70, 30]], speed: 3, loop: true}
  - polygon: {points: [[20, 20], [24, 20], [22, 24]]}
)";
  const Scene s = load_scene_string(text, "motion.yaml").scene;
  ASSERT_EQ(s.obstacles.size(), 3u);
  ASSERT_TRUE(s.obstacles[0].motion);
  EXPECT_EQ(s.obstacles[0].motion->kind, ObstacleMotion::Kind::Velocity);
  expect_near(s.obstacles[0].motion->velocity, {0, -2.5}, 0);
  ASSERT_TRUE(s.obstacles[1].motion);
  EXPECT_EQ(s.obstacles[1].motion->kind, ObstacleMotion::Kind::Waypoints);
  EXPECT_EQ(s.obstacles[1].motion->waypoints.size(), 2u);
  EXPECT_DOUBLE_EQ(s.obstacles[1].motion->speed, 3);
  EXPECT_TRUE(s.obstacles[1].motion->loop);
  EXPECT_FALSE(s.obstacles[2].motion);
  const std::string saved = save_scene_string(s);
  EXPECT_EQ(save_scene_string(load_scene_string(saved, "again.yaml").scene), saved);
}

TEST(MovingObstacles, LoaderNamesTheBadKey) {
  auto key_of = [&](const std::string& entry) {
    try {
      load_scene_string(kHead + entry, "bad.yaml");
    } catch (const SceneError& e) {
      EXPECT_EQ(e.line(), 9) << e.what();
      return e.key_path();
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(
      key_of(
          "  - {circle: {center: [40, 30], radius: 3}, motion: {velocity: [1, 0], loop: true}}\n"),
      "obstacles[0].motion.loop");
  EXPECT_EQ(
      key_of(
          "  - {circle: {center: [40, 30], radius: 3}, motion: {waypoints: [[1, 2]], speed: 0}}\n"),
      "obstacles[0].motion.speed");
  EXPECT_EQ(key_of("  - {circle: {center: [40, 30], radius: 3}, motion: {drift: 2}}\n"),
            "obstacles[0].motion.drift");
  EXPECT_EQ(key_of("  - {circle: {center: [40, 30], radius: 3}, motion: {waypoints: [[1, 2], [3]], "
                   "speed: 1}}\n"),
            "obstacles[0].motion.waypoints[1]");
}

TEST(MovingObstacles, ShippedScenesHaveMovers) {
  for (const char* stem : {"moving-crossing", "moving-patrol"}) {
    const Scene s = registry::shipped(stem);
    EXPECT_GT(max_obstacle_speed(s), 0) << stem;
    EXPECT_TRUE(s.expect.has_value()) << stem;
  }
}

// moving-crossing's disk comes up x = 130 at 3 units/s from y = 40. From
// its returns alone the leader waits and crosses that line behind the disk;
// the oracle, which knows the disk's velocity at once, crosses ahead of it.
// Returns (leader's y) - (disk's y) as the leader first passes x = 130.
double crossing_lead(SensorModel model) {
  Scene scene = registry::shipped("moving-crossing");
  scene.formations[0].leader.sensor.model = model;
  Simulation sim(scene, SimOptions{{}, false});
  while (!sim.finished()) {
    sim.step();
    const AgentFrame& lead = sim.frame().agents.front();
    if (lead.p.x() > 130) return lead.p.y() - (40 + 3 * sim.frame().time);
  }
  return 0;
}

TEST(MovingObstacles, CrossingBehindTheDiskFromPointsAheadOfItWithTheOracle) {
  const double clear = 6 + 1.8;  // the disk's radius and the leader's
  EXPECT_LT(crossing_lead(SensorModel::Points), -clear);
  EXPECT_GT(crossing_lead(SensorModel::Oracle), clear);
}

// Three patrols back and forth across the way (generate --family moving,
// seed 519), with the speed at Table 1's (leader.speed_for_movers off).
// Their swept shapes let a follower cross a lane behind the leader as a
// patrol comes down it, and the formation wait where one arrives;
// leader.predict_movers tests every agent against each patrol at the time
// it is there (docs/design.md §4.9).
// A patrol scene of the moving family run to its end, its leader set by `set`.
template <class Set>
Metrics run_patrols(std::uint64_t seed, Set&& set) {
  Scene scene = registry::moving_scene(seed);
  scene.time.seed = 1;
  set(scene.formations[0].leader);
  Simulation sim(scene, SimOptions{{}, false});
  sim.run();
  return sim.metrics();
}

TEST(PredictMovers, KeepsTheFormationClearOfPatrolsTheSweptShapesLetThrough) {
  ASSERT_FALSE(
      registry::moving_scene(519).formations[0].leader.predict_movers);  // off unless asked
  auto run = [](bool predict) {
    return run_patrols(519, [&](LeaderSpec& l) {
      l.speed_for_movers = false;
      l.predict_movers = predict;
    });
  };
  const Metrics off = run(false), on = run(true);
  EXPECT_GT(off.contacts, 0);
  EXPECT_EQ(on.contacts, 0);
  EXPECT_TRUE(on.reached_goal);
  EXPECT_LT(on.longest_stall, 15.0);
}

// The same family, seed 504: a patrol comes down its lane as the formation
// crosses it, and Table 1's speed takes the rear rank into it. Timed against
// the patrols (leader.speed_for_movers, on by default), the formation slows,
// waits or hurries and crosses clear (docs/design.md §4.10).
TEST(SpeedForMovers, TimesTheCrossingOfAPatrolsLane) {
  ASSERT_TRUE(registry::moving_scene(504).formations[0].leader.speed_for_movers);  // on by default
  auto run = [](bool timed) {
    return run_patrols(504, [&](LeaderSpec& l) { l.speed_for_movers = timed; });
  };
  const Metrics off = run(false), on = run(true);
  EXPECT_GT(off.contacts, 0);
  EXPECT_EQ(on.contacts, 0);
  EXPECT_TRUE(on.reached_goal);
  EXPECT_EQ(on.outcome, "reached");
}

// Seed 505: a patrol comes up the lane the formation must cross, and its
// swept shape blocks every heading for the 20 s it takes to come and go.
// A heading clear of the map whose crossing the timing finds clear (behind
// the patrol, or ahead of it) is taken instead of waiting (docs/design.md
// §4.10).
TEST(SpeedForMovers, CrossesAPatrolsLaneRatherThanWaitItOut) {
  const Metrics m = run_patrols(505, [](LeaderSpec&) {});
  EXPECT_EQ(m.contacts, 0);
  EXPECT_TRUE(m.reached_goal);
  EXPECT_LT(m.longest_stall, 10.0) << "waited for the patrol to pass";
}

// Seed 809 under sensor noise (range 0.5, bearing 0.5 degrees, dropout
// 0.02): the formation waits beside a lane with a patrol coming on, and no
// speed or heading forward keeps clear of it; backing straight out of its
// way does, and every other escape brings a follower onto the patrol.
TEST(SpeedForMovers, BacksOutOfAPatrolsWayWhenNothingForwardKeepsClear) {
  const Metrics m = run_patrols(809, [](LeaderSpec& l) {
    l.sensor.noise = 0.5;
    l.sensor.bearing_noise_deg = 0.5;
    l.sensor.dropout = 0.02;
  });
  EXPECT_EQ(m.contacts, 0);
  EXPECT_TRUE(m.reached_goal);
}

// Seed 810 under sensor noise, at three noise seeds: the formation stops
// between two patrols' lanes, its rear in the first. Told moving only while
// its speed less two standard deviations stays over a standstill's, the
// first lane's patrol would be timed as a disk that stands every few scans,
// waiting would look clear, and the patrol would come up its lane into the
// formation (11 to 17 contacts). Told moving, it stays so while its speed
// does.
TEST(SpeedForMovers, APatrolToldMovingStaysMovingUnderNoise) {
  for (std::uint64_t noise_seed : {2, 4, 5}) {
    Scene scene = registry::moving_scene(810);
    scene.time.seed = noise_seed;
    LeaderSpec& l = scene.formations[0].leader;
    l.sensor.noise = 0.5;
    l.sensor.bearing_noise_deg = 0.5;
    l.sensor.dropout = 0.02;
    Simulation sim(scene, SimOptions{{}, false});
    sim.run();
    EXPECT_EQ(sim.metrics().contacts, 0) << "time.seed " << noise_seed;
    EXPECT_TRUE(sim.metrics().reached_goal) << "time.seed " << noise_seed;
  }
}

// A scene without anything that moves never engages the timing: the paper
// scene's run is the same with it off.
TEST(SpeedForMovers, LeavesAStaticSceneAsItIs) {
  const Scene scene = registry::shipped("paper");
  Scene off = scene;
  off.formations[0].leader.speed_for_movers = false;
  Simulation a(scene, SimOptions{{}, false}), b(off, SimOptions{{}, false});
  a.run();
  b.run();
  EXPECT_EQ(a.metrics().steps, b.metrics().steps);
  EXPECT_EQ(a.frame().agents.front().p, b.frame().agents.front().p);
}

}  // namespace
}  // namespace formsim
