// The editor's window-free model: hit testing, edits (with refusal of
// invalid ones), camera, pacing and saving.
#include "formsim/ui/editor_model.hpp"
#include "formsim/scene/scene_io.hpp"
#include "formsim/sim/simulation.hpp"
#include "formsim/ui/editor.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using namespace formsim;
using namespace formsim::ui;

namespace {

using formsim::test::TempDir;

Scene edit_scene() {
  Scene s;
  s.name = "editor-test";
  s.bounds = Bounds{0, 0, 300, 220};
  AgentSpec a1{"A1", Role::Leader, {}, 22.3, 110, 0, {}};
  AgentSpec a2{"A2", Role::Sbc, {"A1"}, 5, 120, 0, {}};
  AgentSpec a3{"A3", Role::Ssc, {"A1", "A2"}, 5, 100, 0, {}};
  s.formations[0].agents = {a1, a2, a3};
  s.formations[0].leader.goal = Vec2(280, 110);
  Obstacle c;
  c.kind = Obstacle::Kind::Circle;
  c.center = Vec2(80, 121);
  c.radius = 4;
  Obstacle b;
  b.kind = Obstacle::Kind::Box;
  b.center = Vec2(140, 94);
  b.size = Vec2(8, 12);
  b.angle_deg = -10;
  Obstacle p;
  p.kind = Obstacle::Kind::Polygon;
  p.points = {Vec2(195, 117), Vec2(210, 117), Vec2(206, 130), Vec2(197, 128)};
  s.obstacles = {c, b, p};
  return s;
}

EditorModel make_model(const std::string& path = "/nonexistent/editor-test.yaml") {
  Scene s = edit_scene();
  validate_scene(s);  // the fixture itself must be valid
  return EditorModel(s, path, {1280, 720});
}

}  // namespace

TEST(EditorModel, StartsCleanWithTheSceneInView) {
  EditorModel m = make_model();
  EXPECT_FALSE(m.dirty());
  EXPECT_EQ(m.revision(), 0u);
  EXPECT_EQ(m.selection().kind, Selection::Kind::None);
  // The whole bounds rectangle is visible.
  for (const Vec2& corner : {Vec2(0, 0), Vec2(300, 220)}) {
    const cv::Point2d px = m.camera().to_pixel(corner);
    EXPECT_GE(px.x, 0);
    EXPECT_LE(px.x, 1280);
    EXPECT_GE(px.y, 0);
    EXPECT_LE(px.y, 720);
  }
}

TEST(EditorModel, HitTestFindsAgentsGoalAndObstacles) {
  EditorModel m = make_model();
  EXPECT_EQ(m.hit_test({22.3, 110}), (Selection{Selection::Kind::Agent, 0}));
  EXPECT_EQ(m.hit_test({5.5, 100.5}), (Selection{Selection::Kind::Agent, 2}));
  EXPECT_EQ(m.hit_test({280.5, 110}), (Selection{Selection::Kind::Goal, -1}));
  EXPECT_EQ(m.hit_test({80, 121}), (Selection{Selection::Kind::Obstacle, 0}));
  EXPECT_EQ(m.hit_test({140, 94}), (Selection{Selection::Kind::Obstacle, 1}));
  EXPECT_EQ(m.hit_test({203, 122}), (Selection{Selection::Kind::Obstacle, 2}));
  EXPECT_EQ(m.hit_test({150, 200}).kind, Selection::Kind::None);
  // Tolerance reaches just outside a shape.
  EXPECT_EQ(m.obstacle_at({85, 121}), -1);
  EXPECT_EQ(m.obstacle_at({85, 121}, 1.5), 0);
}

