// The formsim executable, run as a user would (docs/design.md §5 contracts).
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace fs = std::filesystem;

namespace {

using formsim::test::quote;
using formsim::test::Result;
using formsim::test::slurp;
using formsim::test::TempDir;

using formsim::test::run_formsim;

std::vector<std::string> shipped_scenes() {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(FORMSIM_SCENES_DIR))
    if (e.path().extension() == ".yaml") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

std::string scene(const std::string& stem) {
  return (fs::path(FORMSIM_SCENES_DIR) / (stem + ".yaml")).string();
}

}  // namespace

TEST(Cli, HelpAndVersion) {
  const Result v = run_formsim("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.out.find("formsim"), std::string::npos);
  for (const char* sub : {"run", "check", "edit"}) {
    const Result h = run_formsim(std::string(sub) + " --help");
    EXPECT_EQ(h.code, 0) << sub;
    EXPECT_NE(h.out.find("SCENE"), std::string::npos) << sub << ": " << h.out;
  }
  EXPECT_EQ(run_formsim("").code, 2);  // a subcommand is required
  EXPECT_EQ(run_formsim("frobnicate").code, 2);
  EXPECT_EQ(run_formsim("run --no-such-option x.yaml").code, 2);
}

TEST(Cli, CheckShippedScenesPrintsOk) {
  const auto files = shipped_scenes();
  ASSERT_FALSE(files.empty());
  std::string args = "check";
  for (const auto& f : files) {
    args += ' ';
    args += quote(f);
  }
  const Result r = run_formsim(args);
  EXPECT_EQ(r.code, 0) << r.err;
  for (const auto& f : files) {
    std::string line = "ok ";
    line += f;
    line += '\n';
    EXPECT_NE(r.out.find(line), std::string::npos) << f;
  }
  // Only warnings on stderr: followers none of whose references is the
  // leader (wedge, diamond, hexagon, column), never the paper's triangle.
  std::istringstream err(r.err);
  for (std::string l; std::getline(err, l);)
    EXPECT_NE(l.find(": warning: "), std::string::npos) << l;
  EXPECT_EQ(r.err.find("paper.yaml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(
                "formation-wedge.yaml: warning: agents[3] (A4) follows A2, A3, neither the leader"),
            std::string::npos)
      << r.err;
  EXPECT_NE(
      r.err.find("formation-column.yaml: warning: agents[3] (A4) follows A3, not the leader: its "
                 "error adds to A3's (3 links from the leader)\n"),
      std::string::npos)
      << r.err;
  // The wedge's SSC rear rank holds separations alone: it swings off its slots in turns.
  EXPECT_NE(r.err.find("formation-wedge.yaml: warning: agents[3] (A4) follows A2, A3, neither the "
                       "leader: its error adds to theirs (2 links from the leader), and it swings "
                       "wide in turns"),
            std::string::npos)
      << r.err;
}

TEST(Cli, CheckBadFileExits2WithFileLine) {
  TempDir dir;
  const fs::path bad = dir.path / "bad.yaml";
  std::ofstream(bad) << slurp(scene("open-field")) << "no_such_key: 1\n";
  const Result r = run_formsim("check " + quote(scene("open-field")) + " " + quote(bad.string()));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("ok " + scene("open-field")), std::string::npos);
  EXPECT_EQ(r.out.find("ok " + bad.string()), std::string::npos);
  EXPECT_TRUE(std::regex_search(
      r.err,
      std::regex(std::regex_replace(bad.string(), std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)") +
                 ":[0-9]+: ")))
      << r.err;
  // One line per bad file.
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(Cli, RunWritesMetricsJson) {
  TempDir dir;
  const fs::path metrics = dir.path / "m.json";
  const Result r = run_formsim("run " + quote(scene("open-field")) + " --quiet --metrics " +
                               quote(metrics.string()));
  ASSERT_EQ(r.code, 0) << r.err;  // the open field is clean
  const auto j = nlohmann::json::parse(slurp(metrics));
  for (const char* key : {"scene", "planner", "seed", "steps", "sim_time", "contacts",
                          "reached_goal", "outcome", "time_to_goal", "path_length", "min_clearance",
                          "formation_error_rms", "formation_error_max", "wall_time_s"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["contacts"].get<int>(), 0);
  EXPECT_GT(j["steps"].get<long>(), 0);
  EXPECT_GT(j["wall_time_s"].get<double>(), 0.0);
  EXPECT_TRUE(j["reached_goal"].is_boolean());
  EXPECT_EQ(j["outcome"], j["reached_goal"].get<bool>() ? "reached" : "timed_out");
  EXPECT_NE(r.out.find(", outcome " + j["outcome"].get<std::string>() + "\n"), std::string::npos)
      << r.out;
  // One summary line on stdout, nothing on stderr with --quiet.
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_NE(r.out.find("steps"), std::string::npos);
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"m.json"});
}

