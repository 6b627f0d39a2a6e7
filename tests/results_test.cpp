// Results people can look at: plots, compare, sweeps, sharding, through the
// formsim program (the sweep's spec and CSV alone: parameter_sweep_test.cpp).
#include "formsim/sweep.hpp"

#include "media_support.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

namespace fs = std::filesystem;
using namespace formsim::sweep;

namespace {

using formsim::test::quote;
using formsim::test::Result;
using formsim::test::run_formsim;
using formsim::test::slurp;
using formsim::test::TempDir;

std::string scene(const std::string& stem) {
  return quote((fs::path(FORMSIM_SCENES_DIR) / (stem + ".yaml")).string());
}

// A short sweep of the open field: 3 epsilons x 2 seeds, 5 simulated seconds.
const char* kSweepArgs = " --set time.duration=4 --set formation.epsilon=1,2,3 --seeds 1..2 -q";

// The rows without the wall-time column.
std::vector<std::vector<std::string>> rows_without_wall_time(const std::string& csv) {
  const CsvTable t = parse_csv(csv);
  const int wall = t.column("wall_time_s");
  EXPECT_GE(wall, 0);
  std::vector<std::vector<std::string>> out;
  for (auto r : t.rows) {
    r.erase(r.begin() + wall);
    out.push_back(r);
  }
  return out;
}

// Distinct colours, and the share of pixels that differ from the corner's.
std::pair<std::size_t, double> colour_stats(const cv::Mat& img) {
  std::set<std::uint32_t> colours;
  const cv::Vec3b bg = img.at<cv::Vec3b>(0, 0);
  std::size_t other = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      colours.insert(static_cast<std::uint32_t>(p[0]) << 16 | p[1] << 8 | p[2]);
      other += p != bg;
    }
  return {colours.size(), static_cast<double>(other) / (img.rows * img.cols)};
}

}  // namespace

TEST(Sweep, OneRowPerCombinationAndJobsDoNotChangeRows) {
  TempDir d;
  const Result one = run_formsim(std::string("sweep ") + scene("open-field") + kSweepArgs +
                                 " --jobs 1 --out " + quote(d / "one"));
  ASSERT_EQ(one.code, 0) << one.err;
  const Result two = run_formsim(std::string("sweep ") + scene("open-field") + kSweepArgs +
                                 " --jobs 2 --out " + quote(d / "two"));
  ASSERT_EQ(two.code, 0) << two.err;

  const std::string csv1 = slurp(d / "one/results.csv");
  const CsvTable t = parse_csv(csv1);
  ASSERT_EQ(t.rows.size(), 6u);
  const int eps = t.column("formation.epsilon"), seed = t.column("seed");
  ASSERT_GE(eps, 0);
  ASSERT_GE(seed, 0);
  const char* want_eps[] = {"1", "1", "2", "2", "3", "3"};
  const char* want_seed[] = {"1", "2", "1", "2", "1", "2"};
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    EXPECT_EQ(t.rows[i][0], std::to_string(i));
    EXPECT_EQ(t.rows[i][eps], want_eps[i]);
    EXPECT_EQ(t.rows[i][seed], want_seed[i]);
    EXPECT_EQ(t.rows[i][t.column("status")], "ok");
  }
  for (const char* col : {"contacts", "time_to_goal", "min_clearance", "formation_error_rms",
                          "path_length", "reached_goal", "steps", "wall_time_s"})
    EXPECT_GE(t.column(col), 0) << col;
  EXPECT_EQ(rows_without_wall_time(csv1), rows_without_wall_time(slurp(d / "two/results.csv")));

  const cv::Mat summary = formsim::test::read_png(d / "one/summary.png");
  ASSERT_FALSE(summary.empty());
  EXPECT_EQ(summary.rows, 1500);  // four panels: contacts, time, missed runs, clearance
  EXPECT_GT(colour_stats(summary).first, 20u);
}

