// Tests of the simulation loop on small scenes built in code: goal reaching,
// formation keeping, determinism of the trace, metrics and the time limit.
#include "formsim/sim/simulation.hpp"
#include "formsim/sim/goal_progress.hpp"
#include "formsim/sim/trace_recorder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <string>

namespace formsim {
namespace {

constexpr double kPi = std::numbers::pi;

// The paper's start poses in an open field, the goal up and to the right:
// the leader has to turn by about 60 deg (atan2(170, 97.7) = 60.1 deg).
Scene open_field() {
  Scene s;
  s.name = "open-field";
  s.time = {0.01, 120, 1};
  s.bounds = Bounds{0, 0, 300, 300};
  s.formations[0].formation.spacing = 20;
  s.formations[0].formation.offset = 1.0;
  s.formations[0].agents = {{"A1", Role::Leader, {}, 22.3, 110, 0, std::nullopt},
                            {"A2", Role::Sbc, {"A1"}, 5, 120, 0, std::nullopt},
                            {"A3", Role::Ssc, {"A1", "A2"}, 5, 100, 0, std::nullopt}};
  s.formations[0].leader.speed = 5;
  s.formations[0].leader.goal = Vec2(120, 280);
  s.formations[0].leader.goal_tolerance = 2;
  s.formations[0].leader.planner = "straight";
  return s;
}

TEST(Simulation, OpenFieldReachesTheGoalInFormation) {
  const Scene scene = open_field();
  const Vec2 start(22.3, 110);
  const double turn = std::atan2(280 - 110, 120 - 22.3);
  ASSERT_GT(turn, 60 * kPi / 180);

  Simulation sim(scene);
  EXPECT_EQ(sim.planner_name(), "straight");
  EXPECT_EQ(sim.frame().step, 0u);
  EXPECT_FALSE(sim.finished());
  sim.run();
  const Metrics m = sim.metrics();
  const Frame& f = sim.frame();

  EXPECT_TRUE(sim.finished());
  EXPECT_TRUE(f.finished);
  EXPECT_TRUE(f.reached_goal);
  EXPECT_TRUE(m.reached_goal);
  ASSERT_TRUE(m.time_to_goal.has_value());
  // The run stops on arrival: the last step is the arrival step.
  EXPECT_DOUBLE_EQ(*m.time_to_goal, m.sim_time);
  EXPECT_LT(m.sim_time, scene.time.duration);
  EXPECT_EQ(m.steps, static_cast<std::uint64_t>(std::lround(m.sim_time / scene.time.dt)));
  EXPECT_LE((f.agents[0].p - scene.formations[0].leader.goal).norm(),
            scene.formations[0].leader.goal_tolerance);
  // It turned: the leader's final heading is about the goal direction.
  EXPECT_GT(f.agents[0].theta, 55 * kPi / 180);

  EXPECT_EQ(m.contacts, 0);
  EXPECT_EQ(m.contacts_agent_agent, 0);
  EXPECT_EQ(m.contacts_agent_obstacle, 0);
  EXPECT_EQ(f.contacts_total, 0);
  EXPECT_LT(m.formation_error_rms, 0.02);
  EXPECT_GT(m.formation_error_rms, 0.0);  // it was measured
  EXPECT_GE(m.formation_error_max, m.formation_error_rms);
  EXPECT_LT(m.formation_error_max, 0.05);
  EXPECT_NEAR(f.formation_error, 0.0, 0.02);  // straight again at the end

  // Leader path: at least the straight line (minus the goal tolerance), at
  // most 1.5 times it. With a minimum turn radius of 30 it is a little longer.
  const double straight = (scene.formations[0].leader.goal - start).norm();
  EXPECT_GE(m.path_length, straight - scene.formations[0].leader.goal_tolerance - 1e-6);
  EXPECT_LE(m.path_length, 1.5 * straight);
  EXPECT_GT(m.path_length,
            straight - scene.formations[0].leader.goal_tolerance + 0.5);  // the arc costs
  // Distance driven at constant speed 5, after the ramp from rest at
  // formation.max_accel, which costs v^2 / (2 a).
  const double v = scene.formations[0].leader.speed, a = kPlannerAccel;
  EXPECT_NEAR(m.path_length, v * m.sim_time - v * v / (2 * a), 0.01 * m.path_length);

  // Clearance: only walls here. The nearest any agent comes to one is at the
  // start: A2 and A3 at x = 5, 5 - r = 3.2 from the left wall's surface.
  EXPECT_NEAR(m.min_clearance, 5.0 - scene.formations[0].formation.agent_radius, 1e-3);
  EXPECT_EQ(m.scene, "open-field");
  EXPECT_EQ(m.planner, "straight");
  EXPECT_EQ(m.seed, 1u);
}

// After settle_time the start beside the left wall does not count: the
// clearance then is the least distance to the four walls' surfaces, taken
// here from the frames by hand.
TEST(Simulation, ClearanceAfterSettleTimeLeavesTheStartOut) {
  Scene scene = open_field();
  scene.formations[0].formation.settle_time = 5;
  const double r = scene.formations[0].formation.agent_radius;
  Simulation sim(scene);
  double least = std::numeric_limits<double>::infinity();
  while (!sim.finished()) {
    sim.step();
    if (sim.frame().time <= 5) continue;
    for (const AgentFrame& a : sim.frame().agents)
      least = std::min({least, a.p.x() - r, 300 - a.p.x() - r, a.p.y() - r, 300 - a.p.y() - r});
  }
  const Metrics m = sim.metrics();
  EXPECT_NEAR(m.min_clearance, 5.0 - r, 1e-3);  // the whole run's: at the start
  ASSERT_TRUE(m.min_clearance_after_settle);
  EXPECT_NEAR(*m.min_clearance_after_settle, least, 1e-3);
  EXPECT_GT(*m.min_clearance_after_settle, m.min_clearance + 5);

  // A run that ends before settle_time has none.
  scene.time.duration = 4;
  Simulation short_run(scene);
  short_run.run();
  EXPECT_FALSE(short_run.metrics().min_clearance_after_settle);
}

// The way to the goal: 0 at the start, growing as the leader drives, 1 on
// arrival, long before the time limit's fraction gets there.
TEST(Simulation, GoalProgressRunsFromZeroToOneOnArrival) {
  const Scene scene = open_field();
  Simulation sim(scene);
  EXPECT_NEAR(goal_progress(scene, sim.frame()), 0.0, 1e-9);
  for (int i = 0; i < 2000; ++i) sim.step();
  const double at20 = goal_progress(scene, sim.frame());
  EXPECT_GT(at20, 0.3);
  EXPECT_LT(at20, 0.8);
  sim.run();
  ASSERT_TRUE(sim.metrics().reached_goal);
  EXPECT_DOUBLE_EQ(goal_progress(scene, sim.frame()), 1.0);
  EXPECT_LT(sim.frame().time, 0.5 * scene.time.duration);
}

TEST(Simulation, FollowersKeepTheirSlotsAtTheEnd) {
  Simulation sim(open_field());
  sim.run();
  const Frame& f = sim.frame();
  // Pairwise centre distances are d again (the leader drives straight at the end).
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j)
      EXPECT_NEAR((f.agents[i].p - f.agents[j].p).norm(), 20.0, 0.2) << i << "," << j;
  for (const AgentFrame& a : f.agents) {
    EXPECT_NEAR(a.v, 5.0, 0.05);
    EXPECT_NEAR(a.theta, f.agents[0].theta, 0.02);
  }
}

class Counter : public StepObserver {
 public:
  int before = 0, after = 0, contacts = 0;
  std::uint64_t last_step = 0;
  void before_step(const Simulation&) override { ++before; }
  void after_step(const Simulation&, const Frame& f) override {
    ++after;
    EXPECT_EQ(f.step, last_step + 1);
    last_step = f.step;
  }
  void on_contact(const Simulation&, const ContactEvent&) override { ++contacts; }
};

TEST(Simulation, TraceIsDeterministic) {
  auto trace = [](const Scene& scene, int* rows) {
    Simulation sim(scene);
    TraceRecorder rec(sim);
    Counter count;
    sim.add_observer(&rec);
    sim.add_observer(&count);
    sim.run();
    EXPECT_EQ(count.before, static_cast<int>(sim.frame().step));
    EXPECT_EQ(count.after, static_cast<int>(sim.frame().step));
    if (rows) *rows = static_cast<int>(sim.frame().step + 1) * 3;
    return rec.csv();
  };
  int rows = 0;
  const std::string a = trace(open_field(), &rows);
  const std::string b = trace(open_field(), nullptr);
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == b) << "traces differ (sizes " << a.size() << ", " << b.size() << ")";
  EXPECT_EQ(a.rfind("t,id,x,y,theta,v,omega\n", 0), 0u);
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), rows + 1);
  // The start state is recorded (Box2D keeps poses in float: 22.3f).
  EXPECT_NE(a.find("\n0,A1," + format_double(static_cast<float>(22.3)) + ",110,0,0,0\n"),
            std::string::npos);

  // The comparison can fail: a perturbation of 1e-4 changes the trace.
  Scene moved = open_field();
  moved.formations[0].agents[2].y += 1e-4;
  EXPECT_FALSE(a == trace(moved, nullptr));
}