// A goal walled in: the summary line and the metrics say unreachable, and
// the run ends well before its duration (exit 0: completed without contacts).
TEST(Cli, RunSaysWhenTheGoalIsUnreachable) {
  TempDir dir;
  const fs::path metrics = dir.path / "m.json";
  const Result r = run_formsim("run walled-goal -q --metrics " + quote(metrics.string()));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("outcome unreachable"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(slurp(metrics));
  EXPECT_EQ(j["outcome"], "unreachable");
  EXPECT_EQ(j["formations"][0]["outcome"], "unreachable");
  EXPECT_LT(j["sim_time"].get<double>(), 150.0);
}

// Every family of generated scenes is written, named by family and seed,
// and loads as a valid scene; an unknown family is refused.
TEST(Cli, GenerateWritesEveryFamily) {
  TempDir dir;
  std::vector<std::string> expected;
  for (const char* family : {"open", "traps", "pockets", "mazes", "shapes", "moving"}) {
    const Result r = run_formsim(std::string("generate --family ") + family +
                                 " --seed 5 --count 2 " + quote(dir.path.string()));
    EXPECT_EQ(r.code, 0) << r.err;
    const std::string stem = std::string(family) == "open" ? "generated" : family;
    expected.push_back(stem + "-5.yaml");
    expected.push_back(stem + "-6.yaml");
  }
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(dir.entries(), expected);
  for (const char* file : {"traps-5.yaml", "mazes-6.yaml", "moving-5.yaml", "shapes-6.yaml"}) {
    const Result check = run_formsim("check " + quote((dir.path / file).string()));
    EXPECT_EQ(check.code, 0) << file << ": " << check.err;
  }
  const Result bad = run_formsim("generate --family labyrinths " + quote(dir.path.string()));
  EXPECT_EQ(bad.code, 2);
}

TEST(Cli, RunAppliesSetAndPlannerOverrides) {
  TempDir dir;
  const fs::path metrics = dir.path / "m.json";
  const Result r =
      run_formsim("run --set time.duration=1.5 --planner straight " + quote(scene("open-field")) +
                  " -q --metrics " + quote(metrics.string()));
  ASSERT_TRUE(r.code == 0 || r.code == 3) << r.err;
  const auto j = nlohmann::json::parse(slurp(metrics));
  EXPECT_EQ(j["planner"], "straight");
  EXPECT_LE(j["sim_time"].get<double>(), 1.5 + 1e-6);
}

TEST(Cli, RunBadInputExits2) {
  const Result planner = run_formsim("run " + quote(scene("open-field")) + " --planner warp_drive");
  EXPECT_EQ(planner.code, 2);
  EXPECT_NE(planner.err.find("planner"), std::string::npos) << planner.err;
  EXPECT_EQ(std::count(planner.err.begin(), planner.err.end(), '\n'), 1) << planner.err;

  const Result size = run_formsim("run " + quote(scene("open-field")) + " --size 12by7");
  EXPECT_EQ(size.code, 2);
  EXPECT_NE(size.err.find("--size"), std::string::npos) << size.err;

  const Result missing = run_formsim("run /no/such/scene.yaml");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("/no/such/scene.yaml"), std::string::npos) << missing.err;

  const Result set =
      run_formsim("run " + quote(scene("open-field")) + " --set formation.epsilon=abc");
  EXPECT_EQ(set.code, 2);
  EXPECT_EQ(std::count(set.err.begin(), set.err.end(), '\n'), 1) << set.err;
  // A leader key set on a scene of several formations names the keys to set.
  const Result multi =
      run_formsim("run " + quote(scene("multi-head-on")) + " --set leader.free_region_test=paper");
  EXPECT_EQ(multi.code, 2);
  EXPECT_EQ(std::count(multi.err.begin(), multi.err.end(), '\n'), 1) << multi.err;
  EXPECT_NE(multi.err.find("formations[i].leader.free_region_test"), std::string::npos)
      << multi.err;
}

