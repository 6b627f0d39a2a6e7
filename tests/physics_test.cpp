// Unit tests of the Box2D wrapper: unicycle tracking, the contact log and
// the clearance query.
#include "formsim/physics/world.hpp"
#include "formsim/scene/scene.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

namespace formsim {
namespace {

constexpr double kPi = std::numbers::pi;

AgentSpec agent(const std::string& id, double x, double y, double theta_deg) {
  return {id, Role::Leader, {}, x, y, theta_deg, std::nullopt};
}

Obstacle circle(Vec2 c, double r) {
  Obstacle o;
  o.kind = Obstacle::Kind::Circle;
  o.center = c;
  o.radius = r;
  return o;
}

Obstacle box(Vec2 c, Vec2 size, double angle_deg) {
  Obstacle o;
  o.kind = Obstacle::Kind::Box;
  o.center = c;
  o.size = size;
  o.angle_deg = angle_deg;
  return o;
}

// Drives every agent with its command for `steps` steps; returns all contacts.
std::vector<ContactEvent> drive(PhysicsWorld& w, const std::vector<Command>& u, int steps,
                                double dt = 0.01) {
  std::vector<ContactEvent> all;
  for (int s = 1; s <= steps; ++s) {
    for (int i = 0; i < w.agent_count(); ++i) w.set_command(i, u[i]);
    w.step(dt, static_cast<std::uint64_t>(s), s * dt);
    for (const ContactEvent& ev : w.new_contacts()) {
      EXPECT_EQ(ev.step, static_cast<std::uint64_t>(s));
      EXPECT_DOUBLE_EQ(ev.time, s * dt);
      all.push_back(ev);
    }
  }
  return all;
}

TEST(PhysicsWorld, StartsAtTheScenePoses) {
  Scene s;
  s.formations[0].agents = {agent("A", 0.5, -0.25, 30), agent("B", -1.0, 2.0, -90)};
  PhysicsWorld w(s);
  ASSERT_EQ(w.agent_count(), 2);
  EXPECT_NEAR(w.agent_pose(0).p.x(), 0.5, 1e-7);
  EXPECT_NEAR(w.agent_pose(0).p.y(), -0.25, 1e-7);
  EXPECT_NEAR(w.agent_pose(0).theta, 30 * kPi / 180, 1e-7);
  EXPECT_NEAR(w.agent_pose(1).theta, -kPi / 2, 1e-7);
}

TEST(PhysicsWorld, TracksTheUnicycleCommandEveryStep) {
  Scene s;
  s.formations[0].agents = {agent("A", 0.2, 0.1, 20), agent("B", -0.3, -0.6, -135)};
  s.formations[0].formation.agent_radius = 0.05;  // far apart: no contact between them
  PhysicsWorld w(s);
  const double dt = 0.01;
  const Command u[2] = {{1.0, 1.5}, {-0.7, -2.0}};
  for (int step = 1; step <= 200; ++step) {
    // Vary the command a little each step, as the controllers do.
    Command c[2] = {u[0], u[1]};
    c[0].w += 0.3 * std::sin(0.05 * step);
    c[1].v += 0.2 * std::cos(0.07 * step);
    Pose before[2];
    for (int i = 0; i < 2; ++i) {
      before[i] = w.agent_pose(i);
      w.set_command(i, c[i]);
    }
    w.step(dt, step, step * dt);
    EXPECT_TRUE(w.new_contacts().empty());
    for (int i = 0; i < 2; ++i) {
      const Pose after = w.agent_pose(i);
      const Vec2 expect = dt * c[i].v * heading(before[i].theta);
      ASSERT_NEAR(after.p.x() - before[i].p.x(), expect.x(), 1e-6)
          << "agent " << i << " step " << step;
      ASSERT_NEAR(after.p.y() - before[i].p.y(), expect.y(), 1e-6)
          << "agent " << i << " step " << step;
      ASSERT_NEAR(after.theta - before[i].theta, dt * c[i].w, 1e-6)
          << "agent " << i << " step " << step;
    }
  }
}

TEST(PhysicsWorld, OneContactForAnAgentPushingIntoACircle) {
  Scene s;
  s.formations[0].agents = {agent("A", 0, 0, 0),
                            agent("B", 0, 40, 0)};  // B drives alongside, far away
  s.formations[0].formation.agent_radius = 1.8;
  s.obstacles = {box(Vec2(-40, -40), Vec2(4, 4), 0), circle(Vec2(10, 0), 2.0),
                 circle(Vec2(-30, 20), 1.0)};
  PhysicsWorld w(s);
  // 5 units/s for 4 s: the agent touches at x = 6.2 after 1.24 s and keeps
  // pushing for 2.76 s.
  const std::vector<ContactEvent> c = drive(w, {{5.0, 0.0}, {5.0, 0.0}}, 400);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].agent, 0);
  EXPECT_EQ(c[0].other_kind, ContactEvent::Other::Obstacle);
  EXPECT_EQ(c[0].other, 1);
  EXPECT_STREQ(to_string(c[0].other_kind), "obstacle");
  EXPECT_NEAR(c[0].point.x(), 8.0, 0.05);
  EXPECT_NEAR(c[0].point.y(), 0.0, 0.05);
  EXPECT_NEAR((c[0].point - Vec2(10, 0)).norm(), 2.0, 0.05);
  EXPECT_GE(c[0].time, 1.2);
  EXPECT_LE(c[0].time, 1.3);
  // The obstacle held: the agent stopped at the surface, it did not pass.
  EXPECT_NEAR(w.agent_pose(0).p.x(), 6.2, 0.05);
  EXPECT_NEAR(w.agent_pose(0).p.y(), 0.0, 1e-3);
  // B drove freely.
  EXPECT_NEAR(w.agent_pose(1).p.x(), 20.0, 1e-3);
}