TEST(EditorModel, DragMovesAnObstacleAndMarksDirty) {
  EditorModel m = make_model();
  ASSERT_TRUE(m.begin_drag({81, 121}));
  EXPECT_TRUE(m.drag_to({91, 131}));
  EXPECT_TRUE(m.drag_to({101, 141}));
  m.end_drag();
  EXPECT_FALSE(m.dragging());
  EXPECT_DOUBLE_EQ(m.scene().obstacles[0].center.x(), 100);
  EXPECT_DOUBLE_EQ(m.scene().obstacles[0].center.y(), 141);
  EXPECT_TRUE(m.dirty());
  EXPECT_GT(m.revision(), 0u);
  // Polygons move all their points.
  ASSERT_TRUE(m.begin_drag({203, 122}));
  EXPECT_TRUE(m.drag_to({203, 112}));
  m.end_drag();
  EXPECT_DOUBLE_EQ(m.scene().obstacles[2].points[0].y(), 107);
  EXPECT_DOUBLE_EQ(m.scene().obstacles[2].points[2].y(), 120);
}

TEST(EditorModel, DraggedCoordinatesAreSnappedToHundredths) {
  EditorModel m = make_model();
  ASSERT_TRUE(m.begin_drag({80, 121}));
  EXPECT_TRUE(m.drag_to({80.123456, 121.987654}));
  m.end_drag();
  const std::string text = save_scene_string(m.scene());
  EXPECT_NE(text.find("80.12"), std::string::npos) << text;
  EXPECT_NE(text.find("121.99"), std::string::npos) << text;
  EXPECT_EQ(text.find("80.1234"), std::string::npos) << text;
}

TEST(EditorModel, DraggingTheLeaderMovesTheFormation) {
  EditorModel m = make_model();
  ASSERT_TRUE(m.begin_drag({22.3, 110}));
  EXPECT_EQ(m.selection().kind, Selection::Kind::Agent);
  EXPECT_TRUE(m.drag_to({32.3, 80}));
  m.end_drag();
  const auto& a = m.scene().formations[0].agents;
  EXPECT_NEAR(a[0].x, 32.3, 1e-9);
  EXPECT_NEAR(a[0].y, 80, 1e-9);
  EXPECT_NEAR(a[1].x, 15, 1e-9);
  EXPECT_NEAR(a[1].y, 90, 1e-9);
  EXPECT_NEAR(a[2].x, 15, 1e-9);
  EXPECT_NEAR(a[2].y, 70, 1e-9);
}

TEST(EditorModel, DraggingAFollowerMovesOnlyIt) {
  EditorModel m = make_model();
  ASSERT_TRUE(m.begin_drag({5, 120}));
  EXPECT_TRUE(m.drag_to({5, 125}));
  m.end_drag();
  EXPECT_NEAR(m.scene().formations[0].agents[1].y, 125, 1e-9);
  EXPECT_NEAR(m.scene().formations[0].agents[0].y, 110, 1e-9);
  EXPECT_NEAR(m.scene().formations[0].agents[2].y, 100, 1e-9);
}

TEST(EditorModel, DraggingTheGoalMovesIt) {
  EditorModel m = make_model();
  ASSERT_TRUE(m.begin_drag({280, 110}));
  EXPECT_EQ(m.selection().kind, Selection::Kind::Goal);
  EXPECT_TRUE(m.drag_to({270, 150}));
  m.end_drag();
  EXPECT_DOUBLE_EQ(m.scene().formations[0].leader.goal.x(), 270);
  EXPECT_DOUBLE_EQ(m.scene().formations[0].leader.goal.y(), 150);
}

TEST(EditorModel, InvalidEditsAreRefusedAndTheModelKept) {
  EditorModel m = make_model();
  const std::string before = save_scene_string(m.scene());
  // Drag the circle onto the leader's start.
  ASSERT_TRUE(m.begin_drag({80, 121}));
  EXPECT_FALSE(m.drag_to({22.3, 110}));
  m.end_drag();
  EXPECT_EQ(save_scene_string(m.scene()), before);
  EXPECT_FALSE(m.dirty());
  EXPECT_EQ(m.revision(), 0u);
  EXPECT_EQ(m.status().rfind("refused", 0), 0u) << m.status();
  // A circle added on an agent is refused too.
  EXPECT_FALSE(m.add_circle({5, 100}));
  EXPECT_EQ(m.scene().obstacles.size(), 3u);
  EXPECT_EQ(m.status().rfind("refused", 0), 0u) << m.status();
  // Outside the bounds.
  EXPECT_FALSE(m.begin_drag({0, 0}));
}