TEST(Cli, UnwritableMetricsExits1AndLeavesNothing) {
  TempDir dir;
  const fs::path blocker = dir.path / "file";
  std::ofstream(blocker) << "x";
  const fs::path metrics = blocker / "m.json";  // under a regular file: unwritable even for root
  const Result r =
      run_formsim("run " + quote(scene("open-field")) + " -q --metrics " + quote(metrics.string()));
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err.rfind("formsim: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(metrics.string()), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"file"});
}

TEST(Cli, RunWritesVideoAndTrace) {
  TempDir dir;
  const fs::path video = dir.path / "v.mp4", trace = dir.path / "t.csv";
  const Result r = run_formsim("run " + quote(scene("open-field")) +
                               " -q --set time.duration=1 --size 320x180 --video " +
                               quote(video.string()) + " --trace " + quote(trace.string()));
  ASSERT_TRUE(r.code == 0 || r.code == 3) << r.err;
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"t.csv", "v.mp4"}));
  EXPECT_GT(fs::file_size(video), 0u);
  EXPECT_EQ(slurp(trace).rfind("t,id,x,y,theta,v,omega", 0), 0u);
}

// A run over a second prints progress (stderr is not a terminal here: plain
// lines): the time against duration and the way to the goal, which the
// paper scene covers in about half its duration.
TEST(Cli, ProgressShowsTheWayToTheGoal) {
  TempDir dir;
  const Result r =
      run_formsim("run paper --size 640x360 --video " + quote((dir.path / "v.mp4").string()));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::regex line(R"(formsim: t = [0-9.]+ / 120 s \( *([0-9]+)%\), +([0-9]+)% of the way )"
                        R"(to the goal, [0-9]+ steps/s, contacts 0)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.err, m, line)) << r.err;
  EXPECT_GT(std::stoi(m[2]), std::stoi(m[1]));  // the goal comes first
}

TEST(Cli, EditWithoutDisplayExits1) {
  const Result r =
      run_formsim("edit " + quote(scene("open-field")), "env -u DISPLAY -u WAYLAND_DISPLAY");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "formsim: no display\n");
}

namespace {

// A machine without a usable video encoder (here: both hidden) gets one
// clear line, exit 1, and no file.
TEST(Cli, MissingCodecIsOneLineExit1) {
  for (const char* command : {"run", "compare"}) {
    SCOPED_TRACE(command);
    TempDir dir("codec");
    const std::string video = dir / "v.mp4";
    const Result r = run_formsim(std::string(command) + " " + quote(scene("open-field")) +
                                     " -q --set time.duration=1 --video " + quote(video),
                                 "FORMSIM_VIDEO_HIDE_ENCODERS=libx264,mpeg4");
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(r.err, "formsim: cannot open video writer for " + video +
                         " (tried avc1, mp4v): mpeg4 is hidden by FORMSIM_VIDEO_HIDE_ENCODERS\n");
    EXPECT_TRUE(dir.entries().empty());
  }
}

// The encoder is a module loaded on the first video (ui/mp4): a missing one
// is one line and exit 1, like a missing codec; headless runs never need it.
TEST(Cli, MissingMp4ModuleIsOneLineExit1) {
  TempDir dir("module");
  const std::string video = dir / "v.mp4";
  const std::string env = "FORMSIM_MP4_MODULE=" + quote(dir / "none.so");
  const Result r = run_formsim(
      "run " + quote(scene("open-field")) + " -q --set time.duration=1 --video " + quote(video),
      env);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err,
            "formsim: cannot open video writer for " + video +
                " (tried avc1, mp4v): the MP4 module libformsim_mp4.so is missing (looked for " +
                (dir / "none.so") + "; set FORMSIM_MP4_MODULE to its path)\n");
  EXPECT_TRUE(dir.entries().empty());
  const Result headless =
      run_formsim("run " + quote(scene("open-field")) + " -q --set time.duration=1", env);
  EXPECT_EQ(headless.code, 0) << headless.err;
}

}  // namespace

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

