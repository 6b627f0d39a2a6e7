// The sweep's spec (values, ranges, seeds, shards, combinations) and its CSV
// fields: formsim_sweep alone, no OpenCV. The sweeps run through the program
// are in results_test.cpp.
#include "formsim/sweep.hpp"

#include <gtest/gtest.h>

#include <map>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

using namespace formsim::sweep;

TEST(SweepValues, SingleListAndRange) {
  EXPECT_EQ(expand_values("3"), (std::vector<std::string>{"3"}));
  EXPECT_EQ(expand_values("a,b,c"), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(expand_values("0:0.3:0.1"), (std::vector<std::string>{"0", "0.1", "0.2", "0.3"}));
  EXPECT_EQ(expand_values("1:8:0.5").size(), 15u);
  EXPECT_EQ(expand_values("1:8:0.5").back(), "8");
  EXPECT_EQ(expand_values("1:2:0.3"), (std::vector<std::string>{"1", "1.3", "1.6", "1.9"}));
  EXPECT_EQ(expand_values("5:1:-2"), (std::vector<std::string>{"5", "3", "1"}));
  EXPECT_EQ(expand_values("1,4:6:1"), (std::vector<std::string>{"1", "4", "5", "6"}));
  for (const char* bad : {"", "1:2", "1:2:0", "1:2:-1", "a:b:c", "1,,2", "1:2:3:4"})
    EXPECT_THROW(expand_values(bad), SweepError) << bad;
  EXPECT_THROW(parse_sweep_set("noequals"), SweepError);
  EXPECT_EQ(parse_seed_range("1..20"), (std::pair<std::uint64_t, std::uint64_t>{1, 20}));
  EXPECT_EQ(parse_seed_range("7"), (std::pair<std::uint64_t, std::uint64_t>{7, 7}));
  EXPECT_THROW(parse_seed_range("5..1"), SweepError);
  EXPECT_THROW(parse_shard("0/3"), SweepError);
  EXPECT_THROW(parse_shard("4/3"), SweepError);
  EXPECT_EQ(shard_indices(7, parse_shard("2/3")), (std::vector<std::size_t>{1, 4}));
}

// A Slurm job array's task: its slice from the array's environment.
TEST(SweepShards, SlurmArrayTaskIsItsSlice) {
  auto with = [](std::map<std::string, std::string> vars) {
    return [vars](const char* name) -> const char* {
      const auto it = vars.find(name);
      return it == vars.end() ? nullptr : it->second.c_str();
    };
  };
  auto slice = [&](std::map<std::string, std::string> vars) {
    const Shard s = shard_from_slurm(with(vars));
    return std::pair<std::size_t, std::size_t>{s.index, s.count};
  };
  using P = std::pair<std::size_t, std::size_t>;
  EXPECT_EQ(slice({{"SLURM_ARRAY_TASK_ID", "0"},
                   {"SLURM_ARRAY_TASK_MIN", "0"},
                   {"SLURM_ARRAY_TASK_COUNT", "4"}}),
            P(1, 4));
  EXPECT_EQ(slice({{"SLURM_ARRAY_TASK_ID", "7"},
                   {"SLURM_ARRAY_TASK_MIN", "5"},
                   {"SLURM_ARRAY_TASK_COUNT", "3"}}),
            P(3, 3));
  EXPECT_EQ(slice({{"SLURM_ARRAY_TASK_ID", "9"},
                   {"SLURM_ARRAY_TASK_MIN", "1"},
                   {"SLURM_ARRAY_TASK_COUNT", "3"},
                   {"SLURM_ARRAY_TASK_STEP", "4"}}),
            P(3, 3));
  try {
    shard_from_slurm(with({{"SLURM_ARRAY_TASK_MIN", "0"}, {"SLURM_ARRAY_TASK_COUNT", "2"}}));
    ADD_FAILURE() << "no task id, no slice";
  } catch (const SweepError& e) {
    EXPECT_NE(std::string(e.what()).find("SLURM_ARRAY_TASK_ID is not set"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(slice({{"SLURM_ARRAY_TASK_ID", "4"},
                      {"SLURM_ARRAY_TASK_MIN", "0"},
                      {"SLURM_ARRAY_TASK_COUNT", "4"}}),
               SweepError);
  EXPECT_THROW(slice({{"SLURM_ARRAY_TASK_ID", "x"},
                      {"SLURM_ARRAY_TASK_MIN", "0"},
                      {"SLURM_ARRAY_TASK_COUNT", "4"}}),
               SweepError);
}

TEST(SweepValues, CombinationOrderFirstSlowestSeedFastest) {
  SweepSpec spec;
  spec.params = {{"a", {"1", "2"}}, {"b", {"x", "y", "z"}}};
  spec.seeds = {{10, 11}};
  ASSERT_EQ(spec.combinations(), 12u);
  const Combination c = combination(spec, 7);  // a=2 (7/6), b=x ((7/2)%3 = 0), seed 11
  EXPECT_EQ(c.values, (std::vector<std::string>{"2", "x"}));
  EXPECT_EQ(*c.seed, 11u);
  EXPECT_EQ(c.overrides(spec), (std::vector<std::string>{"a=2", "b=x", "time.seed=11"}));
}

TEST(CsvFields, QuotedWhenNeeded) {
  EXPECT_EQ(csv_field("plain"), "plain");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  const CsvTable t = parse_csv("x,y\n\"a,b\",\"c\"\"d\"\n");
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.rows[0][0], "a,b");
  EXPECT_EQ(t.rows[0][1], "c\"d");
}

// A run that failed has as many fields as the header, its figures empty; a
// finished one carries its outcome and longest stall.
TEST(CsvRows, EveryRowAsWideAsTheHeader) {
  SweepSpec spec;
  spec.scene_path = "s.yaml";
  spec.params.push_back({"formation.epsilon", {"1"}});
  const CsvTable header = parse_csv(results_csv_header(spec));
  RunResult failed;
  failed.combo = combination(spec, 0);
  failed.error = "bad";
  RunResult done = failed;
  done.error.clear();
  done.metrics.outcome = "timed_out";
  done.metrics.longest_stall = 12.5;
  done.metrics.min_clearance_after_settle = 4.25;
  const CsvTable t = parse_csv(results_csv(spec, {failed, done}));
  ASSERT_EQ(t.rows.size(), 2u);
  for (const auto& row : t.rows) EXPECT_EQ(row.size(), header.header.size());
  EXPECT_EQ(t.rows[1][t.column("outcome")], "timed_out");
  EXPECT_EQ(t.rows[1][t.column("longest_stall")], "12.5");
  EXPECT_EQ(t.rows[1][t.column("min_clearance_after_settle")], "4.25");
  EXPECT_EQ(t.rows[0][t.column("outcome")], "");
}

namespace {

// A finished run at epsilon `eps` with the given figures.
RunResult epsilon_run(const SweepSpec& spec, std::size_t index, int contacts, bool reached,
                      double clearance, double time_to_goal = 50) {
  RunResult r;
  r.combo = combination(spec, index);
  r.metrics.contacts = contacts;
  r.metrics.reached_goal = reached;
  if (reached) r.metrics.time_to_goal = time_to_goal;
  r.metrics.min_clearance = 0.1;  // at the start: not what counts
  r.metrics.min_clearance_after_settle = clearance;
  return r;
}

}  // namespace

// Safe is zero contacts, the goal reached and clearance >= epsilon/2 in every
// run: contacts alone would call epsilon 1 and 2 safe here.
TEST(ChooseEpsilon, SafeNeedsTheGoalAndHalfEpsilonOfClearanceToo) {
  SweepSpec spec;
  spec.scene_path = "s.yaml";
  spec.params.push_back({"formation.epsilon", {"1", "2", "4", "6"}});
  const std::vector<RunResult> runs = {
      epsilon_run(spec, 0, 0, true, 0.4),       // 1: clearance 0.4 < 0.5
      epsilon_run(spec, 1, 0, false, 3.0),      // 2: missed the goal
      epsilon_run(spec, 2, 0, true, 2.5, 70),   // 4: safe
      epsilon_run(spec, 3, 0, true, 3.5, 60)};  // 6: safe and faster
  const EpsilonChoice c = choose_epsilon(spec, runs);
  ASSERT_EQ(c.rows.size(), 4u);
  EXPECT_FALSE(c.rows[0].safe);
  EXPECT_EQ(c.rows[0].unsafe_because, "clearance below epsilon/2");
  EXPECT_FALSE(c.rows[1].safe);
  EXPECT_EQ(c.rows[1].unsafe_because, "1 missed the goal");
  EXPECT_TRUE(c.rows[2].safe);
  ASSERT_TRUE(c.safest);
  EXPECT_EQ(c.rows[*c.safest].value, "4");
  ASSERT_TRUE(c.fastest);
  EXPECT_EQ(c.rows[*c.fastest].value, "6");
  EXPECT_DOUBLE_EQ(c.rows[2].clearance_min, 2.5);
}

// Without a clearance after settle_time (a run shorter than it), the whole
// run's counts; contacts and a failed run make an epsilon unsafe.
TEST(ChooseEpsilon, ContactsFailuresAndShortRuns) {
  SweepSpec spec;
  spec.scene_path = "s.yaml";
  spec.params.push_back({"formation.epsilon", {"2", "3"}});
  spec.seeds = std::pair<std::uint64_t, std::uint64_t>{1, 2};
  std::vector<RunResult> runs = {epsilon_run(spec, 0, 2, true, 5), epsilon_run(spec, 1, 0, true, 5),
                                 epsilon_run(spec, 2, 0, true, 5),
                                 epsilon_run(spec, 3, 0, true, 5)};
  runs[3].error = "numerical";
  runs[2].metrics.min_clearance_after_settle.reset();
  runs[2].metrics.min_clearance = 0.2;
  const EpsilonChoice c = choose_epsilon(spec, runs);
  ASSERT_EQ(c.rows.size(), 2u);
  EXPECT_EQ(c.rows[0].unsafe_because, "contacts");
  EXPECT_EQ(c.rows[1].unsafe_because, "1 failed; clearance below epsilon/2");
  EXPECT_FALSE(c.safest);
  EXPECT_FALSE(c.fastest);
}
