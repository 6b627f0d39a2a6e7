// Several formations in one scene: the loader and saver, the
// formation entries and their defaults, each leader sensing only the other
// formations' agents, the per-formation metrics, and that a
// single-formation scene runs exactly as before.
#include "formsim/scene/formations.hpp"
#include "formsim/physics/world.hpp"
#include "formsim/registry.hpp"
#include "formsim/scene/scene_io.hpp"
#include "formsim/sensing/obstacle_memory.hpp"
#include "formsim/sensing/range_sensor.hpp"
#include "formsim/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <string>

namespace formsim {
namespace {

Scene crossing() { return registry::shipped("multi-crossing"); }

TEST(Formations, LoadsEachFormationWithTheTopLevelFormationByDefault) {
  const Scene s = crossing();
  ASSERT_EQ(s.formations.size(), 2u);
  EXPECT_FALSE(s.single_spelling);
  const FormationEntry& b = s.formations[1];
  ASSERT_EQ(b.agents.size(), 3u);
  EXPECT_EQ(b.agents[0].id, "B1");
  EXPECT_EQ(b.leader.goal, Vec2(140, 280));
  EXPECT_FALSE(b.own_formation);
  EXPECT_EQ(b.formation.spacing, s.formation.spacing);
  EXPECT_EQ(first_agent(s, 1), 3u);
  ASSERT_EQ(all_agents(s).size(), 6u);
  EXPECT_EQ(all_agents(s)[3].id, "B1");
  // A top-level formation key reaches every entry without a block of its own.
  const std::string text = save_scene_string(s);
  const Scene set = load_scene_string(text, "x.yaml", {"formation.epsilon=4.5"}).scene;
  for (const FormationEntry& e : set.formations) EXPECT_EQ(e.formation.epsilon, 4.5);
}

TEST(Formations, OwnFormationBlockRoundTrips) {
  Scene s = crossing();
  s.formations[1].own_formation = true;
  s.formations[1].formation.epsilon = 4;
  s.formations[1].leader.speed = 4;
  const std::string text = save_scene_string(s);
  const Scene back = load_scene_string(text).scene;
  EXPECT_EQ(save_scene_string(back), text);
  ASSERT_TRUE(back.formations[1].own_formation);
  EXPECT_EQ(back.formations[1].formation.epsilon, 4);
  EXPECT_FALSE(back.formations[0].own_formation);
  EXPECT_EQ(back.formations[0].formation.epsilon, s.formation.epsilon);
  EXPECT_EQ(back.formations[1].leader.speed, 4);
  // Top-level formation keys reach formation 0 but not formation 1's own block.
  const Scene set = load_scene_string(text, "x.yaml", {"formation.epsilon=2.5"}).scene;
  EXPECT_EQ(set.formations[0].formation.epsilon, 2.5);
  EXPECT_EQ(set.formations[1].formation.epsilon, 4);
}

TEST(Formations, SingleSpellingIsOneEntrySavedAsItWasRead) {
  const Scene p = registry::shipped("paper");
  ASSERT_EQ(p.formations.size(), 1u);
  EXPECT_TRUE(p.single_spelling);
  const std::string text = save_scene_string(p);
  EXPECT_EQ(text.find("formations:"), std::string::npos);
  EXPECT_EQ(save_scene_string(load_scene_string(text).scene), text);
  // The same one formation read from a list stays a list.
  Scene listed = p;
  listed.single_spelling = false;
  const std::string list_text = save_scene_string(listed);
  EXPECT_NE(list_text.find("formations:"), std::string::npos);
  const Scene back = load_scene_string(list_text).scene;
  EXPECT_FALSE(back.single_spelling);
  EXPECT_EQ(save_scene_string(back), list_text);
}

// The loader's messages name the key path inside formations[k].
std::string error_of(const std::string& text) {
  try {
    load_scene_string(text, "x.yaml");
  } catch (const SceneError& e) {
    return e.key_path() + ": " + e.message();
  }
  return "(loaded)";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(Formations, LoaderRejectsCrossFormationMistakes) {
  const std::string text = save_scene_string(crossing());
  EXPECT_EQ(error_of(text), "(loaded)");
  EXPECT_EQ(error_of(replaced(text, "id: B1", "id: A1")).rfind("formations[1].agents[0].id: ", 0),
            0u);
  EXPECT_EQ(error_of(replaced(text, "leader: B1", "leader: A1"))
                .rfind("formations[1].agents[1].leader: ", 0),
            0u)
      << error_of(replaced(text, "leader: B1", "leader: A1"));
  EXPECT_EQ(error_of(replaced(text, "pose: [140, 22.3, 90]", "pose: [24, 201, 90]"))
                .rfind("formations[1].agents[0].pose: ", 0),
            0u);
  EXPECT_EQ(error_of(replaced(text, "goal: [140, 280]", "goal: [140, 400]"))
                .rfind("formations[1].leader.goal: ", 0),
            0u);
  EXPECT_EQ(error_of(replaced(text, "formations:", "agents: []\nformations:")).rfind("agents: ", 0),
            0u);
}

TEST(Formations, EachLeaderSensesOnlyTheOtherFormations) {
  const Scene s = crossing();
  const PhysicsWorld world(s);
  for (std::size_t k = 0; k < 2; ++k) {
    SensorSpec spec = s.formations[k].leader.sensor;
    spec.range = 400;  // everyone in reach,
    spec.rays = 3600;  // and rays dense enough to hit every disk
    RangeSensor sensor(spec, s.time.dt);
    sensor.set_own_agents(static_cast<int>(first_agent(s, k)), 3);
    ObstacleMemory memory(0, 4);
    std::vector<Vec2> scan;
    const AgentSpec& leader = s.formations[k].agents[0];
    // From between the formations, where both are seen.
    sensor.scan(world, {Vec2(90, 70), 0}, memory, scan);
    memory.update_motion(0, Vec2(90, 70), 5);
    ASSERT_FALSE(memory.motion().tracks().empty()) << leader.id;
    for (const auto& t : memory.motion().tracks()) {
      const int agent = t.key / 4;  // moving_key: index * 4 + kind
      EXPECT_FALSE(agent >= static_cast<int>(first_agent(s, k)) &&
                   agent < static_cast<int>(first_agent(s, k)) + 3)
          << leader.id << " tracks its own agent " << agent;
    }
  }
}

TEST(Formations, RunReportsEveryFormation) {
  Scene s = crossing();
  s.time.duration = 5;  // not long enough for anyone to arrive
  Simulation sim(s);
  sim.run();
  const Metrics m = sim.metrics();
  ASSERT_EQ(m.formations.size(), 2u);
  EXPECT_EQ(m.formations[0].leader, "A1");
  EXPECT_EQ(m.formations[1].leader, "B1");
  EXPECT_FALSE(m.reached_goal);
  EXPECT_GT(m.formations[0].path_length, 20);
  EXPECT_GT(m.formations[1].path_length, 20);
  EXPECT_DOUBLE_EQ(m.path_length, m.formations[0].path_length + m.formations[1].path_length);
  EXPECT_EQ(sim.frame().agents.size(), 6u);
  EXPECT_EQ(sim.frame().planners.size(), 2u);
  EXPECT_FALSE(planner_of(sim.frame(), 1).free_region.empty());
  const std::string json = to_json(m);
  EXPECT_NE(json.find("\"formations\""), std::string::npos);
}

TEST(Formations, ContactsBetweenFormationsCountForBoth) {
  // Straight planners on the head-on line: the formations drive into each other.
  Scene s = registry::shipped("multi-head-on");
  Simulation sim(s, {"straight"});
  sim.run();
  const Metrics m = sim.metrics();
  ASSERT_GT(m.contacts_agent_agent, 0);
  EXPECT_GT(m.formations[0].contacts, 0);
  EXPECT_GT(m.formations[1].contacts, 0);
  EXPECT_LE(m.formations[0].contacts, m.contacts);
  EXPECT_LE(m.formations[0].contacts + m.formations[1].contacts, 2 * m.contacts);
}

// A single formation's entry holds its run's figures, as the frames show
// them: the arrival, its time, the leader's path and the contacts.
TEST(Formations, SingleFormationMetricsAreItsOwn) {
  const Scene scene = registry::shipped("paper");
  Simulation sim(scene);
  double path = 0, arrived = -1;
  int contacts = 0;
  Vec2 last = sim.frame().agents[0].p;
  while (!sim.finished()) {
    sim.step();
    const Frame& f = sim.frame();
    path += (f.agents[0].p - last).norm();
    last = f.agents[0].p;
    contacts += static_cast<int>(f.new_contacts.size());
    if (arrived < 0 && (last - scene.formations[0].leader.goal).norm() <=
                           scene.formations[0].leader.goal_tolerance)
      arrived = f.time;
  }
  const Metrics m = sim.metrics();
  ASSERT_EQ(m.formations.size(), 1u);
  const FormationMetrics& one = m.formations[0];
  EXPECT_EQ(one.leader, "A1");
  EXPECT_TRUE(one.reached_goal);
  ASSERT_TRUE(one.time_to_goal.has_value());
  EXPECT_DOUBLE_EQ(*one.time_to_goal, arrived);
  EXPECT_NEAR(one.path_length, path, 1e-9 * path);
  EXPECT_EQ(one.contacts, contacts);
  EXPECT_EQ(one.outcome, "reached");
  EXPECT_GT(one.formation_error_rms, 0.0);
  EXPECT_LT(one.formation_error_rms, 0.05);
}

}  // namespace
}  // namespace formsim