// formsim test: the shipped scenes pass; a folder with one failing scene
// gives exit 1, one FAIL line and JUnit XML with one <failure>.
TEST(CliTest, ShippedScenesPassAndAFailingExpectationFails) {
  const Result all = run_formsim("test " + quote(FORMSIM_SCENES_DIR) + " --jobs 2");
  ASSERT_EQ(all.code, 0) << all.out << all.err;
  EXPECT_NE(all.out.find("\n22 passed, 0 failed\n"), std::string::npos) << all.out;
  EXPECT_EQ(std::count(all.out.begin(), all.out.end(), '\n'), 23) << all.out;

  TempDir d;
  std::string text = slurp(scene("open-field"));
  const std::size_t at = text.find("\nexpect:");
  ASSERT_NE(at, std::string::npos);
  text = text.substr(0, at) + "\nexpect: {contacts: 0, max_time_to_goal: 30}\n";
  write_text(d.path / "tight.yaml", text);
  write_text(d.path / "paper.yaml", slurp(scene("paper")));
  const fs::path junit = d.path / "junit.xml";
  const Result r =
      run_formsim("test " + quote(d.path.string()) + " --junit " + quote(junit.string()));
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("FAIL " + (d.path / "tight.yaml").string() +
                       ": time_to_goal 39.35 s, expected at most 30 s\n"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("FAIL "), r.out.rfind("FAIL ")) << r.out;  // one FAIL line
  EXPECT_NE(r.out.find("1 passed, 1 failed\n"), std::string::npos) << r.out;
  const std::string xml = slurp(junit);
  EXPECT_NE(xml.find("tests=\"2\" failures=\"1\" errors=\"0\""), std::string::npos) << xml;
  std::size_t failures = 0;
  for (std::size_t p = 0; (p = xml.find("<failure ", p)) != std::string::npos; ++p) ++failures;
  EXPECT_EQ(failures, 1u) << xml;

  const Result papr = run_formsim("test papr");
  EXPECT_EQ(papr.code, 2);
  EXPECT_NE(papr.out.find("ERROR papr:0: no such scene file, nor a shipped scene of that name (did "
                          "you mean 'paper'?)"),
            std::string::npos)
      << papr.out;

  write_text(d.path / "bad.yaml", "version: 2\n");
  const Result bad = run_formsim("test " + quote(d.path.string()));
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("ERROR " + (d.path / "bad.yaml").string() + ":1: version:"),
            std::string::npos)
      << bad.out;
}

// run --strict: 4 when the goal is missed without contacts, else as run.
TEST(CliTest, StrictRunExitsFourWhenTheGoalIsMissed) {
  EXPECT_EQ(run_formsim("run walled-goal -q --strict").code, 4);
  EXPECT_EQ(run_formsim("run walled-goal -q").code, 0);
  EXPECT_EQ(run_formsim("run paper -q --strict").code, 0);
}