TEST(PhysicsWorld, OneContactForABoxObstacle) {
  Scene s;
  s.formations[0].agents = {agent("A", 0, 0, 90)};
  s.obstacles = {circle(Vec2(50, 50), 1.0), circle(Vec2(-50, 50), 1.0),
                 box(Vec2(0, 10), Vec2(8, 2), 0)};
  PhysicsWorld w(s);
  const std::vector<ContactEvent> c = drive(w, {{5.0, 0.0}}, 400);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].agent, 0);
  EXPECT_EQ(c[0].other_kind, ContactEvent::Other::Obstacle);
  EXPECT_EQ(c[0].other, 2);
  EXPECT_NEAR(c[0].point.y(), 9.0, 0.05);
  EXPECT_NEAR(c[0].point.x(), 0.0, 0.05);
}

TEST(PhysicsWorld, OneContactForTwoAgentsDrivenIntoEachOther) {
  Scene s;
  // A third agent first, so that the pair is (1, 2), not (0, 1).
  s.formations[0].agents = {agent("A", 0, 30, 0), agent("B", -5, 0, 0), agent("C", 5, 0, 180)};
  s.formations[0].formation.agent_radius = 1.8;
  PhysicsWorld w(s);
  const std::vector<ContactEvent> c = drive(w, {{0.0, 0.0}, {3.0, 0.0}, {3.0, 0.0}}, 300);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].other_kind, ContactEvent::Other::Agent);
  EXPECT_EQ(c[0].agent, 1);  // the lower index
  EXPECT_EQ(c[0].other, 2);
  EXPECT_NEAR(c[0].point.x(), 0.0, 0.05);
  EXPECT_NEAR(c[0].point.y(), 0.0, 0.05);
  // They meet after (10 - 3.6) / 6 s and stay at 2 r apart.
  EXPECT_NEAR(c[0].time, 6.4 / 6, 0.03);
  EXPECT_NEAR((w.agent_pose(1).p - w.agent_pose(2).p).norm(), 3.6, 0.05);
}

TEST(PhysicsWorld, WallsFromBounds) {
  Scene s;
  s.bounds = Bounds{-10, -10, 10, 10};
  // Each agent drives outward to its own wall: bottom 0, right 1, top 2, left 3.
  s.formations[0].agents = {agent("down", 0, -5, -90), agent("right", 5, 0, 0),
                            agent("up", 0, 5, 90), agent("left", -5, 0, 180)};
  PhysicsWorld w(s);
  const std::vector<ContactEvent> c = drive(w, std::vector<Command>(4, {4.0, 0.0}), 300);
  ASSERT_EQ(c.size(), 4u);
  std::vector<int> seen(4, 0);
  for (const ContactEvent& ev : c) {
    EXPECT_EQ(ev.other_kind, ContactEvent::Other::Wall);
    ASSERT_GE(ev.agent, 0);
    ASSERT_LT(ev.agent, 4);
    seen[ev.agent]++;
    const int expect_wall[4] = {0, 1, 2, 3};
    EXPECT_EQ(ev.other, expect_wall[ev.agent]) << "agent " << ev.agent;
    // The point is on the wall line.
    const Vec2 on_wall[4] = {Vec2(0, -10), Vec2(10, 0), Vec2(0, 10), Vec2(-10, 0)};
    EXPECT_NEAR((ev.point - on_wall[ev.agent]).norm(), 0.0, 0.05) << "agent " << ev.agent;
  }
  EXPECT_EQ(seen, std::vector<int>(4, 1));
  // Nobody left the bounds.
  for (int i = 0; i < 4; ++i) {
    const Vec2 p = w.agent_pose(i).p;
    EXPECT_LE(std::max(std::abs(p.x()), std::abs(p.y())), 10 - 1.8 + 0.05) << i;
  }
}