TEST(Sweep, MergedShardsEqualTheUnshardedRun) {
  TempDir d;
  const std::string base = std::string("sweep ") + scene("open-field") + kSweepArgs + " --jobs 2";
  ASSERT_EQ(run_formsim(base + " --out " + quote(d / "all")).code, 0);
  std::string dirs;
  for (int i = 1; i <= 4; ++i) {  // 6 runs over 4 shards: sizes 2, 2, 1, 1
    const std::string out = d / (std::string("s") + std::to_string(i));
    const Result r = run_formsim(base + " --shard " + std::to_string(i) + "/4 --out " + quote(out));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(parse_csv(slurp(out + "/results.csv")).rows.size(), i <= 2 ? 2u : 1u);
    dirs = quote(out) + " " + dirs;  // out of order on purpose
  }
  const Result m =
      run_formsim(std::string("sweep --merge ") + dirs + "--out " + quote(d / "merged"));
  ASSERT_EQ(m.code, 0) << m.err;
  const std::string all = slurp(d / "all/results.csv");
  const std::string merged = slurp(d / "merged/results.csv");
  EXPECT_EQ(parse_csv(all).header, parse_csv(merged).header);
  EXPECT_EQ(rows_without_wall_time(all), rows_without_wall_time(merged));

  // A missing shard is reported, not silently merged.
  const Result missing = run_formsim(std::string("sweep --merge ") + quote(d / "s1") + " " +
                                     quote(d / "s2") + " --out " + quote(d / "partial"));
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("missing"), std::string::npos) << missing.err;
}

// --shard auto in a Slurm job array of 3 tasks numbered from 0: the merged
// shards are the unsharded sweep; outside an array it is bad input.
TEST(Sweep, SlurmArrayShardsMergeToTheUnshardedRun) {
  TempDir d;
  const std::string base = std::string("sweep ") + scene("open-field") + kSweepArgs + " --jobs 2";
  ASSERT_EQ(run_formsim(base + " --out " + quote(d / "all")).code, 0);
  std::string dirs;
  for (int task = 0; task < 3; ++task) {
    const std::string out = d / (std::string("task") + std::to_string(task));
    const Result r = run_formsim(base + " --shard auto --out " + quote(out),
                                 "SLURM_ARRAY_TASK_ID=" + std::to_string(task) +
                                     " SLURM_ARRAY_TASK_MIN=0 SLURM_ARRAY_TASK_COUNT=3");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(parse_csv(slurp(out + "/results.csv")).rows.size(), 2u);
    dirs += quote(out) + " ";
  }
  const Result m = run_formsim("sweep --merge " + dirs + "--out " + quote(d / "merged"));
  ASSERT_EQ(m.code, 0) << m.err;
  EXPECT_EQ(rows_without_wall_time(slurp(d / "all/results.csv")),
            rows_without_wall_time(slurp(d / "merged/results.csv")));
  const Result outside =
      run_formsim(base + " --shard auto --out " + quote(d / "x"), "env -u SLURM_ARRAY_TASK_ID");
  EXPECT_EQ(outside.code, 2);
  EXPECT_NE(outside.err.find("SLURM_ARRAY_TASK_ID is not set"), std::string::npos) << outside.err;
  EXPECT_EQ(std::count(outside.err.begin(), outside.err.end(), '\n'), 1) << outside.err;
}