TEST(Simulation, FormatDoubleRoundTrips) {
  for (double v : {0.0, 0.1, 22.3, -1.0 / 3.0, 1e-300, 123456789.125, std::nextafter(1.0, 2.0)}) {
    const std::string s = format_double(v);
    EXPECT_EQ(std::stod(s), v) << s;
  }
  EXPECT_EQ(format_double(0.1), "0.1");
  EXPECT_EQ(format_double(22.3), "22.3");
}

TEST(Simulation, TimeLimitBeforeTheGoal) {
  Scene s = open_field();
  s.time.duration = 10;  // 50 units of ~196: far from the goal
  Simulation sim(s);
  sim.run();
  const Metrics m = sim.metrics();
  EXPECT_TRUE(sim.finished());
  EXPECT_TRUE(sim.frame().finished);
  EXPECT_FALSE(m.reached_goal);
  EXPECT_FALSE(sim.frame().reached_goal);
  EXPECT_FALSE(m.time_to_goal.has_value());
  EXPECT_EQ(m.steps, 1000u);
  EXPECT_NEAR(m.sim_time, 10.0, 1e-9);
  EXPECT_NEAR(m.path_length, 50.0 - 5.0 * 5.0 / (2 * kPlannerAccel), 0.05);
  // Further steps do nothing once finished.
  sim.step();
  EXPECT_EQ(sim.metrics().steps, 1000u);
  EXPECT_NEAR(sim.metrics().sim_time, 10.0, 1e-9);

  // A duration that is not a multiple of dt stops at the first step past it.
  Scene odd = open_field();
  odd.time.duration = 0.055;
  Simulation sim2(odd);
  sim2.run();
  EXPECT_EQ(sim2.metrics().steps, 6u);
  EXPECT_FALSE(sim2.metrics().reached_goal);
}

