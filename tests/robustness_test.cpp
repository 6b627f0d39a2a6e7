// Robustness of `formsim run`: interrupted runs (SIGINT, SIGTERM)
// leave no partial or temporary outputs, output failures (unwritable path,
// missing folder, full disk) are one line and exit 1 with nothing left
// behind, and a numerically exploding simulation stops with NumericalError.
#include "formsim/scene/scene_io.hpp"
#include "formsim/sim/simulation.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;

namespace {

using formsim::test::slurp;

// A scratch folder for one test.
struct ScratchDir : formsim::test::TempDir {
  ScratchDir() : TempDir("robustness") {}
  const fs::path& path() const { return dir(); }
};

using formsim::test::Child;

std::string scene(const std::string& stem) {
  return (fs::path(FORMSIM_SCENES_DIR) / (stem + ".yaml")).string();
}

int line_count(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

bool has_temp_file(const ScratchDir& d, const fs::path& sub = {}) {
  static const std::regex temp(R"(^\..*\.tmp-.*)");
  for (const std::string& e : d.entries(sub))
    if (std::regex_match(e, temp)) return true;
  return false;
}

// Video at 30 fps of a 120 s scene: a ~40 s render; the signal lands mid-run.
void interrupt_mid_render(int sig, int want_code) {
  ScratchDir d;
  const fs::path video = d.path() / "OUT.mp4", metrics = d.path() / "OUT.json";
  Child c(d.path(), {"run", scene("paper"), "--quiet", "--video", video.string(), "--metrics",
                     metrics.string()});
  // Mid-render: the temporary video exists (slow machines and sanitizer
  // builds start slower), then ~1.5 s into the run.
  const auto start = std::chrono::steady_clock::now();
  while (!has_temp_file(d) && std::chrono::steady_clock::now() - start < std::chrono::seconds(20))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_TRUE(has_temp_file(d)) << "no temporary video after 20 s";
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  c.signal(sig);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(c.wait(), want_code) << c.err();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
  EXPECT_EQ(line_count(c.err()), 1) << c.err();
  EXPECT_EQ(c.err().rfind("formsim: ", 0), 0u) << c.err();
  EXPECT_NE(c.err().find("no outputs written"), std::string::npos) << c.err();
  EXPECT_EQ(c.out(), "");
  // Nothing, or (had the run finished first) complete files; never temporaries.
  EXPECT_FALSE(has_temp_file(d)) << testing::PrintToString(d.entries());
  if (fs::exists(metrics)) {
    EXPECT_TRUE(nlohmann::json::accept(slurp(metrics)));
  }
  EXPECT_EQ(fs::exists(video), fs::exists(metrics));
  EXPECT_FALSE(fs::exists(video)) << "the run finished before the signal; the test proves less";
}

// The scene text with one line replaced (the gains), for in-process runs.
std::string with_gains(const std::string& gains) {
  std::string text = slurp(scene("paper"));
  const std::string from = "gains: {k1: 1, k2: 1}";
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("paper.yaml has no line '" + from + "'");
  return text.replace(at, from.size(), gains);
}

}  // namespace

// ---- interrupted runs -------------------------------------------------------

TEST(Robustness, SigintMidRenderExits130AndLeavesNothing) { interrupt_mid_render(SIGINT, 130); }

TEST(Robustness, SigtermMidRenderExits143AndLeavesNothing) { interrupt_mid_render(SIGTERM, 143); }

// ---- output failures --------------------------------------------------------

namespace {
void expect_one_line_failure(const Child& c, int code, const std::string& mentions) {
  EXPECT_EQ(code, 1) << c.err();
  EXPECT_EQ(line_count(c.err()), 1) << c.err();
  EXPECT_EQ(c.err().rfind("formsim: ", 0), 0u) << c.err();
  EXPECT_NE(c.err().find(mentions), std::string::npos) << c.err();
}
}  // namespace

TEST(Robustness, UnwritableOutputPathExits1) {
  ScratchDir d;
  fs::create_directories(d.path() / "ro");
  fs::permissions(d.path() / "ro", fs::perms::owner_read | fs::perms::owner_exec);
  const fs::path target = d.path() / "ro" / "m.json";
  Child c(d.path(), {"run", scene("open-field"), "--quiet", "--set", "time.duration=1", "--metrics",
                     target.string()});
  const int code = c.wait();
  if (::geteuid() == 0) {
    // root writes through permission bits; use a path under a regular file instead.
    fs::permissions(d.path() / "ro", fs::perms::owner_all);
    std::ofstream(d.path() / "file") << "x";
    const fs::path under = d.path() / "file" / "m.json";
    Child c2(d.path(), {"run", scene("open-field"), "--quiet", "--set", "time.duration=1",
                        "--metrics", under.string()});
    expect_one_line_failure(c2, c2.wait(), under.string());
    EXPECT_EQ(d.entries(), (std::vector<std::string>{"file", "ro"}));
    return;
  }
  expect_one_line_failure(c, code, target.string());
  EXPECT_TRUE(d.entries("ro").empty());
}

TEST(Robustness, MissingDirectoryExits1) {
  ScratchDir d;
  for (const auto& [opt, file] : {std::pair{"--metrics", "out.json"},
                                  {"--trace", "out.csv"},
                                  {"--video", "out.mp4"},
                                  {"--plot", "out.png"}}) {
    SCOPED_TRACE(opt);
    const fs::path target = d.path() / "no-such-dir" / file;
    Child c(d.path(), {"run", scene("open-field"), "--quiet", "--set", "time.duration=1", opt,
                       target.string()});
    expect_one_line_failure(c, c.wait(), target.string());
    EXPECT_TRUE(d.entries().empty()) << testing::PrintToString(d.entries());
  }
}

TEST(Robustness, FullDiskMetricsExits1) {
  ScratchDir d;
  // /dev/full: outputs go to a temporary file renamed over the target, which
  // would replace the device node; the CLI refuses non-regular targets up
  // front. (A real full disk: FullTmpfsVideoExits1AndLeavesNothing.)
  Child c(d.path(), {"run", scene("open-field"), "--quiet", "--set", "time.duration=1", "--metrics",
                     "/dev/full"});
  expect_one_line_failure(c, c.wait(), "/dev/full");
  EXPECT_TRUE(fs::is_character_file("/dev/full"));
}

namespace {
void full_tmpfs(const char* opt, const char* name, const char* size = "size=64k") {
  ScratchDir d;
  const fs::path mnt = d.path() / "tiny";
  fs::create_directories(mnt);
  if (::mount("tmpfs", mnt.c_str(), "tmpfs", 0, size) != 0)
    GTEST_SKIP() << "cannot mount a tmpfs here (needs root): " << std::strerror(errno);
  struct Unmount {
    fs::path p;
    ~Unmount() { ::umount2(p.c_str(), MNT_DETACH); }
  } unmount{mnt};
  const fs::path target = mnt / name;
  Child c(d.path(), {"run", scene("open-field"), "--quiet", "--set", "time.duration=5", "--size",
                     "640x360", opt, target.string()});
  expect_one_line_failure(c, c.wait(), target.string());
  EXPECT_TRUE(d.entries("tiny").empty()) << testing::PrintToString(d.entries("tiny"));
}
}  // namespace

// A 64 kB tmpfs (root only; skipped otherwise): the trace does not fit.
TEST(Robustness, FullTmpfsTraceExits1AndLeavesNothing) { full_tmpfs("--trace", "t.csv"); }

// The encoder's write error (or, failing that, VideoSink::finish() reading
// the file back) refuses a video that lost frames. The whole 5 s video is
// ~36 kB: a 16 kB tmpfs cannot hold it.
TEST(Robustness, FullTmpfsVideoExits1AndLeavesNothing) {
  full_tmpfs("--video", "v.mp4", "size=16k");
}

// ---- numerical guards -------------------------------------------------------

// Absurd gains (valid: positive and finite) would make the followers'
// commands overflow; saturation clips them, so every state stays finite and
// nothing throws. (A state that does go non-finite stops the run with a
// NumericalError: Simulation.NonFiniteStateThrowsNumericalError.)
TEST(Robustness, HugeGainsAreClippedAndStayFinite) {
  for (const char* gains : {"gains: {k1: 1e308, k2: 1e308}", "gains: {k1: 1e300, k2: 1}"}) {
    SCOPED_TRACE(gains);
    const formsim::LoadedScene l = formsim::load_scene_string(with_gains(gains), "huge-gains.yaml");
    formsim::Simulation sim(l.scene);
    int steps = 0;
    EXPECT_NO_THROW({
      for (; steps < 2000 && !sim.finished(); ++steps) {
        sim.step();
        for (const auto& a : sim.frame().agents)
          ASSERT_TRUE(std::isfinite(a.p.x()) && std::isfinite(a.p.y()) && std::isfinite(a.theta))
              << "non-finite state published at step " << sim.frame().step;
      }
    });
    EXPECT_EQ(steps, 2000);
  }
}

// The CLI runs such a scene to its end: exit 0, and its metrics.
TEST(Robustness, CliRunsHugeGainsToTheEnd) {
  ScratchDir d;
  const fs::path file = d.path() / "huge-gains.yaml";
  std::ofstream(file) << with_gains("gains: {k1: 1e308, k2: 1e308}");
  const fs::path metrics = d.path() / "m.json", trace = d.path() / "t.csv";
  Child c(d.path(), {"run", file.string(), "--quiet", "--set", "time.duration=5", "--metrics",
                     metrics.string(), "--trace", trace.string()});
  EXPECT_EQ(c.wait(), 0) << c.err();
  const auto j = nlohmann::json::parse(slurp(metrics));
  EXPECT_EQ(j["steps"].get<long>(), 500);
  EXPECT_TRUE(fs::exists(trace));
}
