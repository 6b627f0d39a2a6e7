// Scene loading, validation, saving, overrides and the geometry helpers.
#include "formsim/scene/scene_io.hpp"
#include "formsim/planning/planner_registry.hpp"
#include "formsim/scene/geometry.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>

namespace fs = std::filesystem;
using namespace formsim;

namespace {

std::vector<std::string> yaml_files(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".yaml") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::string> shipped_scenes() { return yaml_files(FORMSIM_SCENES_DIR); }
std::vector<std::string> bad_fixtures() {
  return yaml_files(fs::path(FORMSIM_TEST_DIR) / "bad-scenes");
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A small valid scene, lines numbered from 1.
const char* kMinimal =
    "version: 1\n"                                              // 1
    "name: minimal\n"                                           // 2
    "time: {dt: 0.01, duration: 10}\n"                          // 3
    "formation:\n"                                              // 4
    "  spacing: 20\n"                                           // 5
    "agents:\n"                                                 // 6
    "  - {id: A1, role: leader, pose: [30, 50, 0]}\n"           // 7
    "  - {id: A2, role: sbc, leader: A1, pose: [13, 60, 0]}\n"  // 8
    "leader:\n"                                                 // 9
    "  goal: [90, 50]\n";                                       // 10

SceneError load_error(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    load_scene_string(text, "t.yaml", sets);
  } catch (const SceneError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a SceneError: " << e.what();
    return SceneError("?", -1, "?", "?");
  }
  ADD_FAILURE() << "loaded without error";
  return SceneError("?", -1, "?", "?");
}

std::string fixture_name(const testing::TestParamInfo<std::string>& info) {
  std::string s = fs::path(info.param).stem().string();
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

}  // namespace

// ---- shipped scenes ---------------------------------------------------------

// Every shipped scene is found (a new one raises the count).
TEST(ShippedScenes, AllTwentyTwoAreFound) {
  const auto files = shipped_scenes();
  EXPECT_EQ(files.size(), 22u);
  const auto has = [&](const char* stem) {
    return std::any_of(files.begin(), files.end(),
                       [&](const std::string& f) { return fs::path(f).stem() == stem; });
  };
  EXPECT_TRUE(has("paper"));
  EXPECT_TRUE(has("open-field"));
  EXPECT_TRUE(has("paper-column"));
  EXPECT_TRUE(has("corridor-reshape"));
}

class ShippedScene : public testing::TestWithParam<std::string> {};

TEST_P(ShippedScene, Loads) {
  const LoadedScene l = load_scene_file(GetParam());
  EXPECT_FALSE(l.scene.name.empty());
  EXPECT_FALSE(l.lines.empty());
}

TEST_P(ShippedScene, RoundTripIsByteIdentical) {
  const LoadedScene a = load_scene_file(GetParam());
  const std::string s1 = save_scene_string(a.scene);
  const LoadedScene b = load_scene_string(s1, "saved");
  const std::string s2 = save_scene_string(b.scene);
  EXPECT_EQ(s1, s2);
  // And the text is a fixed point of load->save.
  EXPECT_EQ(save_scene_string(load_scene_string(s2, "saved2").scene), s2);
}

INSTANTIATE_TEST_SUITE_P(Scenes, ShippedScene, testing::ValuesIn(shipped_scenes()), fixture_name);

TEST(PaperScene, MatchesDesign) {
  const Scene s = load_scene_file(std::string(FORMSIM_SCENES_DIR) + "/paper.yaml").scene;
  EXPECT_EQ(s.name, "paper-figure-4");
  EXPECT_EQ(s.time.dt, 0.01);
  EXPECT_EQ(s.time.duration, 120);
  EXPECT_EQ(s.time.seed, 1u);
  ASSERT_TRUE(s.bounds);
  EXPECT_EQ(s.bounds->xmax, 300);
  EXPECT_EQ(s.bounds->ymax, 220);
  EXPECT_EQ(s.formations[0].formation.spacing, 20);
  EXPECT_EQ(s.formations[0].formation.epsilon, 3);
  EXPECT_EQ(s.formations[0].formation.agent_radius, 1.8);
  ASSERT_EQ(s.formations[0].agents.size(), 3u);
  EXPECT_EQ(s.formations[0].agents[0].role, Role::Leader);
  EXPECT_EQ(s.formations[0].agents[0].x, 22.3);
  EXPECT_EQ(s.formations[0].agents[1].role, Role::Sbc);
  EXPECT_EQ(s.formations[0].agents[1].leaders, std::vector<std::string>{"A1"});
  EXPECT_EQ(s.formations[0].agents[2].role, Role::Ssc);
  EXPECT_EQ(s.formations[0].agents[2].leaders, (std::vector<std::string>{"A1", "A2"}));
  EXPECT_EQ(s.formations[0].leader.goal, Vec2(280, 110));
  EXPECT_EQ(s.formations[0].leader.sensor.rays, 90);
  EXPECT_FALSE(s.obstacles.empty());
  // A single disk passes along y = 110 with clearance epsilon; nothing sits
  // on the leader's line.
  const double r = s.formations[0].formation.agent_radius;
  for (double x = 60; x <= 250; x += 0.25)
    for (const Obstacle& o : s.obstacles)
      EXPECT_GT(geom::signed_distance(Vec2(x, 110), o), r + s.formations[0].formation.epsilon) << x;
}

TEST(OpenFieldScene, NeedsATurnOfAtLeast60Degrees) {
  const Scene s = load_scene_file(std::string(FORMSIM_SCENES_DIR) + "/open-field.yaml").scene;
  EXPECT_TRUE(s.obstacles.empty());
  const Vec2 d =
      s.formations[0].leader.goal - Vec2(s.formations[0].agents[0].x, s.formations[0].agents[0].y);
  const double turn =
      std::atan2(d.y(), d.x()) * 180 / std::numbers::pi - s.formations[0].agents[0].theta_deg;
  EXPECT_GE(std::abs(turn), 60);
}

// ---- bad fixtures -----------------------------------------------------------

// All of them are found (a new bad scene raises the count).
TEST(BadFixtures, AllOfThemAreFound) { EXPECT_EQ(bad_fixtures().size(), 107u); }

class BadFixture : public testing::TestWithParam<std::string> {};

TEST_P(BadFixture, FailsWithExpectedLineAndPath) {
  const std::string path = GetParam();
  std::ifstream in(path, std::ios::binary);
  std::string first;
  std::getline(in, first);
  std::istringstream hdr(first);
  std::string hash, tag, want_path;
  int want_line = -1;
  hdr >> hash >> tag >> want_line >> want_path;
  ASSERT_EQ(hash + " " + tag, "# expect:") << "first line must be '# expect: LINE key.path'";
  if (want_path == "-") want_path.clear();
  try {
    load_scene_file(path);
    FAIL() << "loaded without error";
  } catch (const SceneError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.line(), want_line) << what;
    EXPECT_EQ(e.key_path(), want_path) << what;
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(what.find('\n'), std::string::npos);
    const std::string prefix =
        path + ":" + std::to_string(want_line) + ": " + (want_path.empty() ? "" : want_path + ": ");
    EXPECT_EQ(what.rfind(prefix, 0), 0u) << what;
    EXPECT_FALSE(e.message().empty());
  } catch (const std::exception& e) {
    FAIL() << "not a SceneError: " << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Fixtures, BadFixture, testing::ValuesIn(bad_fixtures()), fixture_name);

// ---- file-level failures ----------------------------------------------------

TEST(LoadFile, MissingFile) {
  try {
    load_scene_file("/nonexistent/dir/scene.yaml");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/dir/scene.yaml");
    EXPECT_EQ(e.line(), 0);
    EXPECT_NE(std::string(e.what()).find("cannot read"), std::string::npos);
  }
}

TEST(LoadFile, Directory) { EXPECT_THROW(load_scene_file(FORMSIM_SCENES_DIR), SceneError); }

TEST(LoadString, EmptyAndWhitespace) {
  EXPECT_EQ(load_error("").line(), 1);
  EXPECT_EQ(load_error("   \n\n").line(), 1);
  EXPECT_EQ(load_error("# only a comment\n").line(), 1);
}

TEST(LoadString, MultipleDocuments) {
  const SceneError e = load_error(std::string(kMinimal) + "---\nversion: 1\n");
  EXPECT_EQ(e.line(), 11);
}

TEST(LoadString, StrayCommaDoesNotHang) {
  // yaml-cpp 0.7's LoadAll loops forever, allocating, on these
  // (jbeder/yaml-cpp#1040); the loader must fail cleanly instead.
  for (const char* text : {",", ", x", ",a: 1", "# c\n,\n"}) {
    const SceneError e = load_error(text);
    EXPECT_EQ(e.line(), std::string(text).rfind("#", 0) == 0 ? 2 : 1) << e.what();
  }
}

TEST(LoadString, RandomGarbageNeverEscapesAsAnythingButSceneError) {
  std::mt19937 rng(42);
  const std::string alphabet = "{}[]:,-?&*!|>'\"%@`#\t\n abc019.\\\x01\x7f\xc3\xa9\xff";
  for (int i = 0; i < 400; ++i) {
    std::string s;
    const int n = static_cast<int>(rng() % 200);
    for (int k = 0; k < n; ++k)
      s += (i % 2) ? static_cast<char>(rng() % 256) : alphabet[rng() % alphabet.size()];
    try {
      load_scene_string(s, "garbage");
      ADD_FAILURE() << "garbage loaded";
    } catch (const SceneError& e) {
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    }
  }
  // Mutations of a valid scene: loads or fails, never anything else.
  const std::string base = kMinimal;
  for (int i = 0; i < 400; ++i) {
    std::string s = base;
    for (int k = 0; k < 3; ++k) s[rng() % s.size()] = alphabet[rng() % alphabet.size()];
    try {
      load_scene_string(s, "mutant");
    } catch (const SceneError&) {
    }
  }
}

TEST(LoadString, DeepNestingIsAnError) {
  EXPECT_THROW(load_scene_string(std::string(5000, '[') + std::string(5000, ']'), "deep"),
               SceneError);
}

// ---- defaults, lines, details -----------------------------------------------

TEST(LoadString, DefaultsFillOptionalKeys) {
  const LoadedScene l = load_scene_string(kMinimal, "m.yaml");
  const Scene& s = l.scene;
  EXPECT_EQ(s.time.seed, 1u);
  EXPECT_FALSE(s.bounds);
  EXPECT_EQ(s.formations[0].formation.epsilon, FormationSpec{}.epsilon);
  EXPECT_EQ(s.formations[0].leader.planner, "free_region");
  EXPECT_EQ(s.formations[0].leader.sensor.rate_hz, 10);
  EXPECT_EQ(s.formations[0].leader.free_region_test, RegionTest::Exact);
  EXPECT_EQ(s.formations[0].leader.free_region_shape, RegionShape::Rectangle);
  EXPECT_TRUE(s.obstacles.empty());
  EXPECT_FALSE(s.expect);
}

TEST(LoadString, RecordsLinesOfKeyPaths) {
  const LoadedScene l = load_scene_string(kMinimal, "m.yaml");
  EXPECT_EQ(l.lines.at("version"), 1);
  EXPECT_EQ(l.lines.at("time.dt"), 3);
  EXPECT_EQ(l.lines.at("formation.spacing"), 5);
  EXPECT_EQ(l.lines.at("agents[1]"), 8);
  EXPECT_EQ(l.lines.at("agents[1].pose"), 8);
  EXPECT_EQ(l.lines.at("agents[1].leader"), 8);
  EXPECT_EQ(l.lines.at("leader.goal"), 10);
}

TEST(LoadString, ExpectBlockAndSlot) {
  std::string text = kMinimal;
  text +=
      "expect: {contacts: 0, reached_goal: true, max_formation_error_rms: 0.05, max_time_to_goal: "
      "60}\n";
  const std::string withslot = [&] {
    std::string t = text;
    const std::string from = "pose: [13, 60, 0]}";
    t.replace(t.find(from), from.size(), "pose: [13, 60, 0], slot: [-17.32, 10]}");
    return t;
  }();
  const Scene s = load_scene_string(withslot, "e.yaml").scene;
  ASSERT_TRUE(s.expect);
  EXPECT_EQ(s.expect->contacts, 0);
  EXPECT_EQ(s.expect->reached_goal, true);
  EXPECT_EQ(s.expect->max_formation_error_rms, 0.05);
  EXPECT_EQ(s.expect->max_time_to_goal, 60);
  ASSERT_TRUE(s.formations[0].agents[1].slot);
  EXPECT_EQ(*s.formations[0].agents[1].slot, Vec2(-17.32, 10));
  const std::string saved = save_scene_string(s);
  EXPECT_EQ(save_scene_string(load_scene_string(saved, "s").scene), saved);
}

TEST(LoadString, MisspellingHint) {
  std::string t = kMinimal;
  t.replace(t.find("formation:"), 10, "formaton:");
  const SceneError e = load_error(t);
  EXPECT_EQ(e.key_path(), "formation");
  EXPECT_NE(e.message().find("formaton"), std::string::npos) << e.what();
}

// ---- save -------------------------------------------------------------------

TEST(Save, LooksLikeTheDesignExample) {
  const std::string s =
      save_scene_string(load_scene_file(std::string(FORMSIM_SCENES_DIR) + "/paper.yaml").scene);
  EXPECT_EQ(s.rfind("version: 1\nname: paper-figure-4\ntime: {dt: 0.01, duration: 120, seed: 1}\n"
                    "bounds: [0, 0, 300, 220]\nformation:\n  spacing: 20\n",
                    0),
            0u)
      << s;
  EXPECT_NE(s.find("  - {id: A1, role: leader, pose: [22.3, 110, 0]}\n"), std::string::npos) << s;
  EXPECT_NE(s.find("  - {id: A3, role: ssc, leaders: [A1, A2], pose: [5, 100, 0]}\n"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("  sensor: {range: 60, rays: 90, rate_hz: 10}\n"), std::string::npos) << s;
  EXPECT_NE(s.find("  gains: {k1: 1, k2: 1}\n"), std::string::npos) << s;
}

TEST(Save, AwkwardValuesRoundTripExactly) {
  Scene s = load_scene_string(kMinimal, "m").scene;
  s.name = "a: tricky # name, with [brackets] and 'quotes'";
  s.formations[0].formation.epsilon = 0.1 + 0.2;
  s.formations[0].formation.offset = 1e-300;
  s.formations[0].formation.spacing = 123456789.123456789;
  s.formations[0].agents[0].theta_deg = -0.0;
  s.formations[0].agents[1].x = 1.0 / 3.0;
  s.formations[0].leader.goal = Vec2(std::nextafter(90.0, 100.0), 50);
  s.time.seed = std::numeric_limits<std::uint64_t>::max();
  s.obstacles.push_back({Obstacle::Kind::Box, Vec2(60, 20), 0, Vec2(3, 4), 33.3, {}, std::nullopt});
  s.obstacles.push_back({Obstacle::Kind::Polygon,
                         Vec2::Zero(),
                         0,
                         Vec2::Zero(),
                         0,
                         {Vec2(70, 80), Vec2(80, 80), Vec2(75, 90.1)},
                         std::nullopt});
  validate_scene(s);
  const std::string a = save_scene_string(s);
  const Scene t = load_scene_string(a, "a").scene;
  EXPECT_EQ(t.name, s.name);
  EXPECT_EQ(t.formations[0].formation.epsilon, s.formations[0].formation.epsilon);
  EXPECT_EQ(t.formations[0].formation.offset, s.formations[0].formation.offset);
  EXPECT_EQ(t.formations[0].formation.spacing, s.formations[0].formation.spacing);
  EXPECT_TRUE(std::signbit(t.formations[0].agents[0].theta_deg));
  EXPECT_EQ(t.formations[0].agents[1].x, s.formations[0].agents[1].x);
  EXPECT_EQ(t.formations[0].leader.goal, s.formations[0].leader.goal);
  EXPECT_EQ(t.time.seed, s.time.seed);
  EXPECT_EQ(t.obstacles[0].angle_deg, 33.3);
  EXPECT_EQ(t.obstacles[1].points, s.obstacles[1].points);
  EXPECT_EQ(save_scene_string(t), a);
}

TEST(Save, NamesThatLookLikeOtherTypesStayStrings) {
  Scene s = load_scene_string(kMinimal, "m").scene;
  for (const char* name : {"null", "~", "true", "123", "1e5", "-", "yes", "  padded  ", "#hash"}) {
    s.name = name;
    const Scene t = load_scene_string(save_scene_string(s), "n").scene;
    EXPECT_EQ(t.name, name);
  }
}

TEST(Save, FileIsAtomicAndLoadsBack) {
  const fs::path dir =
      fs::temp_directory_path() / ("formsim_scene_io_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "out.yaml").string();
  const Scene s = load_scene_file(std::string(FORMSIM_SCENES_DIR) + "/paper.yaml").scene;
  save_scene_file(s, path);
  EXPECT_EQ(read_text(path), save_scene_string(s));
  EXPECT_EQ(save_scene_string(load_scene_file(path).scene), save_scene_string(s));
  // Only the target is left behind, no temporary files.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  EXPECT_ANY_THROW(save_scene_file(s, (dir / "no" / "such" / "dir.yaml").string()));
  fs::remove_all(dir);
}

TEST(Roles, ToAndFromString) {
  for (Role r : {Role::Leader, Role::Sbc, Role::Ssc}) EXPECT_EQ(role_from_string(to_string(r)), r);
  EXPECT_FALSE(role_from_string("boss"));
  EXPECT_STREQ(to_string(Role::Ssc), "ssc");
}

// ---- planners ---------------------------------------------------------------

// An unknown planner is one line: where, the nearest registered name and all
// of them.
TEST(Planners, UnknownNameNamesTheNearestAndTheRegistered) {
  const SceneError e = load_error(std::string(kMinimal) + "  planner: leader_onyl\n");
  EXPECT_EQ(e.file(), "t.yaml");
  EXPECT_EQ(e.line(), 11);
  EXPECT_EQ(e.key_path(), "leader.planner");
  EXPECT_EQ(e.message(),
            "unknown planner 'leader_onyl' (did you mean 'leader_only'?) (registered: "
            "free_region, leader_only, straight)");
  const SceneError set = load_error(kMinimal, {"leader.planner=straigth"});
  EXPECT_EQ(set.file(), "--set");
  EXPECT_NE(set.message().find("did you mean 'straight'"), std::string::npos) << set.what();
}

// The shipped planners take no options: one given is refused where it is,
// from the file or from --set.
TEST(Planners, ShippedPlannersRefuseOptions) {
  const SceneError e =
      load_error(std::string(kMinimal) + "  planner: straight\n  planner_options: {gain: 2}\n");
  EXPECT_EQ(e.line(), 12);
  EXPECT_EQ(e.key_path(), "leader.planner_options.gain");
  EXPECT_EQ(e.message(), "planner 'straight' takes no options, got 'gain'");
  const SceneError set = load_error(kMinimal, {"leader.planner_options.gain=2"});
  EXPECT_EQ(set.file(), "--set");
  EXPECT_EQ(set.key_path(), "leader.planner_options.gain");
  const SceneError not_a_number =
      load_error(std::string(kMinimal) + "  planner_options: {gain: fast}\n");
  EXPECT_EQ(not_a_number.key_path(), "leader.planner_options.gain");
  EXPECT_EQ(load_error(std::string(kMinimal) + "  planner_options: 3\n").key_path(),
            "leader.planner_options");
}

// ---- overrides --------------------------------------------------------------

TEST(Overrides, ReplaceExistingScalar) {
  const std::string paper = std::string(FORMSIM_SCENES_DIR) + "/paper.yaml";
  const Scene s = load_scene_file(paper, {"formation.epsilon=5", "leader.planner=straight",
                                          "time.seed=7", "agents[1].leader=A1"})
                      .scene;
  EXPECT_EQ(s.formations[0].formation.epsilon, 5);
  EXPECT_EQ(s.formations[0].leader.planner, "straight");
  EXPECT_EQ(s.time.seed, 7u);
}

TEST(Overrides, AddMissingOptionalKeys) {
  const Scene s = load_scene_string(kMinimal, "m",
                                    {"formation.epsilon=4.5", "leader.sensor.rays=12",
                                     "formation.gains.k2=2", "expect.contacts=0"})
                      .scene;
  EXPECT_EQ(s.formations[0].formation.epsilon, 4.5);
  EXPECT_EQ(s.formations[0].leader.sensor.rays, 12);
  EXPECT_EQ(s.formations[0].formation.gains.k2, 2);
  EXPECT_EQ(s.formations[0].formation.gains.k1, 1);
  ASSERT_TRUE(s.expect);
  EXPECT_EQ(s.expect->contacts, 0);
}

// docs/scene-format.md names every scalar key a scene accepts (a formation
// of several has the same keys as the top level).
// --set's known keys come from the same tables as reading and saving: an
// agent's and an obstacle's scalar keys are there, their lists are not.
TEST(SceneKeys, AgentAndObstacleScalarsAreSettableAndTheirListsAreNot) {
  const std::vector<std::string> keys = scene_scalar_keys();
  const auto has = [&](const char* k) {
    return std::find(keys.begin(), keys.end(), k) != keys.end();
  };
  for (const char* k :
       {"agents[].id", "agents[].role", "agents[].leader", "obstacles[].circle.radius",
        "obstacles[].box.angle_deg", "obstacles[].motion.speed", "obstacles[].motion.loop",
        "version", "name", "formations[].agents[].id"})
    EXPECT_TRUE(has(k)) << k;
  for (const char* k : {"agents[].slot", "agents[].pose", "obstacles[].circle.center",
                        "obstacles[].box.size", "obstacles[].polygon.points",
                        "obstacles[].motion.velocity", "obstacles[].motion.waypoints"})
    EXPECT_FALSE(has(k)) << k;
  const Scene s = load_scene_file(std::string(FORMSIM_SCENES_DIR) + "/moving-patrol.yaml",
                                  {"obstacles[1].motion.speed=1.5", "agents[1].id=B2",
                                   "agents[2].leaders[1]=B2"})
                      .scene;
  EXPECT_EQ(s.obstacles[1].motion->speed, 1.5);
  EXPECT_EQ(s.formations[0].agents[1].id, "B2");
  EXPECT_NE(save_scene_string(s).find("speed: 1.5"), std::string::npos);
}

TEST(SceneFormatDoc, NamesEveryKey) {
  std::ifstream in(std::string(FORMSIM_SCENES_DIR) + "/../docs/scene-format.md");
  ASSERT_TRUE(in);
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::vector<std::string> keys = scene_scalar_keys();
  EXPECT_GT(keys.size(), 50u);
  for (const std::string& k : keys) {
    if (k.rfind("formations[].", 0) == 0) continue;
    EXPECT_NE(doc.find("`" + k + "`"), std::string::npos) << k;
  }
}

// Each vocabulary's names, as its table lists them, are the values the
// format's page gives for its key.
template <class E>
void expect_documented(const std::string& doc, const std::string& key) {
  std::string row = "| `" + key + "` | ";
  for (const auto& entry : vocabulary(E{}))
    row.append(row.back() == ' ' ? "`" : ", `").append(entry.name).append("`");
  EXPECT_NE(doc.find(row + " |"), std::string::npos) << row;
}

TEST(SceneFormatDoc, ListsEveryVocabularysNames) {
  std::ifstream in(std::string(FORMSIM_SCENES_DIR) + "/../docs/scene-format.md");
  ASSERT_TRUE(in);
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // The planners are the registry's, in its order, each with its help.
  std::string row = "| `leader.planner` | ";
  for (const std::string& name : planner_names()) {
    row.append(row.back() == ' ' ? "`" : ", `").append(name).append("`");
    const std::string help_row = "| `" + name + "` | " + find_planner(name)->help + " |";
    EXPECT_NE(doc.find(help_row), std::string::npos) << help_row;
  }
  EXPECT_NE(doc.find(row + " |"), std::string::npos) << row;
  EXPECT_NE(doc.find("| `leader.planner_options` |"), std::string::npos);
  expect_documented<RegionTest>(doc, "leader.free_region_test");
  expect_documented<RegionShape>(doc, "leader.free_region_shape");
  expect_documented<SensorModel>(doc, "leader.sensor.model");
  expect_documented<RouteKind>(doc, "leader.route");
  expect_documented<ReshapeKind>(doc, "formation.reshape");
  expect_documented<ChainBearing>(doc, "formation.chain_bearing");
  expect_documented<Role>(doc, "agents[].role");
  expect_documented<Outcome>(doc, "expect.outcome");
}

// A name reads back as its value, and an unknown one is refused with the
// table's names.
template <class E>
void expect_round_trip() {
  for (const auto& entry : vocabulary(E{})) {
    EXPECT_STREQ(to_string(entry.value), entry.name);
    EXPECT_EQ(from_string<E>(entry.name), entry.value);
    EXPECT_NE(std::string(entry.help), "");
  }
  EXPECT_FALSE(from_string<E>("no_such_name").has_value());
}

TEST(Vocabulary, NamesRoundTrip) {
  expect_round_trip<RegionTest>();
  expect_round_trip<RegionShape>();
  expect_round_trip<SensorModel>();
  expect_round_trip<RouteKind>();
  expect_round_trip<ReshapeKind>();
  expect_round_trip<ChainBearing>();
  expect_round_trip<Role>();
  expect_round_trip<Outcome>();
  // The shipped planners come first, in the order messages have always listed them.
  EXPECT_EQ(planner_list(), "free_region, leader_only, straight");
  EXPECT_EQ(planner_list(", ", " or "), "free_region, leader_only or straight");
}

// The route, recovery, reshape and outcome keys, absent from the file, can
// all be set, and land in the model.
TEST(Overrides, RouteReshapeAndOutcomeKeys) {
  const Scene s = load_scene_string(
                      kMinimal, "m",
                      {"leader.route=grid", "leader.stall_time=4", "formation.reshape=scale",
                       "formation.min_spacing=8", "formation.reshape_gain=0.5",
                       "expect.outcome=unreachable", "expect.route_grid.reached_goal=false",
                       "expect.route_grid.reason=walled in", "expect.paper_test.reached_goal=false",
                       "expect.paper_test.reason=too wide", "formation.max_turn_accel_deg=40",
                       "formation.max_accel=3", "leader.predict_followers=false",
                       "leader.predict_movers=true", "leader.nearer_heading_deg=45"})
                      .scene;
  EXPECT_EQ(s.formations[0].leader.nearer_heading_deg, 45);
  EXPECT_FALSE(s.formations[0].leader.predict_followers);
  EXPECT_TRUE(s.formations[0].leader.predict_movers);
  // And it is saved, so that the scene loads back the same.
  EXPECT_NE(save_scene_string(s).find("predict_followers: false"), std::string::npos);
  EXPECT_FALSE(load_scene_string(save_scene_string(s), "saved")
                   .scene.formations[0]
                   .leader.predict_followers);
  EXPECT_EQ(s.formations[0].leader.route, RouteKind::Grid);
  EXPECT_EQ(s.formations[0].leader.stall_time, 4);
  EXPECT_EQ(s.formations[0].formation.reshape, ReshapeKind::Scale);
  EXPECT_EQ(s.formations[0].formation.min_spacing, 8);
  EXPECT_EQ(s.formations[0].formation.reshape_gain, 0.5);
  ASSERT_TRUE(s.expect);
  EXPECT_EQ(s.expect->outcome, "unreachable");
  EXPECT_EQ(s.expect->route_grid.reached_goal, false);
  EXPECT_EQ(s.expect->route_grid.reason, "walled in");
  EXPECT_EQ(s.expect->paper_test.reached_goal, false);
  EXPECT_EQ(s.expect->paper_test.reason, "too wide");
  EXPECT_EQ(s.formations[0].formation.max_turn_accel_deg, 40);
  EXPECT_EQ(s.formations[0].formation.max_accel, 3);
  // And they round-trip through the writer.
  const Scene again = load_scene_string(save_scene_string(s), "again").scene;
  EXPECT_EQ(save_scene_string(again), save_scene_string(s));
  EXPECT_EQ(again.formations[0].formation.min_spacing, 8);
  EXPECT_EQ(again.formations[0].formation.max_turn_accel_deg, 40);
  EXPECT_EQ(again.expect->outcome, "unreachable");
}

TEST(Overrides, LastOneWins) {
  EXPECT_EQ(load_scene_string(kMinimal, "m", {"formation.epsilon=1", "formation.epsilon=2"})
                .scene.formations[0]
                .formation.epsilon,
            2);
}

TEST(Overrides, BadOverridesFailWithSetAsFile) {
  struct Case {
    const char* set;
    const char* path;
  };
  for (const Case& c :
       {Case{"formation.epsilon=-1", "formation.epsilon"},
        Case{"formation.epsilon=abc", "formation.epsilon"},
        Case{"formation.epsilon=.nan", "formation.epsilon"},
        Case{"formation.epsilon=[1, 2]", "formation.epsilon"},
        Case{"formation.gains=1", "formation.gains"}, Case{"formation.nope=1", "formation.nope"},
        Case{"nope.x=1", "nope.x"}, Case{"agents=3", "agents"},
        Case{"agents[7].id=x", "agents[7].id"}, Case{"agents[x].id=x", "agents[x].id"},
        Case{"time.dt=5", "time.dt"}, Case{"version=2", "version"},
        Case{"leader.planner=teleport", "leader.planner"}, Case{"no_equals_sign", "no_equals_sign"},
        Case{"=5", "=5"}, Case{"formation..epsilon=1", "formation..epsilon"}}) {
    const SceneError e = load_error(kMinimal, {c.set});
    EXPECT_EQ(e.file(), "--set") << c.set << " -> " << e.what();
    EXPECT_EQ(e.line(), 0) << c.set;
    EXPECT_EQ(e.key_path(), c.path) << c.set << " -> " << e.what();
    EXPECT_EQ(std::string(e.what()).rfind(std::string("--set:0: "), 0), 0u) << e.what();
  }
}

TEST(Overrides, ErrorsElsewhereStillNameTheFile) {
  // An override that makes another key invalid: the error is about the pose
  // (agent now overlaps the wall), found in the file.
  std::string t = kMinimal;
  t += "bounds: [0, 0, 100, 100]\n";
  const SceneError e = load_error(t, {"formation.agent_radius=14"});
  EXPECT_EQ(e.file(), "t.yaml");
  EXPECT_EQ(e.key_path(), "agents[1].pose");
  EXPECT_EQ(e.line(), 8);
}

// ---- validate_scene on models built in code --------------------------------

TEST(Validate, CodeBuiltModel) {
  Scene s = load_scene_string(kMinimal, "m").scene;
  EXPECT_NO_THROW(validate_scene(s));
  Scene bad = s;
  bad.formations[0].formation.spacing = std::numeric_limits<double>::quiet_NaN();
  try {
    validate_scene(bad, "editor");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.file(), "editor");
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(e.key_path(), "formation.spacing");
  }
  bad = s;
  bad.obstacles.push_back(
      {Obstacle::Kind::Circle, Vec2(30, 52), 1, Vec2::Zero(), 0, {}, std::nullopt});
  try {
    validate_scene(bad);
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.key_path(), "agents[0].pose");
  }
  bad = s;
  bad.formations[0].agents[1].leaders.clear();
  EXPECT_THROW(validate_scene(bad), SceneError);
  bad = s;
  bad.formations[0].agents[0].role = Role::Sbc;
  bad.formations[0].agents[0].leaders = {"A2"};
  EXPECT_THROW(validate_scene(bad), SceneError);
}

TEST(Validate, LineFallsBackToParent) {
  const LoadedScene l = load_scene_string(kMinimal, "m.yaml");
  Scene bad = l.scene;
  bad.formations[0].formation.epsilon = -2;  // default, not in the file: line of `formation`
  try {
    validate_scene(bad, "m.yaml", l.lines);
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.line(), 4);
    EXPECT_EQ(e.key_path(), "formation.epsilon");
  }
}

