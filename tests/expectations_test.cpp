// unmet_expectations: each key of an expect: block can fail, and says how.
#include "formsim/sim/expectations.hpp"

#include <gtest/gtest.h>

namespace formsim {
namespace {

Metrics clean_run() {
  Metrics m;
  m.contacts = 0;
  m.reached_goal = true;
  m.outcome = "reached";
  m.time_to_goal = 60.0;
  m.formation_error_rms = 0.02;
  m.min_clearance = 2.5;
  return m;
}

Expect every_key() {
  Expect e;
  e.contacts = 0;
  e.reached_goal = true;
  e.outcome = "reached";
  e.max_time_to_goal = 70;
  e.max_formation_error_rms = 0.05;
  e.min_clearance = 1.5;
  return e;
}

TEST(Expectations, AMetRunHasNoneUnmet) {
  EXPECT_TRUE(unmet_expectations(every_key(), clean_run()).empty());
  EXPECT_TRUE(unmet_expectations(Expect{}, Metrics{}).empty());  // nothing expected
}

TEST(Expectations, EachKeyFailsWithWhatItFound) {
  const Expect e = every_key();
  auto only = [&](Metrics m) {
    const std::vector<std::string> unmet = unmet_expectations(e, m);
    return unmet.size() == 1 ? unmet[0] : "(" + std::to_string(unmet.size()) + " lines)";
  };
  Metrics m = clean_run();
  m.contacts = 2;
  EXPECT_EQ(only(m), "contacts 2, expected 0");
  m = clean_run();
  m.formation_error_rms = 0.08;
  EXPECT_EQ(only(m), "formation_error_rms 0.08, expected at most 0.05");
  m = clean_run();
  m.time_to_goal = 75.5;
  EXPECT_EQ(only(m), "time_to_goal 75.5 s, expected at most 70 s");
  m = clean_run();
  m.min_clearance = 0.4;
  EXPECT_EQ(only(m), "min_clearance 0.4, expected at least 1.5");
  m = clean_run();
  m.reached_goal = false;
  m.outcome = "timed_out";
  m.time_to_goal.reset();
  const std::vector<std::string> missed = unmet_expectations(e, m);
  ASSERT_EQ(missed.size(), 3u);
  EXPECT_EQ(missed[0], "reached_goal false, expected true (outcome timed_out)");
  EXPECT_EQ(missed[1], "outcome timed_out, expected reached");
  EXPECT_EQ(missed[2], "the goal was not reached, expected within 70 s");
}

}  // namespace
}  // namespace formsim
