// The planner registry with a planner registered outside the engine: the
// custom planner example's (examples/custom_planner/beeline_planner.cpp,
// linked into this program as into the example's), which has options. Its
// own executable, so that the engine suite's planners stay the shipped ones.
#include "formsim/planning/planner_registry.hpp"
#include "formsim/scene/scene_io.hpp"
#include "formsim/sim/simulation.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

namespace formsim {
namespace {

using test::quote;
using test::run_formsim;

const std::string kExampleDir = std::string(FORMSIM_TEST_DIR) + "/../examples/custom_planner";
const std::string kScene = kExampleDir + "/beeline.yaml";

// How far the leader drives in the scene's 10 s.
double leader_distance(const Scene& scene, const SimOptions& options = {}) {
  Simulation sim(scene, options);
  const Vec2 start = sim.frame().agents.front().p;
  sim.run();
  return (sim.frame().agents.front().p - start).norm();
}
double leader_distance(const std::vector<std::string>& sets = {}) {
  return leader_distance(load_scene_file(kScene, sets).scene);
}

// The example's scene with `from` replaced by `to` in its text.
std::string scene_text(const std::string& from = "", const std::string& to = "") {
  std::string text = test::slurp(kScene);
  if (!from.empty()) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  return text;
}

SceneError load_error(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    load_scene_string(text, "beeline.yaml", sets);
  } catch (const SceneError& e) {
    return e;
  }
  ADD_FAILURE() << "loaded without error";
  return SceneError("?", -1, "?", "?");
}

// A sensing planner that stands and notes what it is shown.
struct Probe : LeaderPlanner {
  static inline std::size_t points = 0;
  static inline bool scanned = false;
  PlannerCommand plan(const PlannerTick& t, PlannerView& view) override {
    if (t.sensed_points) points = t.sensed_points->size();
    scanned = scanned || t.scanned;
    view.chosen_heading = 1.25;
    return {};
  }
};
// Registered at run time, by the one test that uses it, so that under ctest
// (a process a test) the others see the example's planner alone after the
// shipped ones.
void register_probe() {
  static const bool once = [] {
    register_planner({.name = "probe",
                      .help = "stands and notes what the sensor shows it",
                      .uses_sensor = true,
                      .make = [](const PlannerSetup&) { return std::make_unique<Probe>(); }});
    return true;
  }();
  (void)once;
}

TEST(PlannerRegistry, ListsTheShippedPlannersFirstThenTheProgramsOwn) {
  // (The probe below may follow them, when its test ran first.)
  const std::vector<std::string> names = planner_names();
  ASSERT_GE(names.size(), 4u);
  EXPECT_EQ(std::vector<std::string>(names.begin(), names.begin() + 4),
            (std::vector<std::string>{"free_region", "leader_only", "straight", "beeline"}));
  const PlannerInfo* beeline = find_planner("beeline");
  ASSERT_NE(beeline, nullptr);
  ASSERT_EQ(beeline->options.size(), 2u);
  EXPECT_EQ(beeline->options[0].name, "speed_share");
  EXPECT_EQ(find_planner("external"), nullptr);
  // Every option is a scene key --set may set, in one formation or several.
  const std::vector<std::string> keys = scene_scalar_keys();
  for (const char* k : {"leader.planner_options.speed_share", "leader.planner_options.turn_gain",
                        "formations[].leader.planner_options.turn_gain"})
    EXPECT_NE(std::find(keys.begin(), keys.end(), k), keys.end()) << k;
}

TEST(PlannerRegistry, RefusesBadEntries) {
  const std::size_t registered = planner_names().size();
  const auto make = [](const PlannerSetup&) -> std::unique_ptr<LeaderPlanner> { return nullptr; };
  EXPECT_THROW(register_planner({.name = "beeline", .make = make}), std::invalid_argument);
  EXPECT_THROW(register_planner({.name = "Bad-Name", .make = make}), std::invalid_argument);
  EXPECT_THROW(register_planner({.name = "external", .make = make}), std::invalid_argument);
  EXPECT_THROW(register_planner({.name = "no_factory"}), std::invalid_argument);
  EXPECT_THROW(register_planner(
                   {.name = "out_of_range", .options = {{"k", 5.0, "", 0.0, 1.0}}, .make = make}),
               std::invalid_argument);
  EXPECT_THROW(register_planner(
                   {.name = "twice", .options = {{"k", 0.0, ""}, {"k", 0.0, ""}}, .make = make}),
               std::invalid_argument);
  EXPECT_EQ(planner_names().size(), registered);
}

// A planner with uses_sensor gets the leader's mapped points, and its view
// is the frame's.
TEST(PlannerRegistry, ASensingPlannerSeesTheMap) {
  register_probe();
  Simulation sim(load_scene_file(std::string(FORMSIM_SCENES_DIR) + "/paper.yaml").scene,
                 SimOptions{"probe"});
  for (int i = 0; i < 100; ++i) sim.step();
  EXPECT_TRUE(Probe::scanned);
  EXPECT_GT(Probe::points, 0u);
  EXPECT_EQ(sim.frame().planners[0].chosen_heading, 1.25);
  EXPECT_EQ(sim.frame().agents[0].v, 0);
}

// The option takes effect: half the speed share, half the distance (the
// leader drives at its speed from the first step, straight but for a small
// turn).
TEST(PlannerRegistry, TheScenesOptionDrivesThePlanner) {
  const double half = leader_distance();
  const double full = leader_distance({"leader.planner_options.speed_share=1"});
  EXPECT_NEAR(half, 0.5 * 5 * 10, 1.0);
  // (Less the ramp from rest at formation.max_accel's default: v^2 / 2a.)
  EXPECT_NEAR(full, 5 * 10 - 5.0 * 5 / (2 * kPlannerAccel), 1.0);
  // Its commands are limited as a shipped planner's: a huge turn gain turns
  // at formation.max_turn_rate_deg, reached at the default turn acceleration.
  Simulation fast(load_scene_file(kScene, {"leader.planner_options.turn_gain=1000",
                                           "formation.max_turn_accel_deg=0"})
                      .scene);
  fast.step();
  EXPECT_NEAR(fast.frame().agents[0].w,
              fast.scene().formations[0].formation.max_turn_rate_deg * std::numbers::pi / 180,
              1e-9);
  Simulation ramped(load_scene_file(kScene, {"leader.planner_options.turn_gain=1000"}).scene);
  ramped.step();
  EXPECT_NEAR(ramped.frame().agents[0].w,
              kPlannerTurnAccelDeg * std::numbers::pi / 180 * ramped.scene().time.dt, 1e-12);
  // Without the option it has its default, 1.
  Scene s = load_scene_file(kScene).scene;
  s.formations[0].leader.planner_options.clear();
  EXPECT_EQ(leader_distance(s), full);
  // Chosen over a scene's own planner, it runs with its defaults.
  s.formations[0].leader.planner = "straight";
  EXPECT_EQ(Simulation(s, SimOptions{"beeline"}).planner_name(), "beeline");
  EXPECT_EQ(leader_distance(s, SimOptions{"beeline"}), full);
}

TEST(PlannerRegistry, OptionsAreCheckedAgainstTheChosenPlanner) {
  const SceneError misspelt = load_error(scene_text("speed_share: 0.5", "speed_shar: 0.5"));
  EXPECT_EQ(misspelt.file(), "beeline.yaml");
  EXPECT_EQ(misspelt.line(), 19);
  EXPECT_EQ(misspelt.key_path(), "leader.planner_options.speed_shar");
  EXPECT_EQ(misspelt.message(),
            "planner 'beeline' has no option 'speed_shar' (did you mean 'speed_share'?) (its "
            "options: speed_share, turn_gain)");
  const SceneError high = load_error(scene_text(), {"leader.planner_options.speed_share=2"});
  EXPECT_EQ(high.file(), "--set");
  EXPECT_EQ(high.key_path(), "leader.planner_options.speed_share");
  EXPECT_NE(high.message().find("must be in [0, 1], got 2"), std::string::npos) << high.what();
  const SceneError low = load_error(scene_text(), {"leader.planner_options.turn_gain=-1"});
  EXPECT_NE(low.message().find("must be at least 0, got -1"), std::string::npos) << low.what();
  // Another planner does not take this one's options.
  const SceneError other = load_error(scene_text(), {"leader.planner=straight"});
  EXPECT_EQ(other.line(), 19);
  EXPECT_EQ(other.message(), "planner 'straight' takes no options, got 'speed_share'");
  // An option absent from the file can be set.
  const Scene set =
      load_scene_string(scene_text(), "b", {"leader.planner_options.turn_gain=3"}).scene;
  EXPECT_EQ(set.formations[0].leader.planner_options,
            (std::map<std::string, double>{{"speed_share", 0.5}, {"turn_gain", 3}}));
}

// The saver writes the options the scene sets back, and only those.
TEST(PlannerRegistry, OptionsSaveAndLoadBack) {
  const Scene s = load_scene_file(kScene).scene;
  const std::string saved = save_scene_string(s);
  EXPECT_NE(saved.find("planner: beeline\n  planner_options: {speed_share: 0.5}\n"),
            std::string::npos)
      << saved;
  EXPECT_EQ(save_scene_string(load_scene_string(saved).scene), saved);
  Scene plain = s;
  plain.formations[0].leader.planner_options.clear();
  EXPECT_EQ(save_scene_string(plain).find("planner_options"), std::string::npos);
}

// docs/planners.md shows the example's planner file as it is.
TEST(PlannerRegistry, TheGuideShowsTheExampleFile) {
  const std::string doc = test::slurp(std::string(FORMSIM_TEST_DIR) + "/../docs/planners.md");
  const std::string open = "```cpp\n// A planner of one's own";
  const auto start = doc.find(open);
  ASSERT_NE(start, std::string::npos);
  const auto body = start + std::string("```cpp\n").size();
  const auto end = doc.find("```\n", body);
  ASSERT_NE(end, std::string::npos);
  EXPECT_EQ(doc.substr(body, end - body), test::slurp(kExampleDir + "/beeline_planner.cpp"));
}

// The example program itself: the scene's option, one from the command line,
// and a misspelt one, which is one line and exit code 2.
TEST(PlannerRegistry, TheExampleProgramRunsItsScene) {
  double driven = 0, seconds = 0;
  const test::Result half = run_formsim(quote(kScene));
  ASSERT_EQ(half.code, 0) << half.err;
  ASSERT_EQ(
      std::sscanf(half.out.c_str(), "beeline: the leader drove %lf in %lf s", &driven, &seconds), 2)
      << half.out;
  EXPECT_NEAR(driven, 25, 1.0);
  EXPECT_EQ(seconds, 10);
  const test::Result full = run_formsim(quote(kScene) + " leader.planner_options.speed_share=1");
  ASSERT_EQ(std::sscanf(full.out.c_str(), "beeline: the leader drove %lf", &driven), 1) << full.out;
  EXPECT_NEAR(driven, 50 - 5.0 * 5 / (2 * kPlannerAccel), 1.0);
  const test::Result bad = run_formsim(quote(kScene) + " leader.planner_options.turn_gian=1");
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
  EXPECT_NE(bad.err.find("did you mean 'turn_gain'"), std::string::npos) << bad.err;
  EXPECT_EQ(bad.out, "");
}

}  // namespace
}  // namespace formsim