// Errors that say how to fix: one line each, with the fix or the nearest name.
TEST(CliErrors, SayHowToFix) {
  TempDir d;
  const std::string paper = slurp(scene("paper"));
  auto check_line = [&](const std::string& text) {
    write_text(d.path / "s.yaml", text);
    const Result r = run_formsim("check " + quote((d.path / "s.yaml").string()));
    EXPECT_EQ(r.code, 2) << text;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    return r.err;
  };
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = paper;
    const std::size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  };
  EXPECT_NE(check_line(replaced("version: 1\n", ""))
                .find("version: missing required key: write "
                      "version: 1"),
            std::string::npos);
  const std::string time_line = paper.substr(
      paper.find("time:"), paper.find('\n', paper.find("time:")) - paper.find("time:"));
  EXPECT_NE(check_line(replaced(time_line + "\n", ""))
                .find("time: missing required key: write "
                      "time: {duration: 60}"),
            std::string::npos);
  EXPECT_NE(check_line(replaced(time_line, "time: {dt: 0.01}"))
                .find("time.duration: missing required key: write duration: 60"),
            std::string::npos);
  EXPECT_NE(check_line(replaced("angle_deg:", "angle:"))
                .find(".box.angle: unknown key (did you mean 'angle_deg'?)"),
            std::string::npos);
  // time.dt is optional: 0.01 s.
  write_text(d.path / "no-dt.yaml", replaced(time_line, "time: {duration: 70}"));
  EXPECT_EQ(run_formsim("check " + quote((d.path / "no-dt.yaml").string())).code, 0);

  const Result papr = run_formsim("run papr -q");
  EXPECT_EQ(papr.code, 2);
  EXPECT_NE(papr.err.find("papr:0: no such scene file, nor a shipped scene of that name (did you "
                          "mean 'paper'?); the shipped scenes are cluttered, "),
            std::string::npos)
      << papr.err;
  const Result set = run_formsim("run paper -q --set formation.epsilom=5");
  EXPECT_EQ(set.code, 2);
  EXPECT_NE(set.err.find("(did you mean 'epsilon'?)"), std::string::npos) << set.err;
  const Result runn = run_formsim("runn paper");
  EXPECT_EQ(runn.code, 2);
  EXPECT_EQ(runn.err.rfind("formsim: unknown subcommand 'runn' (did you mean 'run'?); the "
                           "subcommands are run, check, edit, generate, compare, sweep, test",
                           0),
            0u)
      << runn.err;
  const Result no_out = run_formsim("sweep paper");
  EXPECT_EQ(no_out.code, 2);
  EXPECT_EQ(no_out.err, "formsim: --out is required (see formsim sweep --help)\n");
  const Result count = run_formsim("generate --count 0 " + quote((d.path / "g").string()));
  EXPECT_EQ(count.code, 2);
  EXPECT_EQ(std::count(count.err.begin(), count.err.end(), '\n'), 1) << count.err;
  EXPECT_EQ(count.err.rfind("formsim: --count: ", 0), 0u) << count.err;
  for (const auto& [opt, file] : {std::pair{"--video", "x.avi"}, {"--plot", "p.jpg"}}) {
    const std::string target = (d.path / file).string();
    const Result r = run_formsim(std::string("run paper -q ") + opt + " " + quote(target));
    EXPECT_EQ(r.code, 2) << opt;
    EXPECT_NE(r.err.find("formsim writes"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(target));
  }
}

// A start square of side 30 with spacing 20: valid, with a warning that
// says where the shape comes from.
TEST(CliErrors, WarnsWhenStartPosesDisagreeWithSpacing) {
  TempDir d;
  std::string text = slurp(scene("paper"));
  const std::size_t at = text.find("spacing: 20");
  ASSERT_NE(at, std::string::npos);
  write_text(d.path / "s.yaml", text.replace(at, 11, "spacing: 30"));
  const Result r = run_formsim("check " + quote((d.path / "s.yaml").string()));
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.err.find("warning: formation.spacing: the start poses' side is 20 (A2 to A1), not "
                       "30: the formation keeps the start poses' shape"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(run_formsim("check paper").err, "");  // the shipped paper scene agrees
}