TEST(SceneErrorFormat, OneLine) {
  const SceneError e("f.yaml", 3, "a.b", "bad\nthing");
  EXPECT_STREQ(e.what(), "f.yaml:3: a.b: bad thing");
  EXPECT_STREQ(SceneError("f.yaml", 1, "", "empty").what(), "f.yaml:1: empty");
}

// ---- geometry ---------------------------------------------------------------

TEST(Geometry, AreaAndWinding) {
  const std::vector<Vec2> sq{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  EXPECT_DOUBLE_EQ(geom::signed_area(sq), 4);
  std::vector<Vec2> cw(sq.rbegin(), sq.rend());
  EXPECT_DOUBLE_EQ(geom::signed_area(cw), -4);
  EXPECT_TRUE(geom::polygon_is_convex(sq));
  EXPECT_TRUE(geom::polygon_is_convex(cw));
  EXPECT_TRUE(geom::polygon_defect(sq).empty());
  EXPECT_TRUE(geom::polygon_defect(cw).empty());
}

TEST(Geometry, PolygonDefects) {
  EXPECT_NE(geom::polygon_defect({{0, 0}, {1, 0}}).find("at least 3"), std::string::npos);
  std::vector<Vec2> nine;
  for (int i = 0; i < 9; ++i)
    nine.emplace_back(std::cos(i * 2 * std::numbers::pi / 9),
                      std::sin(i * 2 * std::numbers::pi / 9));
  EXPECT_NE(geom::polygon_defect(nine).find("at most 8"), std::string::npos);
  nine.pop_back();
  EXPECT_TRUE(geom::polygon_defect(nine).empty());
  EXPECT_NE(geom::polygon_defect({{0, 0}, {1, 1}, {2, 2}}).find("degenerate"), std::string::npos);
  EXPECT_NE(geom::polygon_defect({{0, 0}, {2, 2}, {2, 0}, {0, 2}}).find("self-intersecting"),
            std::string::npos);
  EXPECT_NE(geom::polygon_defect({{0, 0}, {4, 0}, {4, 4}, {2, 1}, {0, 4}}).find("not convex"),
            std::string::npos);
  EXPECT_NE(geom::polygon_defect({{0, 0}, {1, 0}, {1, 0}, {0, 1}}).find("coincide"),
            std::string::npos);
  // Pentagram: turns one way everywhere but crosses itself.
  std::vector<Vec2> star;
  for (int i = 0; i < 5; ++i)
    star.emplace_back(std::cos(i * 4 * std::numbers::pi / 5),
                      std::sin(i * 4 * std::numbers::pi / 5));
  EXPECT_FALSE(geom::polygon_is_simple(star));
  EXPECT_FALSE(geom::polygon_defect(star).empty());
  // Collinear extra vertex on an edge is fine (Box2D drops it).
  EXPECT_TRUE(geom::polygon_defect({{0, 0}, {1, 0}, {2, 0}, {2, 2}}).empty());
}

TEST(Geometry, Segments) {
  EXPECT_TRUE(geom::segments_intersect({0, 0}, {2, 2}, {0, 2}, {2, 0}));
  EXPECT_FALSE(geom::segments_intersect({0, 0}, {1, 0}, {0, 1}, {1, 1}));
  EXPECT_TRUE(geom::segments_intersect({0, 0}, {2, 0}, {1, 0}, {1, 5}));  // touching
  EXPECT_TRUE(geom::segments_intersect({0, 0}, {2, 0}, {1, 0}, {3, 0}));  // collinear overlap
  EXPECT_FALSE(geom::segments_intersect({0, 0}, {1, 0}, {2, 0}, {3, 0}));
  EXPECT_DOUBLE_EQ(geom::distance_to_segment({1, 1}, {0, 0}, {2, 0}), 1);
  EXPECT_DOUBLE_EQ(geom::distance_to_segment({3, 0}, {0, 0}, {2, 0}), 1);
  EXPECT_DOUBLE_EQ(geom::distance_to_segment({3, 4}, {0, 0}, {0, 0}), 5);
}

TEST(Geometry, Circle) {
  EXPECT_TRUE(geom::point_in_circle({1, 1}, {0, 0}, 2));
  EXPECT_FALSE(geom::point_in_circle({2, 2}, {0, 0}, 2));
  EXPECT_DOUBLE_EQ(geom::signed_distance_to_circle({5, 0}, {0, 0}, 2), 3);
  EXPECT_DOUBLE_EQ(geom::signed_distance_to_circle({0, 0}, {0, 0}, 2), -2);
}

TEST(Geometry, Box) {
  EXPECT_TRUE(geom::point_in_box({0.9, 0.4}, {0, 0}, {2, 1}, 0));
  EXPECT_FALSE(geom::point_in_box({0.9, 0.6}, {0, 0}, {2, 1}, 0));
  EXPECT_TRUE(geom::point_in_box({0.4, 0.9}, {0, 0}, {2, 1}, 90));
  EXPECT_NEAR(geom::signed_distance_to_box({3, 0}, {0, 0}, {2, 1}, 0), 2, 1e-12);
  EXPECT_NEAR(geom::signed_distance_to_box({4, 4.5}, {0, 0}, {2, 1}, 0), 5, 1e-12);
  EXPECT_NEAR(geom::signed_distance_to_box({0, 0}, {0, 0}, {2, 1}, 0), -0.5, 1e-12);
  EXPECT_NEAR(geom::signed_distance_to_box({0, 3}, {0, 0}, {2, 1}, 90), 2, 1e-12);
  const auto c = geom::box_corners({1, 1}, {2, 2}, 45);
  EXPECT_NEAR(c[0].x(), 1, 1e-12);
  EXPECT_NEAR(c[0].y(), 1 - std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(std::abs(geom::signed_area({c.begin(), c.end()})), 4, 1e-12);
}

TEST(Geometry, Polygon) {
  const std::vector<Vec2> tri{{0, 0}, {4, 0}, {0, 4}};
  EXPECT_TRUE(geom::point_in_polygon({1, 1}, tri));
  EXPECT_TRUE(geom::point_in_polygon({2, 0}, tri));  // boundary
  EXPECT_FALSE(geom::point_in_polygon({3, 3}, tri));
  EXPECT_NEAR(geom::signed_distance_to_polygon({3, 3}, tri), std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(geom::signed_distance_to_polygon({1, 1}, tri), -1, 1e-12);
  EXPECT_NEAR(geom::signed_distance_to_polygon({-3, -4}, tri), 5, 1e-12);
}

TEST(Geometry, DiskVersusObstacle) {
  const Obstacle circle{Obstacle::Kind::Circle, Vec2(10, 0), 2, Vec2::Zero(), 0, {}, std::nullopt};
  EXPECT_TRUE(geom::disk_overlaps_obstacle({7, 0}, 1.5, circle));
  EXPECT_TRUE(geom::disk_overlaps_obstacle({7, 0}, 1.0, circle));  // touching counts
  EXPECT_FALSE(geom::disk_overlaps_obstacle({6, 0}, 1.5, circle));
  const Obstacle box{Obstacle::Kind::Box, Vec2(0, 0), 0, Vec2(2, 2), 45, {}, std::nullopt};
  EXPECT_TRUE(geom::disk_overlaps_obstacle({1.6, 0}, 0.3, box));  // corner at sqrt 2
  EXPECT_FALSE(geom::disk_overlaps_obstacle({1.6, 0}, 0.1, box));
  const Obstacle poly{Obstacle::Kind::Polygon,  Vec2::Zero(), 0, Vec2::Zero(), 0,
                      {{0, 0}, {4, 0}, {0, 4}}, std::nullopt};
  EXPECT_TRUE(geom::point_in_obstacle({1, 1}, poly));
  EXPECT_FALSE(geom::disk_overlaps_obstacle({3, 3}, 1.0, poly));
  EXPECT_TRUE(geom::disk_overlaps_obstacle({3, 3}, 1.5, poly));
  const auto bb = geom::obstacle_aabb(box);
  EXPECT_NEAR(bb[1].x(), std::sqrt(2.0), 1e-12);
  EXPECT_STREQ(geom::to_string(Obstacle::Kind::Box), "box");
}