TEST(EditorModel, ARefusedDragMoveKeepsTheLastValidPosition) {
  EditorModel m = make_model();
  ASSERT_TRUE(m.begin_drag({80, 121}));
  EXPECT_TRUE(m.drag_to({70, 121}));     // fine
  EXPECT_FALSE(m.drag_to({22.3, 110}));  // onto the leader: refused
  m.end_drag();
  EXPECT_DOUBLE_EQ(m.scene().obstacles[0].center.x(), 70);
}

TEST(EditorModel, DraggingAWaypointReshapesAMovingObstaclesPath) {
  EditorModel m = make_model();
  Scene s = m.scene();
  ObstacleMotion motion;
  motion.kind = ObstacleMotion::Kind::Waypoints;
  motion.waypoints = {Vec2(140, 40)};
  motion.speed = 3;
  motion.loop = true;
  s.obstacles[1].motion = motion;
  ASSERT_TRUE(m.apply(s, "made the box move"));
  EXPECT_EQ(m.hit_test({140.5, 40.5}), (Selection{Selection::Kind::Waypoint, 1, 0}));
  ASSERT_TRUE(m.begin_drag({140, 40}));
  EXPECT_TRUE(m.drag_to({150, 45}));
  ASSERT_TRUE(m.scene().obstacles[1].motion);
  EXPECT_EQ(m.scene().obstacles[1].motion->waypoints[0], Vec2(150, 45));
  EXPECT_EQ(m.scene().obstacles[1].center, Vec2(140, 94));  // the box itself stays
  // Onto the box's own position the path has zero length: refused.
  EXPECT_FALSE(m.drag_to({140, 94}));
  m.end_drag();
  EXPECT_EQ(m.scene().obstacles[1].motion->waypoints[0], Vec2(150, 45));
  EXPECT_TRUE(m.dirty());
}

TEST(EditorModel, AddDeleteResizeRotate) {
  EditorModel m = make_model();
  ASSERT_TRUE(m.add_circle({150, 180}, 5));
  ASSERT_EQ(m.scene().obstacles.size(), 4u);
  EXPECT_EQ(m.selection(), (Selection{Selection::Kind::Obstacle, 3}));
  EXPECT_TRUE(m.resize_selected(2));
  EXPECT_DOUBLE_EQ(m.scene().obstacles[3].radius, 10);
  EXPECT_FALSE(m.rotate_selected(10));  // circles have no angle

  ASSERT_TRUE(m.add_box({150, 40}));
  ASSERT_EQ(m.scene().obstacles.size(), 5u);
  EXPECT_EQ(m.scene().obstacles[4].kind, Obstacle::Kind::Box);
  EXPECT_TRUE(m.rotate_selected(15));
  EXPECT_TRUE(m.rotate_selected(-5));
  EXPECT_DOUBLE_EQ(m.scene().obstacles[4].angle_deg, 10);
  EXPECT_TRUE(m.resize_selected(0.5));
  EXPECT_DOUBLE_EQ(m.scene().obstacles[4].size.x(), 5);

  // Delete the first circle: the selection (the box, index 4) shifts to 3.
  EXPECT_TRUE(m.delete_at({80, 121}));
  ASSERT_EQ(m.scene().obstacles.size(), 4u);
  EXPECT_EQ(m.selection(), (Selection{Selection::Kind::Obstacle, 3}));
  EXPECT_FALSE(m.delete_at({150, 205}));  // nothing there
  EXPECT_TRUE(m.delete_selected());
  EXPECT_EQ(m.scene().obstacles.size(), 3u);
  EXPECT_EQ(m.selection().kind, Selection::Kind::None);
  EXPECT_FALSE(m.resize_selected(2));
}

TEST(EditorModel, CyclePlannerVisitsAllThree) {
  EditorModel m = make_model();
  EXPECT_EQ(m.scene().formations[0].leader.planner, "free_region");
  EXPECT_EQ(m.cycle_planner(), "leader_only");
  EXPECT_EQ(m.cycle_planner(), "straight");
  EXPECT_EQ(m.cycle_planner(), "free_region");
  // Every planner builds a simulation of the edited model.
  for (int i = 0; i < 3; ++i) {
    Simulation sim(m.scene());
    sim.step();
    EXPECT_EQ(sim.planner_name(), m.scene().formations[0].leader.planner);
    m.cycle_planner();
  }
}

