// The points sensor model: the map comes from the rays' returns alone, noise
// matters, what no ray can see stays unknown, and moving things are tracked
// from their points by a Kalman filter.
#include "formsim/sensing/point_map.hpp"
#include "formsim/generator.hpp"
#include "formsim/physics/world.hpp"
#include "formsim/registry.hpp"
#include "formsim/sensing/obstacle_memory.hpp"
#include "formsim/sensing/range_sensor.hpp"
#include "formsim/sim/rng.hpp"
#include "formsim/sim/simulation.hpp"
#include "formsim/sim/trace_recorder.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace formsim {
namespace {

std::string trace_of(const Scene& scene, int steps) {
  Simulation sim(scene);
  TraceRecorder trace(sim);
  sim.add_observer(&trace);
  for (int i = 0; i < steps; ++i) sim.step();
  return trace.csv();
}

Metrics run_to_end(const Scene& scene) {
  Simulation sim(scene);
  while (!sim.frame().finished) sim.step();
  return sim.metrics();
}

TEST(SensorNoise, ChangesThePointsModelsTraceAndTheRunStaysClean) {
  const Scene calm = registry::shipped("paper");
  ASSERT_EQ(calm.formations[0].leader.sensor.model, SensorModel::Points);
  for (const char* key : {"noise", "bearing_noise_deg", "dropout"}) {
    Scene noisy = calm;
    if (std::string(key) == "noise") noisy.formations[0].leader.sensor.noise = 0.5;
    if (std::string(key) == "bearing_noise_deg")
      noisy.formations[0].leader.sensor.bearing_noise_deg = 0.5;
    if (std::string(key) == "dropout") noisy.formations[0].leader.sensor.dropout = 0.02;
    EXPECT_NE(trace_of(calm, 1500), trace_of(noisy, 1500)) << key;
  }
  Scene noisy = calm;
  noisy.formations[0].leader.sensor.noise = 0.5;
  noisy.formations[0].leader.sensor.bearing_noise_deg = 0.5;
  noisy.formations[0].leader.sensor.dropout = 0.02;
  const Metrics m = run_to_end(noisy);
  EXPECT_EQ(m.contacts, 0);
  EXPECT_TRUE(m.reached_goal);
  // The same seed gives the same noise; another seed other noise.
  EXPECT_EQ(trace_of(noisy, 1500), trace_of(noisy, 1500));
  Scene other = noisy;
  other.time.seed += 1;
  EXPECT_NE(trace_of(noisy, 1500), trace_of(other, 1500));
}

// Traps 905 under noise: the formation stands and turns close beside posts
// of radius 10. Were their noisy returns taken for movers, the posts would
// be wiped from the map and a follower turning in place would swing into one.
TEST(SensorNoise, ATrapsPostStaysMappedAndUntouched) {
  Scene scene = registry::traps_scene(905);
  scene.time.seed = 905;
  SensorSpec& sensor = scene.formations[0].leader.sensor;
  sensor.noise = 0.5;
  sensor.bearing_noise_deg = 0.5;
  sensor.dropout = 0.02;
  const Metrics m = run_to_end(scene);
  EXPECT_EQ(m.contacts, 0);
  EXPECT_TRUE(m.reached_goal);
}

TEST(SensorNoise, DropoutLosesReturns) {
  Scene scene = registry::shipped("paper");
  const PhysicsWorld world(scene);
  const Pose pose{Vec2(60, 110), 0};
  auto returns = [&](double dropout) {
    scene.formations[0].leader.sensor.dropout = dropout;
    RangeSensor sensor(scene.formations[0].leader.sensor, scene.time.dt, 3);
    Scan scan;
    int n = 0;
    for (int k = 0; k < 20; ++k) {
      sensor.cast(world, pose, 0.1 * k, scan);
      for (char h : scan.hit) n += h;
    }
    return n;
  };
  const int all = returns(0), some = returns(0.5);
  ASSERT_GT(all, 100);
  EXPECT_GT(some, 0.35 * all);
  EXPECT_LT(some, 0.65 * all);
}

// The sensing-to-map interface is what a real range sensor gives: no Box2D
// type may appear in it.
TEST(PointMap, ItsInterfaceCarriesNoBox2D) {
  const test::fs::path dir =
      test::fs::path(FORMSIM_TEST_DIR) / ".." / "engine" / "internal" / "formsim" / "sensing";
  for (const char* header : {"scan.hpp", "point_map.hpp", "point_tracker.hpp", "point_grid.hpp"}) {
    const std::string text = test::slurp(dir / header);
    ASSERT_FALSE(text.empty()) << header;
    for (const char* word : {"b2", "box2d", "Fixture", "FixtureTag"})
      EXPECT_EQ(text.find(word), std::string::npos) << header << " mentions " << word;
  }
}

// A scene with a wall in front of the leader and a post hidden right behind it.
Scene hidden_post_scene() {
  Scene s = registry::shipped("paper");
  s.obstacles.clear();
  Obstacle wall;
  wall.kind = Obstacle::Kind::Box;
  wall.center = Vec2(60, 110);
  wall.size = Vec2(4, 40);
  Obstacle post;
  post.center = Vec2(75, 110);
  post.radius = 2;
  s.obstacles = {wall, post};
  return s;
}

TEST(PointMap, AnObstacleHiddenBehindAnotherIsAbsent) {
  const Scene scene = hidden_post_scene();
  const PhysicsWorld world(scene);
  RangeSensor sensor(scene.formations[0].leader.sensor, scene.time.dt);
  ObstacleMemory memory(0, 0);
  PointMap map(memory, 0);
  Scan scan;
  for (int k = 0; k < 5; ++k) {
    sensor.cast(world, {Vec2(30, 110), 0}, 0.1 * k, scan);
    map.integrate(scan, 5);
  }
  int on_wall = 0, on_post = 0;
  memory.grid().for_each_near(Vec2(60, 110), 40, [&](const Vec2& p) {
    if (std::abs(p.x() - 58) < 1.5 && std::abs(p.y() - 110) < 20.5) ++on_wall;
    if ((p - Vec2(75, 110)).norm() < 5) ++on_post;
  });
  EXPECT_GT(on_wall, 10);
  EXPECT_EQ(on_post, 0);
  // The map hands back the last scan's returns as the scan itself gives them.
  std::vector<Vec2> returns;
  map.last_returns(returns);
  std::vector<Vec2> expected;
  for (std::size_t k = 0; k < scan.size(); ++k)
    if (scan.hit[k]) expected.push_back(scan.point(k));
  ASSERT_FALSE(expected.empty());
  EXPECT_EQ(returns, expected);
  // The planner's shapes hold the wall's face and nothing at the post.
  EXPECT_GT(memory.known_shapes(), 0);
  for (int i = 0; i < static_cast<int>(memory.grid().tiles().size()); ++i) {
    const auto& tile = memory.grid().tiles()[static_cast<std::size_t>(i)];
    if (tile.shape < 0) continue;
    const convex::Shape& s = memory.shape(tile.shape).exact;
    EXPECT_LT(s.hi.x(), 62) << "a shape reaches behind the wall";
  }
}

// Synthetic scans: `rays` rays from `origin`, none returning but those given.
Scan empty_scan(double time, const Vec2& origin, int rays = 90) {
  Scan s;
  s.time = time;
  s.origin = origin;
  s.max_range = 60;
  s.heading = 0;
  for (int k = 0; k < rays; ++k) {
    s.bearings.push_back(k * 2 * std::numbers::pi / rays);
    s.ranges.push_back(60);
    s.hit.push_back(0);
  }
  return s;
}
void hit(Scan& s, int ray, double range) {
  s.ranges[static_cast<std::size_t>(ray)] = range;
  s.hit[static_cast<std::size_t>(ray)] = 1;
}

// A scan from the origin of one disk (centre c, radius r) and nothing else.
Scan disk_scan(double time, const Vec2& c, double r, int rays) {
  Scan s = empty_scan(time, Vec2(0, 0), rays);
  for (int ray = 0; ray < rays; ++ray) {
    // The ray's first crossing of the disk, if any.
    const Vec2 u(std::cos(s.bearings[static_cast<std::size_t>(ray)]),
                 std::sin(s.bearings[static_cast<std::size_t>(ray)]));
    const double along = c.dot(u), off2 = c.squaredNorm() - along * along;
    if (along > 0 && off2 < r * r) hit(s, ray, along - std::sqrt(r * r - off2));
  }
  return s;
}

// A scan from `origin` of one disk (centre c, radius r), with the sensor's
// noise: range sigma 0.5, bearing sigma 0.5 degrees, dropout 0.02.
Scan noisy_disk_scan(double time, const Vec2& origin, const Vec2& c, double r, Rng& rng) {
  Scan s = empty_scan(time, origin, 90);
  for (std::size_t ray = 0; ray < s.bearings.size(); ++ray) {
    const Vec2 u(std::cos(s.bearings[ray]), std::sin(s.bearings[ray]));
    const Vec2 to = c - origin;
    const double along = to.dot(u), off2 = to.squaredNorm() - along * along;
    if (along <= 0 || off2 >= r * r || rng.uniform() < 0.02) continue;
    hit(s, static_cast<int>(ray),
        std::max(0.0, along - std::sqrt(r * r - off2) + 0.5 * rng.normal()));
    s.bearings[ray] += 0.5 * std::numbers::pi / 180 * rng.normal();
  }
  return s;
}

// Posts near the tracker's size limit passed close by under the noise
// above: a cluster's centre, placed by its nearest return, moves by half a
// unit and more from scan to scan, the face the sensor sees turns with the
// viewpoint, and now and then a return lands where a ray had just gone
// past. None of it may read as a velocity, nor wipe the post from the map.
TEST(PointMap, ANoisyPostPassedCloseIsNeverTakenForAMover) {
  struct Pass {
    double radius, off, speed;  // the post's; the sensor's way, off its surface, and speed
    std::uint64_t seed;
  };
  for (const Pass& pass : {Pass{9.5, 9, 0.5, 1}, Pass{10, 9, 0.3, 1}, Pass{10, 9, 0.3, 3},
                           Pass{9.5, 5, 0.3, 1}, Pass{9.5, 12, 1, 3}}) {
    ObstacleMemory memory(0, 0);
    PointMap map(memory, 0.5);
    Rng rng(pass.seed);
    const Vec2 post(60, 20);
    bool confirmed = false;
    for (int k = 0; k < 300; ++k) {
      const double t = 0.1 * k;
      const Vec2 at(60 + pass.speed * (t - 15), 20 - pass.radius - pass.off);
      map.integrate(noisy_disk_scan(t, at, post, pass.radius, rng), 4);
      for (const auto& track : map.tracker().tracks()) confirmed = confirmed || track.confirmed;
    }
    int mapped = 0;
    for (const Vec2& p : memory.grid().all()) mapped += (p - post).norm() < pass.radius + 2;
    EXPECT_FALSE(confirmed) << "radius " << pass.radius << ", seed " << pass.seed;
    EXPECT_GT(mapped, 50) << "radius " << pass.radius << ", seed " << pass.seed;
  }
}

// Under the same noise a patrol still is told from a post: a disk of
// radius 3 or 6 crossing at 3 units/s is confirmed within 2 s of its track.
TEST(PointMap, ANoisyPatrolIsStillConfirmed) {
  for (const double radius : {3.0, 6.0}) {
    ObstacleMemory memory(0, 0);
    PointMap map(memory, 0.5);
    Rng rng(7);
    double tracked = -1, confirmed = -1;
    for (int k = 0; k < 120 && confirmed < 0; ++k) {
      const double t = 0.1 * k;
      map.integrate(noisy_disk_scan(t, Vec2(0, 0), Vec2(3 * t - 15, 25), radius, rng), 0);
      for (const auto& track : map.tracker().tracks()) {
        if (tracked < 0) tracked = t;
        if (track.confirmed) confirmed = t;
      }
    }
    ASSERT_GE(tracked, 0) << radius;
    ASSERT_GE(confirmed, 0) << radius;
    EXPECT_LE(confirmed - tracked, 2.0) << radius;
  }
}

TEST(PointMap, WhatTheRaysSeeThroughIsForgotten) {
  ObstacleMemory memory(0, 0);
  PointMap map(memory, 0);
  Scan a = empty_scan(0, Vec2(0, 0));
  for (int ray : {0, 1, 2}) hit(a, ray, 20);
  map.integrate(a, 5);
  ASSERT_GT(memory.grid().size(), 0u);
  ASSERT_GT(memory.known_shapes(), 0);
  // The same rays now return nothing: what they hit has gone.
  for (int k = 1; k <= 4; ++k) map.integrate(empty_scan(0.1 * k, Vec2(0, 0)), 5);
  EXPECT_EQ(memory.grid().size(), 0u);
  EXPECT_EQ(memory.known_shapes(), 0);
}

TEST(PointMap, SomethingWhereFreeSpaceWasSeenIsTrackedNotMapped) {
  ObstacleMemory memory(0, 0);
  PointMap map(memory, 0);
  for (int k = 0; k < 10; ++k) map.integrate(empty_scan(0.1 * k, Vec2(0, 0)), 5);
  // A thing 20 out at bearing 0 now, where every ray ran free before; it
  // moves along +y at 3 units/s.
  for (int k = 10; k < 40; ++k) {
    const double t = 0.1 * k;
    const Vec2 c(20, 3 * (t - 1.0));
    map.integrate(disk_scan(t, c, 2, 90), 5);
  }
  EXPECT_EQ(memory.grid().size(), 0u) << "a moving thing's returns entered the static map";
  const auto& tracks = map.tracker().tracks();
  ASSERT_EQ(tracks.size(), 1u);
  const Vec2 v = tracks[0].x.tail<2>();
  EXPECT_NEAR(v.x(), 0, 0.6);
  EXPECT_NEAR(v.y(), 3, 0.6);
  // The planner sees its predicted sweep, not the thing where it was.
  ASSERT_EQ(memory.motion().tracks().size(), 1u);
  EXPECT_FALSE(memory.moving_points().empty());
}

// A large body that stood in view, then moves slowly across it: only its
// leading edge comes where the rays ran free before, far from most of its
// returns. A few such returns, and a fifth of all, tell it moves.
TEST(PointMap, ALargeSlowBodyMovingAcrossIsTracked) {
  ObstacleMemory memory(0, 0);
  PointMap map(memory, 0);
  auto centre = [](double t) { return Vec2(22, t < 1.0 ? 0.0 : 3.5 * (t - 1.0)); };
  int tracked_at = -1;
  for (int k = 0; k < 40; ++k) {
    const double t = 0.1 * k;
    map.integrate(disk_scan(t, centre(t), 6.4, 180), 5);
    if (tracked_at < 0 && !map.tracker().tracks().empty()) tracked_at = k;
  }
  EXPECT_GE(tracked_at, 10) << "tracked while it stood";
  EXPECT_LE(tracked_at, 20) << "a body moving at 3.5 units/s took over a second to track";
  ASSERT_EQ(map.tracker().tracks().size(), 1u);
  EXPECT_NEAR(map.tracker().tracks()[0].x(3), 3.5, 0.8);
}

// A patrol of radius 6 passing 1.5 from the sensor shows only a narrow arc
// of its near face; taken at face value, the track would shrink and its
// centre would fall short toward the sensor and follow it round.
TEST(PointMap, ADiskPassingCloseKeepsItsSizeAndCourse) {
  ObstacleMemory memory(0, 0);
  PointMap map(memory, 0);
  for (int k = 0; k < 10; ++k) map.integrate(empty_scan(0.1 * k, Vec2(0, 0), 180), 5);
  auto centre = [](double t) { return Vec2(7.5, 3 * (t - 4.0)); };  // nearest at t = 4 s
  for (int k = 10; k < 70; ++k) {
    const double t = 0.1 * k;
    map.integrate(disk_scan(t, centre(t), 6, 180), 5);
    const auto& tracks = map.tracker().tracks();
    if (t < 3.5 || tracks.size() != 1) continue;
    // From half a second before the nearest point on.
    const auto& track = tracks[0];
    // Read as a disk seen from afar, its size came out near 3 and its
    // centre some 4 units short here.
    EXPECT_GT(track.radius, 4.5) << "at t = " << t;
    EXPECT_LT((track.x.head<2>() - centre(t)).norm(), 2.0) << "at t = " << t;
    EXPECT_NEAR(track.x(2), 0, 0.6) << "at t = " << t;
  }
  ASSERT_EQ(map.tracker().tracks().size(), 1u);
}

TEST(PointTracker, ConvergesOnAConstantVelocityAndGrowsUnseen) {
  PointTracker tracker;
  std::vector<Vec2> settled;
  for (int k = 0; k < 40; ++k) {
    const double t = 0.1 * k;
    tracker.predict(t);
    Cluster c;
    // Measurements jitter by +-0.2 around the true centre.
    c.centre = Vec2(10 + 2 * t, -5 + 1 * t) + 0.2 * Vec2(k % 3 - 1, (k / 3) % 3 - 1);
    c.radius = 1.5;
    c.pts = {c.centre};
    tracker.update(t, {c}, settled);
  }
  ASSERT_EQ(tracker.tracks().size(), 1u);
  const auto& t = tracker.tracks()[0];
  EXPECT_NEAR(t.x(2), 2, 0.3);
  EXPECT_NEAR(t.x(3), 1, 0.3);
  const double seen = t.P(0, 0);
  tracker.predict(5.0);
  EXPECT_GT(tracker.tracks()[0].P(0, 0), 4 * seen) << "the prediction's covariance grows unseen";
  EXPECT_TRUE(settled.empty());
}

// A static post seen with noisy centres: its velocity estimate stays
// uncertain, yet it is never confirmed as moving and, having gone nowhere,
// it is handed to the static map.
TEST(PointTracker, ANoisyStillThingSettlesUnconfirmed) {
  PointTracker tracker;
  std::vector<Vec2> settled;
  bool ever_confirmed = false;
  for (int k = 0; k < 60 && settled.empty(); ++k) {
    const double t = 0.1 * k;
    tracker.predict(t);
    Cluster c;
    c.centre = Vec2(30, 12) + 0.6 * Vec2((k * 7) % 5 - 2, (k * 3) % 5 - 2) / 2.0;
    c.radius = 2;
    c.pts = {c.centre};
    tracker.update(t, {c}, settled);
    for (const auto& tr : tracker.tracks()) ever_confirmed = ever_confirmed || tr.confirmed;
  }
  EXPECT_FALSE(ever_confirmed);
  EXPECT_FALSE(settled.empty()) << "a post that went nowhere stayed a track";
  EXPECT_TRUE(tracker.tracks().empty());
}

// The first scan of a track at which it is confirmed (-1: never), for a thing
// moving at 3 units/s whose returns do (or do not) keep coming where space
// was free.
int confirmed_at(bool fresh, std::vector<Vec2>& settled) {
  PointTracker tracker;
  int at = -1;
  for (int k = 0; k < 60; ++k) {
    const double t = 0.1 * k;
    tracker.predict(t);
    Cluster c;
    c.centre = Vec2(30 + 3 * t, 12) + 0.2 * Vec2(k % 3 - 1, 0);
    c.radius = 2;
    c.pts = {c.centre};
    c.fresh = fresh ? 1 : 0;
    tracker.update(t, {c}, settled);
    if (tracker.tracks().size() != 1u) return -2;
    if (at < 0 && tracker.tracks()[0].confirmed) at = k;
  }
  return at;
}

TEST(PointTracker, AMoverIsConfirmedAndNeverSettles) {
  std::vector<Vec2> settled;
  const int at = confirmed_at(true, settled);
  EXPECT_GE(at, 1) << "confirmed before any velocity was measured";
  EXPECT_LE(at, 20) << "3 units/s took over 2 s to tell from zero";
  EXPECT_TRUE(settled.empty());
}

// A thing moving at 3 units/s along x that stops at `stop_at` s (or turns
// back there, like a patrol at its lane's end): the time its track settles
// into the static map (-1: never, within 12 s).
double settles_at(double stop_at, bool turns_back) {
  PointTracker tracker;
  std::vector<Vec2> settled;
  for (int k = 0; k < 120; ++k) {
    const double t = 0.1 * k;
    tracker.predict(t);
    const double x = t < stop_at ? 3 * t : turns_back ? 3 * (2 * stop_at - t) : 3 * stop_at;
    Cluster c;
    c.centre = Vec2(30 + x, 12) + 0.2 * Vec2(k % 3 - 1, 0);
    c.radius = 2;
    c.pts = {c.centre};
    c.fresh = t < stop_at || turns_back ? 1 : 0;
    tracker.update(t, {c}, settled);
    if (!settled.empty()) return t;
  }
  return -1;
}

// A formation parked at its goal is a standing thing within seconds; were
// it kept as a track, its uncertain velocity would sweep its way for ever.
// A patrol turning back at its lane's end stays a track while it goes on,
// until it comes back near where its track began (docs/limits.md): it has
// then gone slower than 0.4 units/s on average.
TEST(PointTracker, AMoverThatStopsSettlesAndOneTurningBackOnlyWhereItBegan) {
  const double at = settles_at(6.0, false);
  EXPECT_GT(at, 6.0);
  EXPECT_LT(at, 10.0) << "a thing standing for 4 s was still a track";
  const double back = settles_at(6.0, true);
  EXPECT_GT(back, 10.0) << "a patrol turning back was taken for standing";
  EXPECT_LT(back, 12.0) << "back where its track began, on average it stood";
}

// A surface whose centre seems to drift as the viewpoint moves, but which
// never comes where the sensor saw free space, is not confirmed as moving.
TEST(PointTracker, DriftWithoutFreeSpaceEvidenceIsNotConfirmed) {
  std::vector<Vec2> settled;
  EXPECT_EQ(confirmed_at(false, settled), -1);
}

// A wall beside a tracked post is not that post.
TEST(PointTracker, ASurfaceBesideATrackIsNotMatched) {
  PointTracker tracker;
  std::vector<Vec2> settled;
  Cluster post;
  post.centre = Vec2(0, 0);
  post.radius = 1.5;
  post.pts = {post.centre};
  tracker.predict(0);
  tracker.update(0, {post}, settled);
  Cluster wall;
  wall.centre = Vec2(4, 0);
  wall.radius = 9;
  EXPECT_EQ(tracker.match(wall), -1);
  wall.radius = 2;
  EXPECT_EQ(tracker.match(wall), 0);
}

}  // namespace
}  // namespace formsim