// The turn-rate smoothness metrics, against the leader's commands read
// from the frames step by step.
struct TurnRateFigures {
  double tv = 0;
  int sign_changes = 0;
};
TurnRateFigures turn_rate_figures(Simulation& sim) {
  TurnRateFigures f;
  double last = 0;
  int side = 0;
  const double band = 0.5 * kPi / 180;
  while (!sim.finished()) {
    sim.step();
    const double w = sim.frame().agents[0].w;
    f.tv += std::abs(w - last);
    last = w;
    const int s = w > band ? 1 : w < -band ? -1 : 0;
    if (s != 0 && side != 0 && s != side) ++f.sign_changes;
    if (s != 0) side = s;
  }
  return f;
}

TEST(Simulation, TurnRateMetricsOfOneTurn) {
  // One turn toward the goal and none back: the rate rises once and falls
  // once, to zero, so its variation is twice its peak, with no sign change.
  Simulation sim(open_field(), {});
  double peak = 0;
  double last = 0, tv = 0;
  while (!sim.finished()) {
    sim.step();
    const double w = sim.frame().agents[0].w;
    peak = std::max(peak, std::abs(w));
    tv += std::abs(w - last);
    last = w;
  }
  const Metrics m = sim.metrics();
  ASSERT_GT(peak, 0.1);
  EXPECT_NEAR(m.omega_tv_per_s * m.sim_time, tv, 1e-9);
  EXPECT_NEAR(tv, 2 * peak, 0.05 * peak);
  EXPECT_EQ(m.omega_sign_changes_per_s, 0.0);
}

// Posts on alternate sides of the open field's way, for the free-region planner.
Scene weave() {
  Scene s = open_field();
  s.formations[0].leader.planner = "free_region";
  s.formations[0].leader.goal = Vec2(280, 110);
  for (int k = 0; k < 4; ++k) {
    Obstacle o;
    o.center = Vec2(80 + 50 * k, k % 2 ? 95 : 125);
    o.radius = 4;
    s.obstacles.push_back(o);
  }
  return s;
}