TEST(EditorModel, CameraPanAndZoomKeepTheCursorPoint) {
  EditorModel m = make_model();
  const cv::Point2d cursor(400, 300);
  const Vec2 w = m.to_world(cursor);
  const double s0 = m.camera().scale();
  m.zoom_at(cursor, 2);
  EXPECT_NEAR(m.camera().scale(), 2 * s0, 1e-9);
  EXPECT_NEAR((m.to_world(cursor) - w).norm(), 0, 1e-9);
  // Panning moves the content with the mouse.
  const Vec2 before = m.to_world({640, 360});
  m.pan_pixels(100, -50);
  const Vec2 after = m.to_world({740, 310});
  EXPECT_NEAR((after - before).norm(), 0, 1e-9);
  // World <-> pixel round trip.
  const cv::Point2d px = m.camera().to_pixel(Vec2(123, 45));
  EXPECT_NEAR((m.to_world(px) - Vec2(123, 45)).norm(), 0, 1e-9);
  EXPECT_NEAR(m.pixels_to_world(10), 10 / m.camera().scale(), 1e-12);
  m.fit_view();
  EXPECT_NEAR(m.camera().scale(), s0, 1e-9);
}

TEST(EditorModel, SpeedRangeAndSteps) {
  EditorModel m = make_model();  // dt = 0.01
  EXPECT_DOUBLE_EQ(m.speed(), 1);
  EXPECT_EQ(m.steps_for(0.1), 10);
  // Fractions carry over: 60 frames of 1/60 s give one second of sim time.
  int total = 0;
  for (int i = 0; i < 60; ++i) total += m.steps_for(1.0 / 60);
  EXPECT_EQ(total, 100);
  for (int i = 0; i < 10; ++i) m.faster();
  EXPECT_DOUBLE_EQ(m.speed(), 8);
  EXPECT_EQ(m.steps_for(0.1), 80);
  for (int i = 0; i < 10; ++i) m.slower();
  EXPECT_DOUBLE_EQ(m.speed(), 0.25);
  total = 0;
  for (int i = 0; i < 60; ++i) total += m.steps_for(1.0 / 60);
  EXPECT_EQ(total, 25);
  // A long stall is not caught up in one burst.
  m.faster();
  EXPECT_LE(m.steps_for(100.0, 2000), 2000);
  EXPECT_EQ(m.steps_for(1.0, 5), 5);
}

TEST(EditorModel, SaveWritesAValidSceneAndClearsDirty) {
  TempDir dir;
  const std::string path = (dir.path / "scene.yaml").string();
  EditorModel m = make_model(path);
  ASSERT_TRUE(m.begin_drag({80, 121}));
  ASSERT_TRUE(m.drag_to({90, 131}));
  m.end_drag();
  ASSERT_TRUE(m.add_circle({150, 180}));
  ASSERT_TRUE(m.delete_at({140, 94}));
  ASSERT_TRUE(m.dirty());
  m.save();
  EXPECT_FALSE(m.dirty());
  const LoadedScene back = load_scene_file(path);  // passes the validator
  EXPECT_EQ(save_scene_string(back.scene), save_scene_string(m.scene()));
  ASSERT_EQ(back.scene.obstacles.size(), 3u);
  EXPECT_DOUBLE_EQ(back.scene.obstacles[0].center.x(), 90);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str().rfind("version: 1", 0), 0u) << text.str();
  // No temporary files left behind.
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path)) ++files;
  EXPECT_EQ(files, 1);
}

