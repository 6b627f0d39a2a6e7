// Table 1's steps on a scripted scene, and eq. (7) against hand computations.
#include "formsim/planning/free_region.hpp"
#include "formsim/scene/scene_io.hpp"
#include "formsim/sensing/obstacle_memory.hpp"
#include "formsim/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace formsim {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Eq7, LawOfCosinesByHand) {
  // l_o = 5, l_s = 3 at right angles: sqrt(25 + 9).
  EXPECT_NEAR(eq7_distance(5, 3, kPi / 2), std::sqrt(34.0), 1e-12);
  // In line: the difference, or (opposite) the sum.
  EXPECT_NEAR(eq7_distance(10, 4, 0), 6, 1e-12);
  EXPECT_NEAR(eq7_distance(10, 4, kPi), 14, 1e-12);
  // The paper's triangle (d = 20): the region's centre 8.66 behind the
  // leader, an obstacle at (10, 5) from it. By hand, |(10, 5) - (-8.66, 0)|
  // = sqrt(18.66^2 + 5^2) = 19.318.
  const double l_o = std::sqrt(125.0), l_s = 8.66;
  const double theta = std::acos(-10.0 / l_o);
  EXPECT_NEAR(eq7_distance(l_o, l_s, theta), 19.318, 1e-3);
}

// The paper's triangle as a free region (r + eps = 4.8), and a memory
// holding one sensed point.
struct OnePoint {
  FreeRegion region =
      make_free_region({{0, 0}, {-17.32, 10}, {-17.32, -10}}, 4.8, FreeRegion::Shape::Rectangle);
  FreeRegion hard =
      make_free_region({{0, 0}, {-17.32, 10}, {-17.32, -10}}, 2.8, FreeRegion::Shape::Rectangle);
  FreeRegion body =
      make_free_region({{0, 0}, {-17.32, 10}, {-17.32, -10}}, 1.9, FreeRegion::Shape::Rectangle);
  ObstacleMemory memory{0, 0};
  explicit OnePoint(const Vec2& p) { memory.grid().add(p, 3); }
};

TEST(Eq7, PointsClearAtTheThresholdFromTheCentre) {
  // The region's centre is at (-8.66, 0) in the leader's frame; a point
  // straight above it is threshold away from it by hand.
  const double threshold = 23.0;
  const Pose at{{0, 0}, 0};
  const Pose far{{-100, 0}, 0};  // the decision was made where the point was far
  for (const double dy : {threshold - 0.3, threshold + 0.3}) {
    OnePoint f(Vec2(-8.66, dy));
    Eq7Test t;
    t.threshold = threshold;
    t.circles.first = f.region.middle();
    t.here = far;
    t.hard = &f.hard;
    t.body = &f.body;
    EXPECT_EQ(points_clear(f.region, at, at, f.memory, t), dy > threshold) << dy;
  }
}

TEST(Eq7, CirclesCoverTheRegionCellByCell) {
  // The region spans x in [-22.12, 4.8] and y in [-14.8, 14.8]: 26.92 by
  // 29.6, cut into 5 by 5 cells of 5.384 by 5.92 (at most 6 a side), each
  // held by a circle of radius hypot(5.384, 5.92) / 2.
  const OnePoint f(Vec2(0, 100));
  const Eq7Circles c = eq7_circles(f.region, 6.0);
  EXPECT_EQ(c.along, 5);
  EXPECT_EQ(c.across, 5);
  EXPECT_NEAR(c.cell.x(), 5.384, 1e-9);
  EXPECT_NEAR(c.cell.y(), 5.92, 1e-9);
  EXPECT_NEAR(c.first.x(), -22.12 + 2.692, 1e-9);
  EXPECT_NEAR(c.first.y(), -14.8 + 2.96, 1e-9);
  EXPECT_NEAR(c.radius, 0.5 * std::hypot(5.384, 5.92), 1e-9);
  // A circular region is its own circle.
  const FreeRegion disk = make_free_region({{0, 0}, {-17.32, 10}}, 2, FreeRegion::Shape::Circle);
  const Eq7Circles one = eq7_circles(disk, 6.0);
  EXPECT_EQ(one.along * one.across, 1);
  EXPECT_DOUBLE_EQ(one.radius, disk.radius);
  EXPECT_EQ(one.first, disk.centre);
}

TEST(Eq7, EveryCentreOfTheLatticeIsTested) {
  // The front left cell's centre is at (-19.428 + 4 * 5.384, -11.84 + 4 *
  // 5.92) = (2.108, 11.84). A point straight above it clears its circle
  // (radius 4.0009) by 0.2 or misses it by 0.2.
  const Pose at{{0, 0}, 0};
  const Pose far{{-100, 0}, 0};  // the decision was made where the point was far
  for (const double dy : {-0.2, 0.2}) {
    OnePoint f(Vec2(2.108, 11.84 + 0.5 * std::hypot(5.384, 5.92) + dy));
    Eq7Test t;
    t.circles = eq7_circles(f.region, 6.0);
    t.threshold = t.circles.radius;
    t.here = far;
    t.hard = &f.hard;
    t.body = &f.body;
    EXPECT_EQ(points_clear(f.region, at, at, f.memory, t), dy > 0) << dy;
    // The paper's one circle about the middle, of the region's circumradius,
    // holds the same point.
    t.reach = 0;
    t.circles = Eq7Circles{};
    t.circles.first = f.region.middle();
    t.threshold = std::hypot(13.46, 14.8);
    EXPECT_FALSE(points_clear(f.region, at, at, f.memory, t)) << dy;
  }
}

