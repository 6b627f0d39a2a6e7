// Soak test (label "soak", opt-in: FORMSIM_SOAK=1, or
// `ctest -L soak`). 10^6 steps of the paper's scene with the goal out of
// reach (the leader is stopped short of it by an unpassable wall, and the
// duration is 10^4 s at dt = 0.01): no non-finite state, and the peak RSS
// grows by less than 20 MB between step 10^5 and step 10^6.
#include "formsim/scene/scene_io.hpp"
#include "formsim/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <sys/resource.h>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is in kB on Linux
}

}  // namespace

TEST(Soak, MillionStepsOfThePaperSceneStayFiniteAndFlat) {
  const char* on = std::getenv("FORMSIM_SOAK");
  if (!on || std::string(on) != "1") GTEST_SKIP() << "set FORMSIM_SOAK=1 to run the soak test";

  std::ifstream in(std::filesystem::path(FORMSIM_SCENES_DIR) / "paper.yaml");
  std::ostringstream text;
  text << in.rdbuf();
  // The goal stays where it is; a wall across the field in front of it
  // makes it unreachable, so the run lasts the full 10^4 s.
  const std::vector<std::string> sets = {"time.duration=10000"};
  std::string scene = text.str();
  const std::string marker = "obstacles:\n";
  const auto at = scene.find(marker);
  ASSERT_NE(at, std::string::npos);
  scene.insert(at + marker.size(), "  - box: {center: [265, 110], size: [4, 216]}\n");
  const formsim::LoadedScene l = formsim::load_scene_string(scene, "paper-soak.yaml", sets);
  formsim::Simulation sim(l.scene);

  constexpr std::uint64_t kSteps = 1'000'000;
  double rss_1e5 = 0;
  for (std::uint64_t i = 1; i <= kSteps; ++i) {
    ASSERT_FALSE(sim.finished()) << "finished early at step " << i;
    sim.step();  // throws NumericalError on a non-finite state
    if (i % 1000 == 0) {
      for (const auto& a : sim.frame().agents) {
        ASSERT_TRUE(std::isfinite(a.p.x()) && std::isfinite(a.p.y()) && std::isfinite(a.theta) &&
                    std::isfinite(a.v) && std::isfinite(a.w))
            << "step " << i;
      }
    }
    if (i == 100'000) {
      rss_1e5 = peak_rss_mb();
      std::printf("soak: peak RSS %.1f MB at 10^5 steps\n", rss_1e5);
    }
  }
  const double rss_1e6 = peak_rss_mb();
  std::printf("soak: peak RSS %.1f MB at 10^6 steps (growth %.1f MB), reached_goal %d\n", rss_1e6,
              rss_1e6 - rss_1e5, sim.metrics().reached_goal ? 1 : 0);
  RecordProperty("peak_rss_mb_1e5", std::to_string(rss_1e5));
  RecordProperty("peak_rss_mb_1e6", std::to_string(rss_1e6));
  EXPECT_LT(rss_1e6 - rss_1e5, 20.0);
}
