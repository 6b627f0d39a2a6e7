// Scripted scene tests: every shipped scene runs headless and meets the
// expectations in its `expect:` block, and no scene ever sees a contact
// under the free-region planner. Generated scenes check the planner on
// worlds nobody tuned it for.
#include "formsim/generator.hpp"
#include "formsim/registry.hpp"
#include "formsim/scene/scene_io.hpp"
#include "formsim/sim/expectations.hpp"
#include "formsim/sim/simulation.hpp"
#include "formsim/sim/trace_recorder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <set>
#include <sstream>
#include <utility>

namespace formsim {
namespace {

std::string stem_of(const std::string& path) { return std::filesystem::path(path).stem().string(); }

Metrics run(const Scene& scene, std::optional<std::string> planner = {}) {
  Simulation sim(scene, {planner});
  sim.run();
  return sim.metrics();
}

class SceneRun : public ::testing::TestWithParam<std::string> {};

TEST_P(SceneRun, MeetsItsExpectations) {
  const Scene scene = load_scene_file(GetParam()).scene;
  ASSERT_TRUE(scene.expect.has_value()) << GetParam() << " has no expect: block";
  // The same check as `formsim test` makes.
  for (const std::string& unmet : unmet_expectations(*scene.expect, run(scene)))
    ADD_FAILURE() << GetParam() << ": " << unmet;
}

// No contact, and not by standing still: the leaders went their way and
// arrived, unless the scene expects the goal to be found unreachable.
TEST_P(SceneRun, NoContactsUnderFreeRegion) {
  const Scene scene = load_scene_file(GetParam()).scene;
  const Metrics m = run(scene, "free_region");
  EXPECT_EQ(m.contacts, 0);
  EXPECT_GT(m.min_clearance, 0.0);
  EXPECT_GT(m.path_length, 20.0);
  if (scene.expect && scene.expect->outcome == "unreachable")
    EXPECT_EQ(m.outcome, "unreachable");
  else
    EXPECT_TRUE(m.reached_goal);
}

// Every planner variant is a real configuration: no contact, and the goal
// reached unless the scene's file says otherwise with the reason.
enum class Variant { PaperTest, CircleRegion, RouteGrid };

void expect_clean_under(const std::string& file, Variant variant) {
  Scene scene = load_scene_file(file).scene;
  auto apply = [&](LeaderSpec& l) {
    if (variant == Variant::PaperTest)
      l.free_region_test = RegionTest::Paper;
    else if (variant == Variant::CircleRegion)
      l.free_region_shape = RegionShape::Circle;
    else
      l.route = RouteKind::Grid;
  };
  for (FormationEntry& f : scene.formations) apply(f.leader);
  const ExpectUnder under = !scene.expect                      ? ExpectUnder{}
                            : variant == Variant::PaperTest    ? scene.expect->paper_test
                            : variant == Variant::CircleRegion ? scene.expect->circle_region
                                                               : scene.expect->route_grid;
  const Metrics m = run(scene);
  EXPECT_EQ(m.contacts, 0);
  // A scene whose goal cannot be reached says so in its expect block.
  const bool reachable =
      !scene.expect || scene.expect->outcome.value_or("reached") != "unreachable";
  EXPECT_EQ(m.reached_goal, under.reached_goal.value_or(reachable)) << under.reason;
}

TEST_P(SceneRun, CleanUnderThePaperTest) { expect_clean_under(GetParam(), Variant::PaperTest); }
TEST_P(SceneRun, CleanUnderTheCircleRegion) {
  expect_clean_under(GetParam(), Variant::CircleRegion);
}
TEST_P(SceneRun, CleanUnderTheRoute) { expect_clean_under(GetParam(), Variant::RouteGrid); }

INSTANTIATE_TEST_SUITE_P(Shipped, SceneRun, ::testing::ValuesIn(registry::shipped_scene_files()),
                         [](const auto& info) {
                           std::string name = stem_of(info.param);
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

// The paper's Figures 5 and 6: the leader alone passes without changing its
// plan but its followers hit obstacles; the formation takes longer, touches nothing.
// Figures 5 and 6 under both sensor models. Leader-only keeps its plan: its
// path is nearly the straight line (the points model's map of the gate posts
// is a little fatter than the posts, so the leader strays a little more).
void expect_figures_5_and_6(SensorModel model, double straightness) {
  Scene scene = registry::shipped("paper");
  scene.formations[0].leader.sensor.model = model;
  const Metrics alone = run(scene, "leader_only");
  const Metrics formation = run(scene, "free_region");
  EXPECT_GT(alone.contacts, 0);
  EXPECT_EQ(formation.contacts, 0);
  ASSERT_TRUE(formation.reached_goal);
  ASSERT_TRUE(alone.time_to_goal.has_value());
  EXPECT_GT(*formation.time_to_goal, *alone.time_to_goal);
  const double straight = (scene.formations[0].leader.goal -
                           Vec2(scene.formations[0].agents[0].x, scene.formations[0].agents[0].y))
                              .norm();
  EXPECT_LT(alone.path_length, straightness * straight);
  EXPECT_GT(formation.path_length, 1.05 * straight);
}

TEST(PaperFigures, LeaderOnlyTouchesFreeRegionDoesNot) {
  expect_figures_5_and_6(SensorModel::Points, 1.04);
}
TEST(PaperFigures, LeaderOnlyTouchesFreeRegionDoesNotUnderTheOracle) {
  expect_figures_5_and_6(SensorModel::Oracle, 1.02);
}

// Random solvable scenes: zero contacts in every one, the goal
// reached in >= 95%, the formation held (rms error <= 0.05 of d).
// Runs generated scenes [first, first + count) under free_region, each with
// no contact and a formation error rms of at most 0.05 d; returns how many
// reached their goal.
int reached_cleanly(int first, int count, double noise, double bearing_deg, double dropout) {
  int reached = 0;
  for (int seed = first; seed < first + count; ++seed) {
    Scene scene = registry::generated_scene(static_cast<std::uint64_t>(seed));
    EXPECT_NO_THROW(validate_scene(scene, scene.name)) << scene.name;
    scene.formations[0].leader.sensor.noise = noise;
    scene.formations[0].leader.sensor.bearing_noise_deg = bearing_deg;
    scene.formations[0].leader.sensor.dropout = dropout;
    const Metrics m = run(scene, "free_region");
    EXPECT_EQ(m.contacts, 0) << scene.name;
    EXPECT_LE(m.formation_error_rms, 0.05) << scene.name;
    reached += m.reached_goal ? 1 : 0;
    if (!m.reached_goal) std::cout << scene.name << ": goal not reached\n";
  }
  return reached;
}

TEST(GeneratedScenes, ZeroContactsAndTheGoalNearlyAlways) {
  EXPECT_GE(reached_cleanly(1, 60, 0, 0, 0), 57);  // 95%
}

// The same with the noise of a real range sensor on other seeds: the map
// built from noisy, dropping returns keeps every run clean.
TEST(GeneratedScenes, ZeroContactsAndTheGoalNearlyAlwaysWithSensorNoise) {
  // 90%; over 100 other scenes times five seeds, 489 of 500 (docs/limits.md).
  EXPECT_GE(reached_cleanly(301, 60, 0.5, 0.5, 0.02), 54);
}

// The traps family (gates, pockets, walls with doors the formation does not
// fit) with the route layer: every run clean, the goal nearly always reached,
// and never a run left to time out without a verdict.
TEST(TrapsScenes, TheRouteGoesRoundEveryTrapCleanly) {
  int reached = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    Scene scene = registry::traps_scene(seed);
    EXPECT_NO_THROW(validate_scene(scene, scene.name)) << scene.name;
    scene.formations[0].leader.route = RouteKind::Grid;
    const Metrics m = run(scene, "free_region");
    EXPECT_EQ(m.contacts, 0) << scene.name;
    EXPECT_LE(m.formation_error_rms, 0.05) << scene.name;
    EXPECT_NE(m.outcome, "unreachable") << scene.name;  // each is solvable by construction
    reached += m.reached_goal ? 1 : 0;
  }
  EXPECT_GE(reached, 19);
}

// Round a wall whose one door the formation does not fit: Table 1 alone
// heads for the door and has to find its way round from there; the route
// goes round at once, and arrives sooner.
TEST(RouteLayer, GoesRoundAWallSoonerThanTable1Alone) {
  Scene scene = registry::shipped("wall-door");
  const Metrics with_route = run(scene);
  scene.formations[0].leader.route = RouteKind::None;
  const Metrics alone = run(scene);
  ASSERT_TRUE(with_route.time_to_goal && alone.time_to_goal);
  EXPECT_EQ(with_route.contacts, 0);
  EXPECT_EQ(alone.contacts, 0);
  EXPECT_LT(*with_route.time_to_goal, *alone.time_to_goal);
}

// Reshaped for the door, arrived without a contact, and re-formed before the goal.
void expect_reshaped_and_arrived(const Metrics& m) {
  EXPECT_TRUE(m.reached_goal);
  EXPECT_EQ(m.contacts, 0);
  EXPECT_GE(m.reshapes, 1);
  EXPECT_GT(m.reshaped_time, 0);
  EXPECT_LT(m.reshaped_time, m.sim_time);
}

// A wall with a door the formation fits only shrunk, and no way round:
// formation.reshape: scale passes it and grows back after; rigid, it does not
// reach the goal; neither touches anything.
TEST(Reshape, ScaleShrinksThroughADoorTheRigidFormationDoesNotPass) {
  Scene scene = registry::shipped("door-reshape");
  const Metrics scaled = run(scene);
  expect_reshaped_and_arrived(scaled);
  EXPECT_LE(scaled.formation_error_rms, 0.05);
  scene.formations[0].formation.reshape = ReshapeKind::None;
  const Metrics rigid = run(scene);
  EXPECT_FALSE(rigid.reached_goal);
  EXPECT_EQ(rigid.outcome, "unreachable");  // once the wall is seen end to end
  EXPECT_EQ(rigid.contacts, 0);
  EXPECT_EQ(rigid.reshapes, 0);
  EXPECT_EQ(rigid.reshaped_time, 0);
}

// The same door as a column: the followers fall in behind the leader in
// the order they stand, pass, and re-form; nobody touches anyone.
TEST(Reshape, ColumnFallsInBehindTheLeaderThroughTheDoor) {
  Scene scene = registry::shipped("door-reshape");
  scene.formations[0].formation.reshape = ReshapeKind::Column;
  const Metrics m = run(scene);
  expect_reshaped_and_arrived(m);
  EXPECT_EQ(m.contacts_agent_agent, 0);
}

// A corridor narrower than the triangle through a block from wall to wall:
// as a column it passes and re-forms; rigid, the route says unreachable.
TEST(Reshape, ColumnPassesACorridorTheRigidFormationCannot) {
  Scene scene = registry::shipped("corridor-reshape");
  ASSERT_EQ(scene.formations[0].formation.reshape, ReshapeKind::Column);
  const Metrics column = run(scene);
  expect_reshaped_and_arrived(column);
  EXPECT_EQ(column.contacts_agent_agent, 0);
  scene.formations[0].formation.reshape = ReshapeKind::None;
  const Metrics rigid = run(scene);
  EXPECT_EQ(rigid.outcome, "unreachable");
  EXPECT_EQ(rigid.contacts, 0);
  EXPECT_EQ(rigid.reshapes, 0);
}

// The paper's scene as a column goes through a gate instead of over the
// gates, on a shorter path than the rigid triangle, touching nothing; with
// reshape none the same scene is the paper's, trace for trace.
TEST(Reshape, ThePaperSceneAsAColumnTakesAShorterWay) {
  const Scene column_scene = registry::shipped("paper-column");
  const Metrics column = run(column_scene);
  const Metrics rigid = run(registry::shipped("paper"));
  expect_reshaped_and_arrived(column);
  ASSERT_TRUE(rigid.reached_goal);
  EXPECT_LT(column.path_length, rigid.path_length);
  EXPECT_EQ(column.contacts, 0);
}

// The shipped diamond, line abreast and wedge through the same door as a
// column: each falls in behind the leader and re-forms with its agents
// never nearer each other than their disks plus epsilon / 2, so none
// crossed another's way to its place.
TEST(Reshape, EveryShippedShapeFallsInAsAColumnWithoutCrossing) {
  const Scene door = registry::shipped("door-reshape");
  for (const char* name : {"formation-diamond", "formation-line-abreast", "formation-wedge"}) {
    const Scene shape = registry::shipped(name);
    Scene scene = door;
    scene.formations[0].formation.spacing = shape.formations[0].formation.spacing;
    scene.formations[0].formation.reshape = ReshapeKind::Column;
    scene.formations[0].agents = shape.formations[0].agents;
    double rear = scene.formations[0].agents[0].x;
    for (const AgentSpec& a : scene.formations[0].agents) rear = std::min(rear, a.x);
    const Vec2 shift(5 - rear,
                     110 - scene.formations[0].agents[0].y);  // the rearmost 5 from the west wall
    for (AgentSpec& a : scene.formations[0].agents) {
      a.x += shift.x();
      a.y += shift.y();
    }
    ASSERT_NO_THROW(validate_scene(scene, name));
    Simulation sim(scene, {});
    double nearest = 1e9;
    while (!sim.finished()) {
      sim.step();
      const auto& agents = sim.frame().agents;
      for (std::size_t i = 0; i < agents.size(); ++i)
        for (std::size_t j = i + 1; j < agents.size(); ++j)
          nearest = std::min(nearest, (agents[i].p - agents[j].p).norm());
    }
    const Metrics m = sim.metrics();
    expect_reshaped_and_arrived(m);
    EXPECT_GT(nearest, 2 * scene.formations[0].formation.agent_radius +
                           0.5 * scene.formations[0].formation.epsilon)
        << name;
  }
}

// The frames carry the commanded shape while it is reshaped, for the
// renderer and the plot: the leader's own slot where the leader is, the
// followers' closer together than the scene's spacing; none before or after.
TEST(Reshape, TheFramesShowTheCommandedShapeWhileReshaped) {
  const Scene scene = registry::shipped("door-reshape");
  Simulation sim(scene, SimOptions{{}, true});
  EXPECT_TRUE(sim.frame().planners.front().commanded_slots.empty());
  double closest = scene.formations[0].formation.spacing;
  int shown = 0;
  while (!sim.finished()) {
    sim.step();
    const Frame& f = sim.frame();
    const std::vector<Vec2>& slots = f.planners.front().commanded_slots;
    if (slots.empty()) continue;
    ++shown;
    ASSERT_EQ(slots.size(), scene.formations[0].agents.size());
    EXPECT_LT((slots[0] - f.agents[0].p).norm(), 1e-9);
    closest = std::min(closest, (slots[1] - slots[2]).norm());
  }
  EXPECT_GT(shown, 100);
  EXPECT_LT(closest, 0.6 * scene.formations[0].formation.spacing);
  EXPECT_TRUE(sim.metrics().reached_goal);
  EXPECT_TRUE(sim.frame().planners.front().commanded_slots.empty());  // grown back before the goal
}

// A goal walled in: the run ends early with its verdict, well before duration.
TEST(RouteLayer, AWalledInGoalEndsTheRunAsUnreachable) {
  const Scene scene = registry::shipped("walled-goal");
  const Metrics m = run(scene);
  EXPECT_EQ(m.outcome, "unreachable");
  EXPECT_FALSE(m.reached_goal);
  EXPECT_LT(m.sim_time, 0.75 * scene.time.duration);
  EXPECT_EQ(m.contacts, 0);
}

// longest_stall: in a maze (generate --family mazes, seed 543) Table 1
// alone drives into a dead end and turns round in place there, 11 s without
// progress; the route leads round it without a stop.
TEST(RouteLayer, LongestStallShowsTheTurnRoundInADeadEnd) {
  Scene routed = registry::mazes_scene(543);
  routed.time.seed = 1;
  routed.formations[0].leader.route = RouteKind::Grid;
  const Metrics m = run(routed);
  ASSERT_TRUE(m.reached_goal);
  EXPECT_LT(m.longest_stall, 5.0);
  Scene local = routed;
  local.formations[0].leader.route = RouteKind::None;
  const Metrics stood = run(local);
  EXPECT_GT(stood.longest_stall, 10.0);
  EXPECT_LT(stood.longest_stall, stood.sim_time);
  EXPECT_NE(to_json(stood).find("\"longest_stall\""), std::string::npos);
}

// In a maze's corner (generate --family mazes, seed 509) Table 1 alone
// turns round in place, with nothing moving in sight: at the followers'
// whole speed share the turn takes 5.5 s, where at half of it the
// formation stood 19 s.
TEST(Table1Recovery, ATurnRoundInPlaceWithNothingMovingIsNoStall) {
  Scene maze = registry::mazes_scene(509);
  maze.time.seed = 1;
  const Metrics m = run(maze);
  ASSERT_TRUE(m.reached_goal);
  EXPECT_EQ(m.contacts, 0);
  EXPECT_LT(m.longest_stall, 10.0);
}

// A turn round in place in a maze's dead end (generate --family mazes, seed
// 522) is finished on its heading: left 40 degrees short for an arc onto the
// same heading, the formation soon stops again to turn the rest (two stops).
// The leader comes to rest once in the whole run.
TEST(Table1Recovery, ATurnRoundInPlaceIsOneStop) {
  Scene maze = registry::mazes_scene(522);
  maze.time.seed = 1;
  Simulation sim(maze);
  int stops = 0;
  double last_v = 0;  // starting from rest is no stop
  while (!sim.finished()) {
    sim.step();
    const double v = sim.frame().agents[0].v;
    if (v == 0 && last_v > 0) ++stops;
    last_v = v;
  }
  EXPECT_TRUE(sim.metrics().reached_goal);
  EXPECT_EQ(sim.metrics().contacts, 0);
  EXPECT_EQ(stops, 1);
}

// leader.nearer_heading_deg: in mazes (generate --family mazes, seeds 628,
// 6000 and 6003) Table 1 alone drives on past a door beside the formation,
// or back through the one just passed, at full speed (its turn into the
// door too wide), and times out; at 45 it takes the nearer heading at half
// speed, and each reaches the goal without a contact.
TEST(Table1, ANearerHeadingAtHalfSpeedTakesTheDoorBeside) {
  for (std::uint64_t seed : {628, 6000, 6003}) {
    Scene maze = registry::mazes_scene(seed);
    maze.time.seed = 1;
    EXPECT_EQ(run(maze).outcome, "timed_out") << maze.name;
    maze.formations[0].leader.nearer_heading_deg = 45;
    const Metrics m = run(maze);
    EXPECT_TRUE(m.reached_goal) << maze.name;
    EXPECT_EQ(m.contacts, 0) << maze.name;
  }
}

// A limit of Table 1 alone (docs/limits.md): just through a maze's first
// door (generate --family mazes, seeds 612, 628 and 663), the formation
// goes back through it, and the run times out. In 612 its rear is still in
// the door, no turn toward the next door is clear yet, and the clear turn
// in place nearest the goal's direction is a turn round. With the route
// each reaches the goal.
TEST(Table1Limits, JustThroughADoorTheFormationCanTurnBackThroughIt) {
  for (std::uint64_t seed : {612, 628, 663}) {
    Scene maze = registry::mazes_scene(seed);
    maze.time.seed = 1;
    const double wall = maze.obstacles.front().center.x();
    Simulation sim(maze);
    bool through = false, back = false;
    while (!sim.finished()) {
      sim.step();
      const double x = sim.frame().agents[0].p.x();
      through = through || x > wall + 5;
      back = back || (through && x < wall);
    }
    EXPECT_TRUE(back) << maze.name;
    EXPECT_EQ(sim.metrics().outcome, "timed_out") << maze.name;
    EXPECT_EQ(sim.metrics().contacts, 0) << maze.name;
    maze.formations[0].leader.route = RouteKind::Grid;
    EXPECT_TRUE(run(maze).reached_goal) << maze.name;
  }
}

// A limit (docs/limits.md): five-agent wedges squeezed between the arena's
// wall and a post beside their goal (generate --family shapes, seeds 2134,
// 2212 and 2236) pass it just outside the tolerance, and time out: their
// rear rank follows the front rank, and a chain is not backed onto its goal.
TEST(Table1Limits, AWedgeSqueezedBesideItsGoalPassesItJustOutsideTheTolerance) {
  for (std::uint64_t seed : {2134, 2212, 2236}) {
    Scene scene = registry::shapes_scene(seed);
    scene.time.seed = 1;
    ASSERT_EQ(scene.formations[0].agents.size(), 5u) << scene.name;
    const FormationEntry& f = scene.formations[0];
    Simulation sim(scene);
    double nearest = std::numeric_limits<double>::infinity();
    while (!sim.finished()) {
      sim.step();
      nearest = std::min(nearest, (sim.frame().agents[0].p - f.leader.goal).norm());
    }
    EXPECT_GT(nearest, f.leader.goal_tolerance) << scene.name;
    EXPECT_LT(nearest, 1.15 * f.leader.goal_tolerance) << scene.name;  // 2.1 to 2.2
    EXPECT_EQ(sim.metrics().outcome, "timed_out") << scene.name;
    EXPECT_EQ(sim.metrics().contacts, 0) << scene.name;
  }
}

// Formations that Table 1's recovery alone left standing for the rest of the
// run: a triangle facing the end of a pocket's arm 11 beyond its free region
// (generate --family pockets, seed 629), where any turn in place swings the
// region's front corners over the arm; a diamond with its rear agent 3.2 from
// the arena's wall and a post ahead (--family shapes, seed 699). Still
// stopped a recover_after into the recovery, the deep recovery holds all a
// turn could swing over, and both go on.
TEST(Table1Recovery, ADeepRecoveryFreesWhatTheRegionsTurnSwingsOver) {
  for (Scene scene : {registry::pockets_scene(629), registry::shapes_scene(699)}) {
    scene.time.seed = 1;
    const Metrics m = run(scene);
    EXPECT_TRUE(m.reached_goal) << scene.name;
    EXPECT_EQ(m.contacts, 0) << scene.name;
    EXPECT_LT(m.longest_stall, 20.0) << scene.name;  // 15.3 and 8.5 s
  }
}

// A diamond starting with its rear agent 3.2 from the arena's wall and a
// box 25 ahead (generate --family shapes, seeds 2031 and 2283): no free
// region, no turn in place, no way back. A region's length is 44, and the
// longest clear way ahead 21 of it, so following the boundary it stood for
// the whole run. In the deep recovery it drives on a segment's length or
// more, and goes on.
TEST(Table1Recovery, ALongFormationAgainstTheArenasWallDrivesOnInTheDeepRecovery) {
  for (std::uint64_t seed : {2031, 2283}) {
    Scene scene = registry::shapes_scene(seed);
    scene.time.seed = 1;
    ASSERT_EQ(scene.formations[0].agents.size(), 4u);  // the diamond
    const Metrics m = run(scene);
    EXPECT_TRUE(m.reached_goal) << scene.name;
    EXPECT_EQ(m.contacts, 0) << scene.name;
    EXPECT_LT(m.longest_stall, 20.0) << scene.name;  // 11.7 and 15.4 s
  }
}

// A formation facing the arena's wall 11 ahead (at x = 271), its leader at
// (260, 100), `agents` its YAML list, its goal (gx, gy).
Scene beside_the_wall(double spacing, const std::string& agents, double gx, double gy) {
  std::ostringstream yaml;
  yaml << "version: 1\nname: goal-behind\ntime: {dt: 0.01, duration: 30, seed: 1}\n"
       << "bounds: [0, 0, 271, 200]\n"
       << "formation: {spacing: " << spacing
       << ", epsilon: 3, agent_radius: 1.8, max_speed: 10}\nagents:\n"
       << agents << "leader: {speed: 5, goal: [" << gx << ", " << gy
       << "], goal_tolerance: 2, planner: free_region}\n";
  return load_scene_string(yaml.str()).scene;
}

// A goal just passed, beside the arena's wall: a line abreast whose wings
// reach 15 either side of the leader, 11 from the wall, cannot turn round;
// without backing it stands for the whole run. With the goal behind it,
// straight or 14-15 degrees off, the leader backs onto it along the circle
// through it.
TEST(Table1Reverse, BacksOntoAGoalJustPassedWhereItCannotTurnRound) {
  const std::string abreast = R"(  - {id: A1, role: leader, pose: [260, 100, 0]}
  - {id: A2, role: sbc, leader: A1, pose: [260, 115, 0]}
  - {id: A3, role: sbc, leader: A1, pose: [260, 85, 0]}
)";
  for (const auto& [gx, gy] : {std::pair{248.0, 100.0}, {248.0, 103.0}, {238.0, 106.0}}) {
    const Metrics m = run(beside_the_wall(15, abreast, gx, gy));
    EXPECT_TRUE(m.reached_goal) << gx << ", " << gy;
    EXPECT_LT(m.time_to_goal, 10.0) << gx << ", " << gy;  // 4.3, 4.5 and 8.7 s
    EXPECT_EQ(m.contacts, 0);
    EXPECT_LT(m.formation_error_max, 0.1);  // 0, 0 and 0.07
  }
}

// A chain is not backed (its followers settle off their slots backing): a
// column in the same spot stands where the line abreast backed.
TEST(Table1Reverse, AChainIsNotBacked) {
  Scene scene = beside_the_wall(12, R"(  - {id: A1, role: leader, pose: [260, 100, 0]}
  - {id: A2, role: sbc, leader: A1, pose: [248, 100, 0]}
  - {id: A3, role: sbc, leader: A2, pose: [236, 100, 0]}
)",
                                228, 100);
  scene.time.duration = 5;
  Simulation sim(scene);
  double slowest = 0;
  while (!sim.finished()) {
    sim.step();
    slowest = std::min(slowest, sim.frame().agents[0].v);
  }
  EXPECT_GE(slowest, 0.0);
  EXPECT_FALSE(sim.metrics().reached_goal);
  EXPECT_EQ(sim.metrics().contacts, 0);
}

// The same on generated scenes (--family shapes, seeds 2042, 2114 and 2132):
// a line abreast whose goal lies 20 from the arena's wall passes it, missing
// it by 2.1 to 3 units, and ends beside the wall unable to turn round;
// without backing onto the goal it times out backing out and driving in.
TEST(Table1Reverse, ALineAbreastBacksOntoTheGoalItPassedBesideTheWall) {
  for (std::uint64_t seed : {2042, 2114, 2132}) {
    Scene scene = registry::shapes_scene(seed);
    scene.time.seed = 1;
    ASSERT_EQ(scene.formations[0].agents.size(), 3u);
    const Metrics m = run(scene);
    EXPECT_TRUE(m.reached_goal) << scene.name;
    EXPECT_EQ(m.contacts, 0) << scene.name;
    EXPECT_LT(m.longest_stall, 10.0) << scene.name;  // 4.9, 3.6 and 2.7 s
  }
}

// Formations that can neither drive on nor turn in place where they stand,
// and without a back-out stand there for the rest of the run: a triangle at
// the end of a corridor, against its walls (generate --family mazes, seed
// 603, under the route). Still stopped a recover_after into the deep
// recovery, the leader backs out straight, and it goes on. A wedge whose
// rear rank follows the front rank by SBC (--family shapes, seed 521) backs
// out only while its followers stay near their slots: backing, a
// follower's heading under eqs. (2)-(3) is unstable, and backed on, its
// rear agents meet each other.
TEST(Table1Recovery, BacksOutWhereItCanNeitherDriveNorTurn) {
  Scene maze = registry::mazes_scene(603);
  maze.formations[0].leader.route = RouteKind::Grid;
  for (Scene scene : {maze, registry::shapes_scene(521)}) {
    scene.time.seed = 1;
    const Metrics m = run(scene);
    EXPECT_TRUE(m.reached_goal) << scene.name;
    EXPECT_EQ(m.contacts, 0) << scene.name;
    EXPECT_LT(m.longest_stall, 20.0) << scene.name;  // 8.2 and 15.0 s
  }
}

// Followers as they are: a wedge whose rear rank follows the front rank by
// SBC, its bearing to the front agent's own heading (eq. 2 as written,
// formation.chain_bearing: leader), swings off its slots in turns. The rigid
// free region alone lets a rear agent touch a post; predicting each
// follower by its own law keeps them all clear, and the formation gets
// through.
TEST(FollowerPrediction, KeepsAChainedWedgesRearRankOffThePosts) {
  Scene scene = registry::shapes_scene(539);
  ASSERT_EQ(scene.formations[0].agents.size(), 5u);
  ASSERT_EQ(scene.formations[0].agents[3].leaders,
            std::vector<std::string>{"A2"});  // the SBC rear rank
  ASSERT_TRUE(scene.formations[0].leader.predict_followers);
  scene.formations[0].formation.chain_bearing = ChainBearing::Leader;
  const Metrics predicted = run(scene);
  EXPECT_EQ(predicted.contacts, 0);
  EXPECT_TRUE(predicted.reached_goal);
  scene.formations[0].leader.predict_followers = false;
  const Metrics rigid = run(scene);
  EXPECT_GT(rigid.contacts_agent_obstacle, 0);
}

// A wedge whose rear rank follows the front rank by SBC (generate --family
// shapes, seed 521). Eq. (2) leaves a follower's heading free: in a turn in
// place a front agent moves sideways about the leader, and standing, its
// heading stays wherever the turn left it. A rear agent keeping its bearing
// to that heading swings round with it (formation error up to 0.94 d); kept
// in the formation leader's frame, the rear rank holds its slots.
TEST(ChainBearing, AWedgesRearRankHoldsItsSlotsInTheFormationLeadersFrame) {
  Scene scene = registry::shapes_scene(521);
  scene.time.seed = 1;
  ASSERT_EQ(scene.formations[0].agents[3].leaders, std::vector<std::string>{"A2"});
  ASSERT_EQ(scene.formations[0].formation.chain_bearing, ChainBearing::Formation);
  const Metrics framed = run(scene);
  scene.formations[0].formation.chain_bearing = ChainBearing::Leader;
  const Metrics eq2 = run(scene);
  for (const Metrics* m : {&framed, &eq2}) {
    EXPECT_TRUE(m->reached_goal);
    EXPECT_EQ(m->contacts, 0);
  }
  EXPECT_LT(framed.formation_error_rms, 0.05);  // 0.022
  EXPECT_LT(framed.formation_error_max, 0.3);   // 0.17
  EXPECT_GT(eq2.formation_error_rms, 0.05);     // 0.083
  EXPECT_GT(eq2.formation_error_max, 0.5);      // 0.94
}

// The scaling benchmarks' formations (3, 30, 300 agents) must pass the
// same validation as a user's scene, SSC conditioning included; a bench that
// aborts on its own scene measures nothing.
TEST(ScalingScenes, EveryBenchmarkSizeValidates) {
  for (int agents : {3, 30, 300})
    for (int obstacles : {10, 1000}) {
      const Scene s = registry::scaling_scene(agents, obstacles);
      EXPECT_EQ(static_cast<int>(s.formations[0].agents.size()), agents);
      EXPECT_EQ(static_cast<int>(s.obstacles.size()), obstacles);
      EXPECT_NO_THROW(validate_scene(s, s.name)) << s.name;
    }
}

// The README's scene example is a valid scene that runs clean to its goal.
TEST(ReadmeScene, TheExampleLoadsAndArrivesWithoutContact) {
  std::ifstream in(std::string(FORMSIM_SCENES_DIR) + "/../README.md");
  ASSERT_TRUE(in) << "README.md";
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t section = text.find("## Scene format");
  ASSERT_NE(section, std::string::npos);
  const std::size_t open = text.find("```yaml\n", section);
  ASSERT_NE(open, std::string::npos);
  const std::size_t body = open + 8, close = text.find("```", body);
  ASSERT_NE(close, std::string::npos);
  const Scene scene = load_scene_string(text.substr(body, close - body), "README.md").scene;
  EXPECT_EQ(scene.name, "my-scene");
  ASSERT_EQ(scene.formations[0].agents.size(), 3u);
  EXPECT_EQ(scene.obstacles.size(), 3u);
  const Metrics m = run(scene);
  EXPECT_EQ(m.contacts, 0);
  EXPECT_TRUE(m.reached_goal);
}

// Every family of `formsim generate`: valid scenes named FAMILY-SEED, the
// same for the same seed, another for the next.
TEST(GeneratedFamilies, ValidRepeatableAndNamedForTheirFamily) {
  for (const registry::Family& f : registry::families()) {
    const std::string prefix =
        std::string(f.name) == "open" ? "generated-" : std::string(f.name) + "-";
    for (std::uint64_t seed = 1; seed <= 12; ++seed) {
      const Scene s = f.make(seed);
      EXPECT_NO_THROW(validate_scene(s, s.name)) << s.name;
      EXPECT_EQ(s.name, prefix + std::to_string(seed));
      EXPECT_EQ(save_scene_string(s), save_scene_string(f.make(seed))) << s.name;
      EXPECT_NE(save_scene_string(s), save_scene_string(f.make(seed + 1))) << s.name;
    }
  }
}

// shapes: the six formations in turn, by seed; moving: patrols that move;
// mazes: walls from edge to edge.
TEST(GeneratedFamilies, EachFamilyHoldsWhatItSays) {
  std::set<std::size_t> sizes;
  for (std::uint64_t seed = 0; seed < 6; ++seed)
    sizes.insert(registry::shapes_scene(seed).formations[0].agents.size());
  EXPECT_EQ(sizes, (std::set<std::size_t>{3, 4, 5}));
  EXPECT_EQ(registry::shapes_scene(4).formations[0].agents[3].role,
            Role::Ssc);  // wedge, SSC rear rank
  EXPECT_EQ(registry::shapes_scene(5).formations[0].agents[3].role,
            Role::Sbc);  // wedge, SBC rear rank
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    int patrols = 0;
    for (const Obstacle& o : registry::moving_scene(seed).obstacles) patrols += o.motion ? 1 : 0;
    EXPECT_GE(patrols, 1);
    const Scene maze = registry::mazes_scene(seed);
    double wall = 0;  // the wall length at the first wall's x
    for (const Obstacle& o : maze.obstacles)
      if (o.center.x() == maze.obstacles.front().center.x()) wall += o.size.y();
    const double door = maze.bounds->ymax - maze.bounds->ymin - wall;
    const FormationSpec& f = maze.formations[0].formation;
    EXPECT_GT(door, f.spacing + 2 * (f.agent_radius + f.epsilon) + 8);
  }
}