TEST(Eq7, ATurnIsTestedBetweenItsEnds) {
  // A point 24 from the leader at 120 degrees is clear of the region's
  // circles (9.2 from the nearest centre); turning 60 degrees clockwise
  // brings it to 180 degrees, behind the rear ones (4.57 from the nearest),
  // but on the way, at 142 to 157 degrees, it is inside the rectangle.
  const double deg = std::numbers::pi / 180;
  OnePoint f(24.0 * Vec2(std::cos(120 * deg), std::sin(120 * deg)));
  Eq7Test t;
  t.circles = eq7_circles(f.region, 6.0);
  t.threshold = t.circles.radius;
  t.here = {{-100, 0}, 0};
  t.hard = &f.hard;
  t.body = &f.body;
  const Pose a{{0, 0}, 0}, b{{0, 0}, -60 * deg};
  EXPECT_TRUE(points_clear(f.region, a, a, f.memory, t));
  EXPECT_TRUE(points_clear(f.region, b, b, f.memory, t));
  // Without the region's reach the turn is taken for a short one.
  EXPECT_TRUE(points_clear(f.region, a, b, f.memory, t));
  t.reach = std::hypot(22.12, 14.8);
  EXPECT_FALSE(points_clear(f.region, a, b, f.memory, t));
  EXPECT_FALSE(points_clear(f.region, b, a, f.memory, t));
}

TEST(Eq7, APointAlreadyWithinIsHeldToTheInnerRegion) {
  // A point 16 above the leader is within eq. (7)'s threshold already at the
  // decision's pose: it no longer blocks, but the region may not sweep over it.
  OnePoint f(Vec2(0, 16));
  const Pose here{{0, 0}, 0};
  Eq7Test t;
  t.threshold = 23.0;
  t.circles.first = f.region.middle();
  t.here = here;
  t.hard = &f.hard;
  t.body = &f.body;
  EXPECT_TRUE(points_clear(f.region, here, {{10, 0}, 0}, f.memory, t));
  // Moving 6 up-left brings the hard region (half-height 12.8) over it.
  EXPECT_FALSE(points_clear(f.region, here, {{0, 6}, 0}, f.memory, t));
}

// A wall straight across the way; the goal behind it.
constexpr const char* kWall = R"(version: 1
name: table-1
time: {dt: 0.01, duration: 90, seed: 1}
bounds: [0, 0, 300, 220]
formation: {spacing: 20, epsilon: 3, agent_radius: 1.8, max_speed: 10, max_turn_rate_deg: 300}
agents:
  - {id: A1, role: leader, pose: [40, 110, 0]}
  - {id: A2, role: sbc, leader: A1, pose: [22.68, 120, 0]}
  - {id: A3, role: ssc, leaders: [A1, A2], pose: [22.68, 100, 0]}
leader:
  speed: 5
  goal: [240, 110]
  sensor: {range: 60, rays: 180, rate_hz: 10, model: %MODEL%}
obstacles:
  - box: {center: [130, 110], size: [6, 40]}
)";

struct Change {
  double time;
  TableStep step;
};

std::vector<Change> steps_of(const std::string& model) {
  std::string text = kWall;
  text.replace(text.find("%MODEL%"), 7, model);
  Simulation sim(load_scene_string(text).scene, {});
  std::vector<Change> seen;
  while (!sim.finished()) {
    sim.step();
    const TableStep s = sim.frame().planners.front().step;
    if (seen.empty() || seen.back().step != s) seen.push_back({sim.frame().time, s});
  }
  EXPECT_EQ(sim.metrics().contacts, 0);
  EXPECT_TRUE(sim.metrics().reached_goal);
  return seen;
}

class Table1Steps : public ::testing::TestWithParam<std::string> {};

TEST_P(Table1Steps, DetectThenAvoidThenGoToDestination) {
  const std::vector<Change> seen = steps_of(GetParam());
  ASSERT_GE(seen.size(), 3u);
  // Step 1 from the start: the wall's face (x = 127) is 87 ahead, beyond the
  // sensor's 60.
  EXPECT_EQ(seen.front().step, TableStep::Detect);
  EXPECT_LT(seen.front().time, 0.2);
  // Step 2 or 3 once the swept look-ahead (5 * 6 s + the region's 26.9 =
  // 56.9) meets the wall: it is first seen at 60, at t = (87 - 60) / 5 = 5.4 s,
  // and met by the sweep at about (87 - 56.9) / 5 = 6.0 s.
  const Change& second = seen[1];
  EXPECT_TRUE(second.step == TableStep::LookForFreeRegion || second.step == TableStep::Avoid);
  EXPECT_GT(second.time, 5.0);
  EXPECT_LT(second.time, 7.0);
  // Step 4 once the goal direction has stayed clear for the hold time: not
  // before the leader has gone round the wall's end (at least 40 further),
  // and long before the run ends.
  std::size_t four = 0;
  while (four < seen.size() && seen[four].step != TableStep::GoToDestination) ++four;
  ASSERT_LT(four, seen.size()) << "never went back to the destination";
  EXPECT_GT(seen[four].time, second.time + 40.0 / 5.0);
  EXPECT_LT(seen[four].time, 45.0);
  for (std::size_t i = 1; i < four; ++i)
    EXPECT_TRUE(seen[i].step == TableStep::LookForFreeRegion || seen[i].step == TableStep::Avoid)
        << "step " << to_string(seen[i].step) << " at " << seen[i].time;
  EXPECT_EQ(seen.back().step, TableStep::Arrived);
}

INSTANTIATE_TEST_SUITE_P(Models, Table1Steps, ::testing::Values("points", "oracle"));

}  // namespace
}  // namespace formsim
