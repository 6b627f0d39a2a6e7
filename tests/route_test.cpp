// The route layer (route.hpp) on hand-made maps: straight when the way is
// clear, round a wall whose door the formation does not fit, through a door
// it does fit, a verdict of unreachable for a goal walled in, and recovery
// from a standstill.
#include "formsim/planning/route.hpp"
#include "formsim/registry.hpp"
#include "formsim/sensing/point_grid.hpp"

#include <gtest/gtest.h>

namespace formsim {
namespace {

constexpr double kSoft = 8, kHard = 6, kLook = 40;

Scene field() {
  Scene s = registry::paper_triangle_base();
  s.bounds = Bounds{0, 0, 200, 140};
  s.formations[0].agents[0].x = 20;
  s.formations[0].agents[0].y = 70;
  s.formations[0].leader.goal = Vec2(180, 70);
  return s;
}

// A wall at x = 100 from y = lo to y = hi, points 0.5 apart, with a door
// [door_lo, door_hi] left open.
void wall(PointGrid& map, double lo, double hi, double door_lo, double door_hi) {
  for (double y = lo; y <= hi; y += 0.5)
    if (y < door_lo || y > door_hi) map.add(Vec2(100, y));
}

// Where the route crosses x = 100 (the wall's line).
double crossing(const std::vector<Vec2>& path) {
  for (std::size_t i = 1; i < path.size(); ++i)
    if ((path[i - 1].x() - 100) * (path[i].x() - 100) <= 0) return path[i].y();
  return -1;
}

TEST(Route, StraightAtTheGoalWhenTheWayIsClear) {
  PointGrid map(0.5, 4.0);
  map.add(Vec2(100, 120));  // well off the way
  const Scene fs = field();
  Route route(fs, fs.formations[0], kSoft, kHard, kLook, {});
  const Vec2 t = route.target(Vec2(20, 70), 0, 0, map);
  EXPECT_EQ(t, field().formations[0].leader.goal);
  EXPECT_TRUE(route.path().empty());
  EXPECT_EQ(route.plans(), 0);
}

TEST(Route, GoesRoundAWallWhoseDoorTheFormationDoesNotFit) {
  PointGrid map(0.5, 4.0);
  wall(map, 20, 120, 65, 75);  // a door 10 wide, under 2 * kHard
  const Scene fs = field();
  Route route(fs, fs.formations[0], kSoft, kHard, kLook, {});
  const Vec2 t = route.target(Vec2(20, 70), 0, 0, map);
  ASSERT_FALSE(route.path().empty());
  const double y = crossing(route.path());
  EXPECT_TRUE(y < 20 || y > 120) << "crosses the wall at y = " << y;
  EXPECT_NE(t, field().formations[0].leader.goal);  // a waypoint on the way round
  EXPECT_FALSE(route.unreachable());
}

TEST(Route, TakesADoorTheFormationFits) {
  PointGrid map(0.5, 4.0);
  wall(map, 0, 140, 90, 130);  // the whole height, a door 40 wide off the straight way
  const Scene fs = field();
  Route route(fs, fs.formations[0], kSoft, kHard, kLook, {});
  route.target(Vec2(20, 70), 0, 0, map);
  ASSERT_FALSE(route.path().empty());
  const double y = crossing(route.path());
  EXPECT_GT(y, 90 + kHard);
  EXPECT_LT(y, 130 - kHard);
}

TEST(Route, AGoalWalledInIsUnreachable) {
  PointGrid map(0.5, 4.0);
  for (double a = 0; a < 360; a += 1) {
    const double r = a * 3.14159265358979 / 180;
    map.add(Vec2(180 + 20 * std::cos(r), 70 + 20 * std::sin(r)));
  }
  RouteParams p;
  const Scene fs = field();
  Route route(fs, fs.formations[0], kSoft, kHard, kLook, p);
  // The goal is within sensor range of the leader: its surroundings are seen.
  const Vec2 leader(140, 70);
  double t = 0;
  for (; t < 10 && !route.unreachable(); t += 0.1) route.target(leader, 0, t, map);
  EXPECT_TRUE(route.unreachable());
  EXPECT_LT(t, 2 * p.period + 0.35);  // a verdict from a few plans, not one
}

TEST(Route, AStandstillIsRecoveredFrom) {
  PointGrid map(0.5, 4.0);
  wall(map, 20, 120, 65, 75);
  RouteParams p;
  p.stall_time = 5;
  const Scene fs = field();
  Route route(fs, fs.formations[0], kSoft, kHard, kLook, p);
  const Vec2 leader(90, 70);  // parked at the door
  for (double t = 0; t < 4.9; t += 0.1) route.target(leader, 0, t, map);
  EXPECT_EQ(route.recoveries(), 0);
  const int plans = route.plans();
  for (double t = 4.9; t < 5.5; t += 0.1) route.target(leader, 0, t, map);
  EXPECT_EQ(route.recoveries(), 1);
  EXPECT_GT(route.plans(), plans);  // planned again with the place penalised
}

TEST(Route, ReplansWhenSomethingNewComesOntoTheRoute) {
  PointGrid map(0.5, 4.0);
  wall(map, 20, 120, 65, 75);
  const Scene fs = field();
  Route route(fs, fs.formations[0], kSoft, kHard, 2 * kLook,
              {});  // the crossing within the checked stretch
  route.target(Vec2(20, 70), 0, 0, map);
  const int plans = route.plans();
  route.target(Vec2(20, 70), 0, 1.5, map);  // nothing new: the route stands
  EXPECT_EQ(route.plans(), plans);
  // A post on the route where it crosses the wall's line.
  const double y = crossing(route.path());
  for (double dy = -2; dy <= 2; dy += 0.5) map.add(Vec2(100, y + dy));
  route.target(Vec2(20, 70), 0, 3.0, map);
  EXPECT_GT(route.plans(), plans);
}

}  // namespace
}  // namespace formsim