TEST(Sweep, BadInputExitsTwo) {
  TempDir d;
  const Result r = run_formsim(std::string("sweep ") + scene("open-field") +
                               " --set formation.epsilon=1:2:0 --out " + quote(d / "x"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("formation.epsilon"), std::string::npos) << r.err;
  const Result k = run_formsim(std::string("sweep ") + scene("open-field") +
                               " --set formation.no_such_key=1,2 -q --out " + quote(d / "y"));
  EXPECT_EQ(k.code, 2);
  EXPECT_NE(k.err.find("no_such_key"), std::string::npos) << k.err;
}

TEST(Sweep, ChooseEpsilonSaysWhatSafeMeansAndWhereTheGridBoundsIt) {
  TempDir d;
  const Result r = run_formsim(
      std::string("sweep ") + scene("open-field") +
      " --choose-epsilon --set formation.epsilon=1,3 --seeds 1..2 -q --out " + quote(d / "eps"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("safe means, in every run, zero contacts, the goal reached and a clearance "
                       "after formation.settle_time of at least epsilon/2\n"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("  epsilon 1: 2/2 reached, contacts at most 0, clearance at least "),
            std::string::npos)
      << r.out;
  // 1 is the grid's lowest value: the answer says the grid bounds it.
  EXPECT_NE(r.out.find("smallest safe epsilon over all 2 runs: 1 (the lowest value swept: a "
                       "smaller one may do too; sweep lower to find the edge)\n"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("safe epsilon with the least mean time to goal: "), std::string::npos)
      << r.out;
  const cv::Mat img = formsim::test::read_png(d / "eps/epsilon.png");
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.rows, 1400);  // three panels: contacts, time, clearance
  EXPECT_GT(colour_stats(img).first, 20u);
}

// Safety need not grow with epsilon: in `corridor` the region at epsilon 20
// no longer fits between the walls, and the formation never arrives (nor
// keeps epsilon/2 from them). The answer names the larger values that are
// not safe.
TEST(Sweep, ChooseEpsilonNamesLargerValuesThatAreNotSafe) {
  TempDir d;
  const Result r = run_formsim(
      std::string("sweep ") + scene("corridor") +
      " --choose-epsilon --set formation.epsilon=1,20 --seeds 1..1 -q --out " + quote(d / "eps"));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::regex wide(
      R"(  epsilon 20: 0/1 reached, contacts at most 0, clearance at least ([0-9.]+): )"
      R"(not safe \(1 missed the goal; clearance below epsilon/2\)\n)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, wide)) << r.out;
  EXPECT_NE(r.out.find("smallest safe epsilon over all 1 runs: 1 (the lowest value swept: a "
                       "smaller one may do too; sweep lower to find the edge); larger but not "
                       "safe: 20\n"),
            std::string::npos)
      << r.out;
}

TEST(Sweep, ChooseEpsilonCountsARunThatMissesTheGoalAsUnsafe) {
  TempDir d;
  // Three seconds reach no goal: no run is safe, whatever its contacts.
  const Result r =
      run_formsim(std::string("sweep ") + scene("open-field") +
                  " --choose-epsilon --set formation.epsilon=1,3 --set time.duration=3 "
                  "--seeds 1..2 -q --out " +
                  quote(d / "eps"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("  epsilon 3: 0/2 reached, contacts at most 0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(": not safe (2 missed the goal)\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("smallest safe epsilon over all 2 runs: none up to 3, the highest value "
                       "swept: sweep higher, or a longer duration if runs missed the goal\n"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("safe epsilon with the least mean time to goal: none\n"), std::string::npos)
      << r.out;
}

TEST(Plot, RunPlotHasTheFigureSizeAndIsNotBlank) {
  TempDir d;
  const Result r = run_formsim(std::string("run ") + scene("paper") +
                               " --set time.duration=8 -q --plot " + quote(d / "fig.png"));
  ASSERT_TRUE(r.code == 0 || r.code == 3) << r.err;
  const cv::Mat img = formsim::test::read_png(d / "fig.png");
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 1400);
  EXPECT_EQ(img.rows, 1800);
  const auto [colours, ink] = colour_stats(img);
  EXPECT_GT(colours, 200u);  // obstacles, paths, free regions, antialiased text
  EXPECT_GT(ink, 0.15);
  EXPECT_LT(ink, 0.95);
  // No temporary file left beside it.
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(d.path)) ++files;
  EXPECT_EQ(files, 1u);
}

TEST(Compare, TableVideoAndPlot) {
  TempDir d;
  const Result r = run_formsim(std::string("compare ") + scene("paper") +
                               " --planners free_region,leader_only --set time.duration=3 -q "
                               "--size 320x180 --video " +
                               quote(d / "cmp.mp4") + " --plot " + quote(d / "cmp.png"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("free_region"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("leader_only"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("contacts"), std::string::npos) << r.out;
  EXPECT_GT(fs::file_size(d / "cmp.mp4"), 1000u);
  const cv::Mat img = formsim::test::read_png(d / "cmp.png");
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 1400);
  EXPECT_EQ(img.rows, 1500);
  EXPECT_GT(colour_stats(img).first, 100u);

  const Result bad =
      run_formsim(std::string("compare ") + scene("paper") + " --planners free_region,nope -q");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("nope"), std::string::npos);
}