TEST(Simulation, TurnRateMetricsOfAWeave) {
  // Posts on alternate sides of the way make the free-region planner weave:
  // each change of side beyond the band counts once.
  Scene s = weave();
  Simulation sim(s, {});
  const TurnRateFigures f = turn_rate_figures(sim);
  const Metrics m = sim.metrics();
  EXPECT_EQ(m.contacts, 0);
  EXPECT_GT(f.sign_changes, 1);
  EXPECT_NEAR(m.omega_sign_changes_per_s * m.sim_time, f.sign_changes, 1e-9);
  EXPECT_NEAR(m.omega_tv_per_s * m.sim_time, f.tv, 1e-9);
  // And in the JSON, beside the other figures.
  const std::string json = to_json(m);
  EXPECT_NE(json.find("\"omega_tv_per_s\""), std::string::npos);
  EXPECT_NE(json.find("\"omega_sign_changes_per_s\""), std::string::npos);
}

TEST(Simulation, TheLeadersCommandChangesWithinItsAccelerations) {
  // With formation.max_accel and max_turn_accel_deg the leader's command
  // moves from step to step by at most accel * dt, from rest; the weave
  // stays clean and arrives, and its turn rate varies less than unlimited.
  Scene s = weave();
  s.formations[0].formation.max_accel = 0;  // 0: unlimited
  s.formations[0].formation.max_turn_accel_deg = 0;
  Simulation free_run(s, {});
  free_run.run();
  s.formations[0].formation.max_accel = 4;
  s.formations[0].formation.max_turn_accel_deg = 30;
  Simulation sim(s, {});
  const double dv = 4 * s.time.dt, dw = 30 * kPi / 180 * s.time.dt;
  double v = 0, w = 0, worst_v = 0, worst_w = 0;
  while (!sim.finished()) {
    sim.step();
    const AgentFrame& a = sim.frame().agents[0];
    if (sim.finished()) break;  // an arrived leader stops at once
    worst_v = std::max(worst_v, std::abs(a.v - v));
    worst_w = std::max(worst_w, std::abs(a.w - w));
    v = a.v;
    w = a.w;
  }
  EXPECT_LE(worst_v, dv * (1 + 1e-12));
  EXPECT_LE(worst_w, dw * (1 + 1e-12));
  EXPECT_GT(worst_w, 0.5 * dw);  // the limit was reached, not idle
  const Metrics m = sim.metrics();
  EXPECT_EQ(m.contacts, 0);
  EXPECT_TRUE(m.reached_goal);
  EXPECT_LT(m.omega_tv_per_s, free_run.metrics().omega_tv_per_s);
}

// Without the keys a planner's command ramps (5 units/s^2 from rest); 0
// turns the limits off, and the command is taken at once, as the paper's
// leader's is.
TEST(Simulation, ZeroAccelerationsTakeTheCommandAtOnce) {
  Scene ramped = open_field();
  ASSERT_FALSE(ramped.formations[0].formation.max_accel.has_value());
  Simulation r(ramped);
  r.step();
  EXPECT_NEAR(r.frame().agents[0].v, kPlannerAccel * ramped.time.dt, 1e-12);
  Scene at_once = open_field();
  at_once.formations[0].formation.max_accel = 0;
  at_once.formations[0].formation.max_turn_accel_deg = 0;
  Simulation a(at_once);
  a.step();
  EXPECT_EQ(a.frame().agents[0].v, at_once.formations[0].leader.speed);
}

TEST(Simulation, PlannerOptionOverridesTheScenes) {
  Scene s = open_field();
  s.formations[0].leader.planner = "leader_only";
  EXPECT_EQ(Simulation(s).planner_name(), "leader_only");
  // --planner overrides the scene's.
  Simulation ok(s, SimOptions{"straight"});
  EXPECT_EQ(ok.planner_name(), "straight");
  // A planner nobody registered is refused with the names of those registered.
  try {
    Simulation bad(s, SimOptions{"teleport"});
    ADD_FAILURE() << "made a simulation with planner 'teleport'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("registered: free_region, leader_only, straight"),
              std::string::npos)
        << e.what();
  }
}

TEST(Simulation, NonFiniteStateThrowsNumericalError) {
  // A safety net, not a scene the validator would accept: a NaN goal makes
  // the leader's command NaN (saturation lets NaN through), which must be
  // caught before it reaches Box2D.
  Scene s = open_field();
  s.formations[0].leader.goal = Vec2(std::numeric_limits<double>::quiet_NaN(), 280);
  Simulation sim(s);
  try {
    sim.step();
    FAIL() << "no NumericalError";
  } catch (const NumericalError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("A1"), std::string::npos) << what;
    EXPECT_NE(what.find("step 1"), std::string::npos) << what;
  }
  // Nothing was published.
  EXPECT_EQ(sim.frame().step, 0u);
}

}  // namespace
}  // namespace formsim
