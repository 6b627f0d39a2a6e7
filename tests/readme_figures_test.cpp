// The README's tables (the shipped scenes, the paper's result, the
// generated families) state what runs do: each row is run here and must say
// what the run does, so the figures cannot go stale.
#include "formsim/generator.hpp"
#include "formsim/registry.hpp"
#include "formsim/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace formsim {
namespace {

std::string readme() {
  std::ifstream in(std::filesystem::path(FORMSIM_SCENES_DIR).parent_path() / "README.md");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(ReadmeFigures, TheSceneTableSaysWhatEachRunDoes) {
  const std::string text = readme();
  const std::size_t start = text.find("\n## Scenes");
  ASSERT_NE(start, std::string::npos) << "README.md has no Scenes section";
  // | `name` | what it tests | N contacts, T s [(oracle)] ... |
  // or                         | N contacts, `outcome: unreachable` at T s |
  const std::regex row(
      R"(\n\| `([a-z-]+)` \|[^|\n]*\| (\d+) contacts, (`outcome: unreachable` at )?(\d+\.\d) s( \(oracle\))?)");
  int rows = 0;
  const std::string table = text.substr(start, text.find("\n## ", start + 1) - start);
  for (std::sregex_iterator it(table.begin(), table.end(), row), end; it != end; ++it) {
    const std::smatch& m = *it;
    const std::string name = m[1];
    Scene scene = registry::shipped(name);
    if (m[5].matched)
      for (FormationEntry& f : scene.formations) f.leader.sensor.model = SensorModel::Oracle;
    Simulation sim(scene, {});
    sim.run();
    const Metrics got = sim.metrics();
    const double said = std::stod(m[4]);
    EXPECT_EQ(got.contacts, std::stoi(m[2])) << name;
    if (m[3].matched) {
      EXPECT_EQ(got.outcome, "unreachable") << name;
      EXPECT_NEAR(got.sim_time, said, 0.051) << name;
    } else {
      ASSERT_TRUE(got.time_to_goal.has_value()) << name << " does not reach its goal";
      EXPECT_NEAR(*got.time_to_goal, said, 0.051) << name;
    }
    ++rows;
  }
  EXPECT_EQ(rows, static_cast<int>(registry::shipped_scene_files().size()))
      << "every shipped scene has a row the test reads";
}

// The paper's result: each row's planner, sensor model and noise (and eq. 7
// where it says so) give its contacts, time, path, clearance and error.
TEST(ReadmeFigures, ThePapersResultTableSaysWhatEachRunDoes) {
  const std::string text = readme();
  const std::size_t start = text.find("\n## The paper's result");
  ASSERT_NE(start, std::string::npos);
  const std::string table = text.substr(start, text.find("\n## ", start + 1) - start);
  const std::regex row(
      R"(\n\| `([a-z_]+)`([^|]*)\| (points|oracle) \| ([0-9.]+) \| \*\*(\d+)\*\* \| yes \| )"
      R"(([0-9.]+) s \| ([0-9.]+) \| ([0-9.]+) \| ([0-9.]+) / ([0-9.]+) \|)");
  int rows = 0;
  for (std::sregex_iterator it(table.begin(), table.end(), row), end; it != end; ++it) {
    const std::smatch& m = *it;
    Scene scene = registry::shipped("paper");
    LeaderSpec& leader = scene.formations[0].leader;
    leader.planner = m[1];
    leader.sensor.model = m[3] == "oracle" ? SensorModel::Oracle : SensorModel::Points;
    leader.sensor.noise = std::stod(m[4]);
    if (std::string(m[2]).find("free_region_test: paper") != std::string::npos)
      leader.free_region_test = RegionTest::Paper;
    Simulation sim(scene, {});
    sim.run();
    const Metrics got = sim.metrics();
    const std::string what = m.str(0);
    EXPECT_EQ(got.contacts, std::stoi(m[5])) << what;
    ASSERT_TRUE(got.time_to_goal.has_value()) << what;
    EXPECT_NEAR(*got.time_to_goal, std::stod(m[6]), 0.051) << what;
    EXPECT_NEAR(got.path_length, std::stod(m[7]), 0.051) << what;
    EXPECT_NEAR(got.min_clearance, std::stod(m[8]), 0.051) << what;
    EXPECT_NEAR(got.formation_error_rms, std::stod(m[9]), 0.00051) << what;
    EXPECT_NEAR(got.formation_error_max, std::stod(m[10]), 0.00051) << what;
    ++rows;
  }
  EXPECT_EQ(rows, 6);
}

// The generated families' table: 50 scenes of each (seeds 500-549), default
// settings; each row's runs with contacts, goals reached, runs whose
// formation error rms is over 0.05 d, and stalls over 10 s.
class FamilyRow : public ::testing::TestWithParam<std::string> {};

TEST_P(FamilyRow, TheReadmeSaysWhatFiftyRunsDo) {
  const std::string name = GetParam();
  const std::string text = readme();
  const std::regex row("\\n\\| `" + name +
                       R"(` \| (\d+)[^|]*\| (\d+)[^|]*\| (\d+)[^|]*\| (\d+)[^|]*\|)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(text, m, row)) << "README.md has no row for " << name;
  const registry::Family* family = nullptr;
  for (const registry::Family& f : registry::families())
    if (f.name == name) family = &f;
  ASSERT_NE(family, nullptr);
  int contacts = 0, reached = 0, rms = 0, stalls = 0;
  for (std::uint64_t seed = 500; seed < 550; ++seed) {
    Simulation sim(family->make(seed), {});
    sim.run();
    const Metrics got = sim.metrics();
    contacts += got.contacts > 0;
    reached += got.reached_goal;
    rms += got.formation_error_rms > 0.05;
    stalls += got.longest_stall > 10;
  }
  EXPECT_EQ(contacts, std::stoi(m[1])) << name << " runs with contacts";
  EXPECT_EQ(reached, std::stoi(m[2])) << name << " reached";
  EXPECT_EQ(rms, std::stoi(m[3])) << name << " rms over 0.05 d";
  EXPECT_EQ(stalls, std::stoi(m[4])) << name << " stalls over 10 s";
}

INSTANTIATE_TEST_SUITE_P(GeneratedFamilies, FamilyRow,
                         ::testing::Values("pockets", "mazes", "shapes", "moving"));

}  // namespace
}  // namespace formsim