// Distance from point p to a box's surface (p outside the box).
double box_distance(const Obstacle& b, const Vec2& p) {
  const double a = b.angle_deg * kPi / 180;
  const Vec2 r = p - b.center;
  const Vec2 local(std::cos(a) * r.x() + std::sin(a) * r.y(),
                   -std::sin(a) * r.x() + std::cos(a) * r.y());
  const Vec2 out(std::max(std::abs(local.x()) - b.size.x() / 2, 0.0),
                 std::max(std::abs(local.y()) - b.size.y() / 2, 0.0));
  return out.norm();
}

TEST(PhysicsWorld, ClearanceToACircle) {
  Scene s;
  s.formations[0].formation.agent_radius = 1.8;
  const Obstacle c = circle(Vec2(3, 1), 1.5);
  s.obstacles = {c};
  s.formations[0].agents = {agent("A", -2, 1, 0), agent("B", 3, 5.5, 45), agent("C", 6.2, -2.1, 0),
                            agent("D", 40, 40, 0), agent("E", 3.5, 1, 0)};
  PhysicsWorld w(s);
  for (int i = 0; i < 3; ++i) {
    const Vec2 p(s.formations[0].agents[i].x, s.formations[0].agents[i].y);
    const double expect = (p - c.center).norm() - c.radius - 1.8;
    EXPECT_NEAR(w.clearance(i, 20.0), expect, 1e-3) << s.formations[0].agents[i].id;
  }
  EXPECT_NEAR(w.clearance(0, 20.0), 1.7, 1e-3);
  // Nothing within `upto`: exactly `upto`.
  EXPECT_EQ(w.clearance(3, 2.0), 2.0);
  EXPECT_EQ(w.clearance(0, 1.0), 1.0);  // the circle is 1.7 away, beyond upto
  // Overlap reports 0, not a negative distance.
  EXPECT_EQ(w.clearance(4, 20.0), 0.0);
}

TEST(PhysicsWorld, ClearanceToABox) {
  Scene s;
  s.formations[0].formation.agent_radius = 1.8;
  const Obstacle b = box(Vec2(0, -6), Vec2(4, 2), 30);
  s.obstacles = {b};
  // Facing a long side, facing a short side, and nearest to a corner.
  const Vec2 a = Vec2(std::cos(kPi / 6), std::sin(kPi / 6));   // box x axis
  const Vec2 n = Vec2(-std::sin(kPi / 6), std::cos(kPi / 6));  // box y axis
  const Vec2 pts[3] = {b.center + 0.5 * a + 4.0 * n, b.center + 5.0 * a - 0.3 * n,
                       b.center - 4.0 * a - 3.5 * n};
  for (int i = 0; i < 3; ++i)
    s.formations[0].agents.push_back(
        agent(std::string("P").append(std::to_string(i)), pts[i].x(), pts[i].y(), 0));
  PhysicsWorld w(s);
  const double expect[3] = {4.0 - 1.0 - 1.8, 5.0 - 2.0 - 1.8, std::hypot(2.0, 2.5) - 1.8};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(box_distance(b, pts[i]) - 1.8, expect[i], 1e-12);
    EXPECT_NEAR(w.clearance(i, 20.0), expect[i], 1e-3) << "point " << i;
  }
}

TEST(PhysicsWorld, ClearanceToWalls) {
  Scene s;
  s.bounds = Bounds{0, 0, 50, 40};
  s.formations[0].formation.agent_radius = 1.8;
  s.formations[0].agents = {agent("A", 10, 35, 0), agent("B", 25, 20, 0)};
  PhysicsWorld w(s);
  EXPECT_NEAR(w.clearance(0, 30.0), 5.0 - 1.8, 1e-3);
  EXPECT_NEAR(w.clearance(1, 30.0), 20.0 - 1.8, 1e-3);
  EXPECT_EQ(w.clearance(1, 10.0), 10.0);
}

}  // namespace
}  // namespace formsim
