// Determinism: the same scene run twice, in two processes, writes
// byte-identical traces (and metrics apart from wall_time_s). The sweep's
// --jobs 1 vs --jobs 2 equality is covered by results_test.cpp
// (Sweep.OneRowPerCombinationAndJobsDoNotChangeRows).
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

using formsim::test::quote;
using formsim::test::slurp;

}  // namespace

TEST(Determinism, PaperTraceIsByteIdenticalAcrossRuns) {
  const fs::path dir =
      fs::temp_directory_path() / ("formsim-determinism-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string scene = (fs::path(FORMSIM_SCENES_DIR) / "paper.yaml").string();
  std::string traces[2];
  nlohmann::json metrics[2];
  for (int i = 0; i < 2; ++i) {
    const std::string n = std::to_string(i);
    const fs::path trace = dir / std::string("t").append(n).append(".csv");
    const fs::path m = dir / std::string("m").append(n).append(".json");
    std::string cmd = quote(FORMSIM_BINARY);
    cmd.append(" run ")
        .append(quote(scene))
        .append(" --quiet --trace ")
        .append(quote(trace.string()));
    cmd.append(" --metrics ").append(quote(m.string())).append(" >/dev/null");
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status)) << cmd;
    ASSERT_EQ(WEXITSTATUS(status), 0) << cmd;
    traces[i] = slurp(trace);
    metrics[i] = nlohmann::json::parse(slurp(m));
    metrics[i].erase("wall_time_s");
  }
  fs::remove_all(dir);
  ASSERT_GT(traces[0].size(), 1000u);
  EXPECT_TRUE(traces[0] == traces[1])
      << "traces differ (" << traces[0].size() << " vs " << traces[1].size() << " bytes)";
  EXPECT_EQ(metrics[0], metrics[1]);
}