// Every formation's agents and goal can be picked and dragged; saving keeps
// the scene's formations list and leaves the others as they were.
TEST(EditorModel, EditsAndSavesFormationOneOfAMultiFormationScene) {
  TempDir dir;
  const std::string path = (dir.path / "multi-head-on.yaml").string();
  const Scene original =
      load_scene_file(std::string(FORMSIM_SCENES_DIR) + "/multi-head-on.yaml").scene;
  ASSERT_EQ(original.formations.size(), 2u);
  EditorModel m(original, path, {1280, 720});
  // B2, formation 1's first follower, at (295, 100).
  ASSERT_TRUE(m.begin_drag({295, 100}));
  EXPECT_EQ(m.selection().kind, Selection::Kind::Agent);
  EXPECT_EQ(m.selection().formation, 1);
  EXPECT_EQ(m.selection().index, 1);
  ASSERT_TRUE(m.drag_to({290, 97}));
  m.end_drag();
  // Formation 1's goal, at (40, 110).
  ASSERT_TRUE(m.begin_drag({40, 110}));
  EXPECT_EQ(m.selection().kind, Selection::Kind::Goal);
  EXPECT_EQ(m.selection().formation, 1);
  ASSERT_TRUE(m.drag_to({50, 130}));
  m.end_drag();
  m.save();

  const Scene back = load_scene_file(path).scene;
  ASSERT_EQ(back.formations.size(), 2u);
  EXPECT_FALSE(back.single_spelling);
  const FormationEntry& b = back.formations[1];
  EXPECT_DOUBLE_EQ(b.agents[1].x, 290);
  EXPECT_DOUBLE_EQ(b.agents[1].y, 97);
  EXPECT_DOUBLE_EQ(b.agents[0].x, original.formations[1].agents[0].x);  // B1 stayed
  EXPECT_EQ(b.leader.goal, Vec2(50, 130));
  Scene only_zero = back;
  only_zero.formations.resize(1);
  Scene original_zero = original;
  original_zero.formations.resize(1);
  EXPECT_EQ(save_scene_string(only_zero), save_scene_string(original_zero));
}

TEST(EditorModel, AutosaveGoesBesideTheScene) {
  TempDir dir;
  const std::string path = (dir.path / "my-scene.yaml").string();
  EditorModel m = make_model(path);
  EXPECT_EQ(m.autosave_path(), (dir.path / "my-scene.autosave.yaml").string());
  ASSERT_TRUE(m.add_box({150, 180}));
  const std::string where = m.autosave();
  EXPECT_EQ(where, m.autosave_path());
  EXPECT_TRUE(m.dirty());  // the scene itself is still unsaved
  EXPECT_EQ(load_scene_file(where).scene.obstacles.size(), 4u);
  EXPECT_FALSE(fs::exists(path));
  EXPECT_NE(m.status().find("autosave"), std::string::npos);
}

TEST(EditorModel, SaveFailureIsReported) {
  EditorModel m = make_model("/nonexistent-dir/x/scene.yaml");
  ASSERT_TRUE(m.add_circle({150, 180}));
  EXPECT_ANY_THROW(m.save());
  EXPECT_TRUE(m.dirty());
  EXPECT_EQ(m.status().rfind("save failed", 0), 0u) << m.status();
}

TEST(EditorControls, HelpTextListsEveryControl) {
  // Each line after the title is "  KEYS  ACTION", the keys in a column 22
  // wide: the key column holds exactly these controls, each with an action.
  std::istringstream text(editor_controls_text());
  std::string line;
  std::getline(text, line);
  EXPECT_EQ(line, "Controls:");
  std::vector<std::string> keys;
  while (std::getline(text, line)) {
    ASSERT_GT(line.size(), 24u) << line;
    ASSERT_EQ(line.substr(0, 2), "  ") << line;
    std::string k = line.substr(2, 22);
    k.erase(k.find_last_not_of(' ') + 1);
    keys.push_back(k);
    EXPECT_NE(line.substr(24).find_first_not_of(' '), std::string::npos) << line;
  }
  EXPECT_EQ(keys, (std::vector<std::string>{"space", "n", "r", "left-drag", "right-click, Delete",
                                            "c / b", "+ / -", "[ / ]", "wheel, z / x",
                                            "middle-drag, arrows", "f", ", / .", "p", "v", "s", "h",
                                            "q, Esc"}));
}