// Pockets on the way, default settings: every run clean and arrived.
TEST(GeneratedFamilies, PocketsAreLeftCleanly) {
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const Metrics m = run(registry::pockets_scene(seed), "free_region");
    EXPECT_EQ(m.contacts, 0) << seed;
    EXPECT_TRUE(m.reached_goal) << seed;
  }
}

TEST(GeneratedScenes, SameSeedSameScene) {
  EXPECT_EQ(save_scene_string(registry::generated_scene(7)),
            save_scene_string(registry::generated_scene(7)));
  EXPECT_NE(save_scene_string(registry::generated_scene(7)),
            save_scene_string(registry::generated_scene(8)));
}

}  // namespace
}  // namespace formsim

namespace formsim {
namespace {

std::string trace_of(Scene scene) {
  Simulation sim(std::move(scene));
  TraceRecorder trace(sim);
  sim.add_observer(&trace);
  for (int i = 0; i < 300; ++i) sim.step();
  return trace.csv();
}

// Seeds mean something: start jitter and sensor noise follow
// time.seed, and the same seed gives the same trace bit for bit.
TEST(Seeds, DriveStartJitterAndSensorNoise) {
  Scene scene = registry::shipped("paper");
  scene.formations[0].formation.start_jitter = 2;
  scene.formations[0].leader.sensor.noise = 0.5;
  const std::string a = trace_of(scene);
  EXPECT_EQ(a, trace_of(scene));
  Scene other = scene;
  other.time.seed = scene.time.seed + 1;
  EXPECT_NE(a, trace_of(other));
  // Each alone: the seed moves the jittered start, and the noisy returns.
  for (const bool jitter : {true, false}) {
    Scene one = registry::shipped("paper");
    if (jitter)
      one.formations[0].formation.start_jitter = 2;
    else
      one.formations[0].leader.sensor.noise = 0.5;
    Scene reseeded = one;
    reseeded.time.seed = one.time.seed + 1;
    EXPECT_NE(trace_of(one), trace_of(reseeded)) << (jitter ? "start_jitter" : "sensor noise");
  }
  Scene calm = scene;
  calm.formations[0].formation.start_jitter = 0;
  calm.formations[0].leader.sensor.noise = 0;
  Scene calm_other = calm;
  calm_other.time.seed = calm.time.seed + 1;
  // Without noise or jitter the seed changes nothing.
  EXPECT_EQ(trace_of(calm), trace_of(calm_other));
}

TEST(Seeds, RandomnessKeysRoundTrip) {
  Scene scene = registry::shipped("paper");
  EXPECT_EQ(save_scene_string(scene).find("noise"), std::string::npos);
  scene.formations[0].formation.start_jitter = 1.5;
  scene.formations[0].leader.sensor.noise = 0.25;
  const std::string text = save_scene_string(scene);
  const Scene back = load_scene_string(text).scene;
  EXPECT_EQ(back.formations[0].formation.start_jitter, 1.5);
  EXPECT_EQ(back.formations[0].leader.sensor.noise, 0.25);
  EXPECT_EQ(save_scene_string(back), text);
}

TEST(Seeds, JitteredStartStaysValid) {
  Scene scene = registry::shipped("paper");
  scene.formations[0].formation.start_jitter = 5;  // followers start 5 units from the left wall
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    scene.time.seed = seed;
    Simulation sim(scene);
    for (const AgentFrame& a : sim.frame().agents)
      EXPECT_GT(a.p.x(), scene.formations[0].formation.agent_radius);
  }
}

}  // namespace
}  // namespace formsim
