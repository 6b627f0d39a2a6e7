// Unit tests of the control layer: the unicycle model, the angle helper, the
// formation's desired values and the SBC / SSC laws of docs/design.md §3.
#include "formsim/control/formation.hpp"
#include "formsim/control/formation_control.hpp"
#include "formsim/control/unicycle.hpp"
#include "formsim/scene/scene.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

namespace formsim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
const double kSqrt3 = std::sqrt(3.0);

// ---------------------------------------------------------------- unicycle

TEST(Unicycle, FullCircleReturnsToStart) {
  const Pose start{Vec2(1.5, -2.0), 0.3};
  const Command u{2.0, 0.5};  // radius v / w = 4
  const Pose end = integrate_unicycle(start, u, 2 * kPi / u.w);
  EXPECT_NEAR(end.p.x(), start.p.x(), 1e-12);
  EXPECT_NEAR(end.p.y(), start.p.y(), 1e-12);
  EXPECT_NEAR(wrap_angle(end.theta - start.theta), 0.0, 1e-12);
}

TEST(Unicycle, ArcMatchesClosedForm) {
  // The centre of the circle sits at p + r e(theta + pi/2); after time t the
  // robot is at centre + r e(theta + w t - pi/2).
  const Pose start{Vec2(0.25, 0.75), -1.1};
  for (const Command u : {Command{2.0, 0.5}, Command{1.0, -0.8}, Command{-1.5, 0.3}}) {
    const double r = u.v / u.w;
    const Vec2 centre = start.p + r * heading(start.theta + kPi / 2);
    for (double t : {0.1, 1.0, 2.5, 7.0}) {
      const Pose end = integrate_unicycle(start, u, t);
      const Vec2 expect = centre + r * heading(start.theta + u.w * t - kPi / 2);
      EXPECT_NEAR(end.p.x(), expect.x(), 1e-12) << "v=" << u.v << " w=" << u.w << " t=" << t;
      EXPECT_NEAR(end.p.y(), expect.y(), 1e-12) << "v=" << u.v << " w=" << u.w << " t=" << t;
      EXPECT_NEAR(end.theta, start.theta + u.w * t, 1e-12);
      // It stays on the circle.
      EXPECT_NEAR((end.p - centre).norm(), std::abs(r), 1e-12);
    }
  }
  // A half circle moves the robot 2r to its left.
  const Pose half = integrate_unicycle({Vec2(0, 0), 0}, {3.0, 1.5}, kPi / 1.5);
  EXPECT_NEAR(half.p.x(), 0.0, 1e-12);
  EXPECT_NEAR(half.p.y(), 4.0, 1e-12);
}

TEST(Unicycle, SincIsSinOverHOnBothSidesOfItsSeries) {
  EXPECT_EQ(sinc(0.0), 1.0);
  for (double h : {1e-9, -1e-4, 0.005, -0.0199, 0.02, 0.05, -0.7, 2.0})
    EXPECT_NEAR(sinc(h), std::sin(h) / h, 2e-14) << h;
}

TEST(Unicycle, HeadingAgreesWithLibmsCosAndSin) {
  // Every quadrant, the reduction's seams at multiples of pi / 2, and the
  // turns a long run's headings reach; beyond 1e6 rad libm answers.
  std::vector<double> xs = {0.0, -0.0, 1e-300, 1e6, -2e6, 1e12};
  for (int k = -40; k <= 40; ++k)
    for (double d : {-1e-9, 0.0, 1e-9, 0.3, 0.7853981633974483}) xs.push_back(k * 0.5 * kPi + d);
  for (int i = 0; i < 20000; ++i) xs.push_back(-100.0 + 0.01 * i + 1e-4 * std::sin(i));
  // Within an ulp, but near a zero of the function within 2^-53 absolute:
  // the reduction by pi / 2 in two parts leaves an error of about 1e-26 k.
  auto agrees = [](double got, double want) {
    const double err = std::abs(got - want);
    return std::abs(want) >= 1e-6 ? err <= std::abs(want) * 0x1p-52 : err <= 0x1p-53;
  };
  for (double x : xs) {
    const Vec2 h = heading(x);
    EXPECT_TRUE(agrees(h.x(), std::cos(x))) << x << ": " << h.x() << " vs " << std::cos(x);
    EXPECT_TRUE(agrees(h.y(), std::sin(x))) << x << ": " << h.y() << " vs " << std::sin(x);
  }
  EXPECT_EQ(heading(0.0), Vec2(1.0, 0.0));
}

TEST(Unicycle, StraightLine) {
  const Pose start{Vec2(-3, 4), 2.0};
  const Pose end = integrate_unicycle(start, {1.5, 0.0}, 4.0);
  EXPECT_NEAR(end.p.x(), -3 + 6 * std::cos(2.0), 1e-12);
  EXPECT_NEAR(end.p.y(), 4 + 6 * std::sin(2.0), 1e-12);
  EXPECT_DOUBLE_EQ(end.theta, 2.0);
  // Backwards too.
  const Pose back = integrate_unicycle(start, {-1.5, 0.0}, 4.0);
  EXPECT_NEAR(back.p.x(), -3 - 6 * std::cos(2.0), 1e-12);
  EXPECT_NEAR(back.p.y(), 4 - 6 * std::sin(2.0), 1e-12);
  // Turning on the spot.
  const Pose spin = integrate_unicycle(start, {0.0, 1.0}, 0.5);
  EXPECT_NEAR((spin.p - start.p).norm(), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(spin.theta, 2.5);
}

TEST(Unicycle, ManySmallStepsEqualOneBigStep) {
  const Pose start{Vec2(2, 1), 0.7};
  for (const Command u : {Command{1.0, 0.1}, Command{2.0, -1.3}, Command{1.0, 0.0}}) {
    Pose p = start;
    const int n = 1000;
    const double T = 5.0;
    for (int i = 0; i < n; ++i) p = integrate_unicycle(p, u, T / n);
    const Pose once = integrate_unicycle(start, u, T);
    EXPECT_NEAR(p.p.x(), once.p.x(), 1e-10) << "w=" << u.w;
    EXPECT_NEAR(p.p.y(), once.p.y(), 1e-10) << "w=" << u.w;
    EXPECT_NEAR(p.theta, once.theta, 1e-10) << "w=" << u.w;
  }
}

TEST(Unicycle, NearlyStraightIsContinuous) {
  // A tiny turn rate must give (nearly) the straight-line result, not the
  // cancellation noise of r * (sin(a + eps) - sin(a)) with r = v / w huge.
  // Reference: the exact arc in the stable form 2 sin(w t / 2) / w e(theta + w t / 2).
  const Pose start{Vec2(0, 0), 0.4};
  for (double w : {1e-6, 1e-9, 1e-11}) {
    const double v = 5.0, t = 1.0;
    const Pose end = integrate_unicycle(start, {v, w}, t);
    const double chord = v * 2 * std::sin(w * t / 2) / w;
    const Vec2 expect = chord * heading(start.theta + w * t / 2);
    EXPECT_NEAR(end.p.x(), expect.x(), 1e-9) << "w=" << w;
    EXPECT_NEAR(end.p.y(), expect.y(), 1e-9) << "w=" << w;
  }
}

// ---------------------------------------------------------------- wrap_angle

TEST(WrapAngle, EdgeCases) {
  EXPECT_EQ(wrap_angle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(wrap_angle(kPi), kPi);   // (-pi, pi]: pi stays
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), kPi);  // -pi maps to pi
  EXPECT_NEAR(wrap_angle(2 * kPi), 0.0, 1e-15);
  EXPECT_NEAR(wrap_angle(-2 * kPi), 0.0, 1e-15);
  EXPECT_NEAR(std::abs(wrap_angle(3 * kPi)), kPi, 1e-12);
  EXPECT_NEAR(std::abs(wrap_angle(-3 * kPi)), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(kPi + 1e-9), -kPi + 1e-9, 1e-15);
  EXPECT_NEAR(wrap_angle(-kPi - 1e-9), kPi - 1e-9, 1e-15);
  EXPECT_NEAR(wrap_angle(kPi - 1e-9), kPi - 1e-9, 1e-15);
  EXPECT_NEAR(wrap_angle(7.5), 7.5 - 2 * kPi, 1e-14);
  EXPECT_NEAR(wrap_angle(-7.5), -7.5 + 2 * kPi, 1e-14);
  EXPECT_NEAR(wrap_angle(100 * kPi + 0.25), 0.25, 1e-12);
  EXPECT_NEAR(wrap_angle(-101 * kPi + 0.25), -kPi + 0.25, 1e-12);
  for (double a = -50.0; a <= 50.0; a += 0.37) {
    const double w = wrap_angle(a);
    EXPECT_GT(w, -kPi) << a;
    EXPECT_LE(w, kPi) << a;
    EXPECT_NEAR(std::cos(w), std::cos(a), 1e-12) << a;
    EXPECT_NEAR(std::sin(w), std::sin(a), 1e-12) << a;
  }
  const double big = wrap_angle(1e6);
  EXPECT_GT(big, -kPi);
  EXPECT_LE(big, kPi);
  EXPECT_NEAR(std::sin(big), std::sin(1e6), 1e-9);
}

// ---------------------------------------------------------------- formation

// Agents at an exact equilateral triangle of side d, the leader in front,
// the formation heading `heading_deg`: A2 sbc of A1, A3 ssc of A1, A2.
Scene triangle_scene(double d, double delta, double heading_deg = 0, Vec2 lead = Vec2(0, 0)) {
  Scene s;
  s.name = "triangle";
  s.formations[0].formation.spacing = d;
  s.formations[0].formation.offset = delta;
  const double th = heading_deg * kDeg;
  const Vec2 fwd = heading(th), left = heading(th + kPi / 2);
  const Vec2 p2 = lead - kSqrt3 * d / 2 * fwd + d / 2 * left;
  const Vec2 p3 = lead - kSqrt3 * d / 2 * fwd - d / 2 * left;
  s.formations[0].agents = {
      {"A1", Role::Leader, {}, lead.x(), lead.y(), heading_deg, std::nullopt},
      {"A2", Role::Sbc, {"A1"}, p2.x(), p2.y(), heading_deg, std::nullopt},
      {"A3", Role::Ssc, {"A1", "A2"}, p3.x(), p3.y(), heading_deg, std::nullopt}};
  s.formations[0].leader.planner = "straight";
  return s;
}

TEST(Formation, PaperTriangleDesiredValues) {
  const double d = 2, delta = 0.15;
  // The same values whatever the formation's position and heading.
  for (const double heading_deg : {0.0, 30.0, -135.0}) {
    const Formation f(triangle_scene(d, delta, heading_deg, Vec2(7.5, -3.25)).formations[0]);
    ASSERT_EQ(f.size(), 3);
    SCOPED_TRACE(heading_deg);
    // Slots in the leader's frame.
    EXPECT_NEAR(f.slots()[0].norm(), 0.0, 1e-12);
    EXPECT_NEAR(f.slots()[1].x(), -kSqrt3 * d / 2, 1e-12);
    EXPECT_NEAR(f.slots()[1].y(), d / 2, 1e-12);
    EXPECT_NEAR(f.slots()[2].x(), -kSqrt3 * d / 2, 1e-12);
    EXPECT_NEAR(f.slots()[2].y(), -d / 2, 1e-12);

    const FollowerLaw& a2 = f.law(1);
    EXPECT_EQ(a2.role, Role::Sbc);
    EXPECT_EQ(a2.leader_i, 0);
    // docs/design.md §3's printed example.
    EXPECT_NEAR(a2.target_i.l_d, 1.8716, 5e-5);
    EXPECT_NEAR(a2.target_i.psi_d / kDeg, 147.70, 5e-3);
    // And the closed forms.
    EXPECT_NEAR(a2.target_i.l_d, std::sqrt(std::pow(kSqrt3 * d / 2 - delta, 2) + d * d / 4), 1e-12);
    EXPECT_NEAR(a2.target_i.psi_d, std::atan2(d / 2, -kSqrt3 * d / 2 + delta), 1e-12);
    EXPECT_EQ(a2.target_i.l_d_dot, 0.0);
    EXPECT_EQ(a2.target_i.psi_d_dot, 0.0);

    const FollowerLaw& a3 = f.law(2);
    EXPECT_EQ(a3.role, Role::Ssc);
    EXPECT_EQ(a3.leader_i, 0);
    EXPECT_EQ(a3.leader_j, 1);
    EXPECT_NEAR(a3.target_i.l_d, 1.8716, 5e-5);            // l13_d = l12_d
    EXPECT_NEAR(a3.target_i.psi_d / kDeg, -147.70, 5e-3);  // mirror image
    EXPECT_NEAR(a3.target_j.l_d, 2.0056, 5e-5);            // l23_d
    EXPECT_NEAR(a3.target_j.l_d, std::sqrt(delta * delta + d * d), 1e-12);
    EXPECT_NEAR(a3.target_j.psi_d, std::atan2(-d, delta), 1e-12);

    // Centre distances of the pairs: all d; zero error at the start.
    ASSERT_EQ(f.pairs().size(), 3u);
    for (const auto& pr : f.pairs()) EXPECT_NEAR(pr.desired, d, 1e-12);
  }
}

TEST(Formation, ErrorIsCentreDistanceOverSpacing) {
  const double d = 2, delta = 0.15;
  const Scene s = triangle_scene(d, delta);
  const Formation f(s.formations[0]);
  std::vector<UnicycleState> st(3);
  for (int i = 0; i < 3; ++i)
    st[i].p = Vec2(s.formations[0].agents[i].x, s.formations[0].agents[i].y);
  double mx = -1, sq = -1;
  f.error(st, mx, sq);
  EXPECT_NEAR(mx, 0.0, 1e-12);
  EXPECT_NEAR(sq, 0.0, 1e-24);
  // Move A3 0.1 further from A2 along the A2-A3 line: pair (1,2) off by 0.1,
  // pair (0,2) off by |A1 - A3'| - d.
  st[2].p += Vec2(0, -0.1);
  f.error(st, mx, sq);
  const double e02 = ((st[0].p - st[2].p).norm() - d) / d;
  const double e12 = 0.1 / d;
  EXPECT_NEAR(mx, std::max(std::abs(e02), e12), 1e-12);
  EXPECT_NEAR(sq, e02 * e02 + e12 * e12, 1e-12);
}

// The error runs row by row over every pair in vector form (300 agents are
// 44,850 pairs a step): it must agree with the plain definition, every pair
// |actual - desired| / d, on a formation large enough for every row length.
TEST(Formation, ErrorOverManyAgentsMatchesThePairwiseDefinition) {
  Scene s = triangle_scene(2, 0.15);
  s.formations[0].agents.resize(1);
  for (int k = 1; k < 23; ++k) {
    AgentSpec a = s.formations[0].agents[0];
    a.id = "F" + std::to_string(k);
    a.role = Role::Sbc;
    a.leaders = {s.formations[0].agents[0].id};
    a.x = -3.0 * (k / 5 + 1);
    a.y = 3.0 * (k % 5) - 6;
    s.formations[0].agents.push_back(a);
  }
  const Formation f(s.formations[0]);
  ASSERT_EQ(f.pairs().size(), 23u * 22 / 2);
  std::vector<UnicycleState> st(s.formations[0].agents.size());
  for (std::size_t i = 0; i < st.size(); ++i)  // off the desired shape, differently per agent
    st[i].p = Vec2(s.formations[0].agents[i].x + 0.01 * static_cast<double>(i * i % 7),
                   s.formations[0].agents[i].y - 0.02 * static_cast<double>(i % 3));
  double mx = -1, sq = -1;
  f.error(st, mx, sq);
  double want_max = 0, want_sq = 0;
  for (std::size_t i = 0; i < st.size(); ++i)
    for (std::size_t j = i + 1; j < st.size(); ++j) {
      const Vec2 di(s.formations[0].agents[i].x, s.formations[0].agents[i].y),
          dj(s.formations[0].agents[j].x, s.formations[0].agents[j].y);
      const double e = std::abs((st[i].p - st[j].p).norm() - (di - dj).norm()) / 2;
      want_max = std::max(want_max, e);
      want_sq += e * e;
    }
  EXPECT_GT(want_max, 0.005);
  EXPECT_NEAR(mx, want_max, 1e-12);
  EXPECT_NEAR(sq, want_sq, 1e-12);
}

TEST(Formation, CommandsFollowersInGraphOrder) {
  // SSC needs A2's command of this tick: command_followers must compute A2
  // first and hand A3 the new v of A2.
  Scene s = triangle_scene(2, 0.15);
  s.formations[0].formation.max_speed = 1e9;
  s.formations[0].formation.max_turn_rate_deg = 1e9;
  const Formation f(s.formations[0]);
  std::vector<UnicycleState> st(3);
  for (int i = 0; i < 3; ++i) {
    st[i].p = Vec2(s.formations[0].agents[i].x, s.formations[0].agents[i].y);
    st[i].theta = 0;
  }
  st[1].p += Vec2(0.1, -0.05);
  st[2].p += Vec2(-0.07, 0.02);
  st[2].theta = 0.1;
  st[0].v = 1.0;
  st[0].w = 0.1;
  std::vector<char> sat(3, 1);
  const int guarded = f.command_followers(st, sat);
  EXPECT_EQ(guarded, 0);
  EXPECT_EQ(sat[1], 0);
  EXPECT_EQ(sat[2], 0);

  UnicycleState a2 = st[1];
  const Command u2 =
      sbc_command(st[0], a2, f.law(1).target_i, 0.15, s.formations[0].formation.gains);
  EXPECT_DOUBLE_EQ(st[1].v, u2.v);
  EXPECT_DOUBLE_EQ(st[1].w, u2.w);
  a2.v = u2.v;
  a2.w = u2.w;
  const SscResult r3 =
      ssc_command(st[0], a2, st[2], f.law(2).target_i.l_d, f.law(2).target_j.l_d, f.law(2).target_i,
                  f.law(2).target_j, 0.15, s.formations[0].formation.gains);
  EXPECT_FALSE(r3.guarded);
  EXPECT_DOUBLE_EQ(st[2].v, r3.command.v);
  EXPECT_DOUBLE_EQ(st[2].w, r3.command.w);

  // With the robot's limits the same errors saturate and say so.
  Scene tight = s;
  tight.formations[0].formation.max_speed = 0.5;
  tight.formations[0].formation.max_turn_rate_deg = 1;
  const Formation ft(tight.formations[0]);
  std::vector<UnicycleState> st2 = st;
  for (int k = 1; k < 3; ++k) st2[k].v = st2[k].w = 0;
  ft.command_followers(st2, sat);
  EXPECT_EQ(sat[1], 1);
  EXPECT_LE(std::abs(st2[1].v), 0.5);
  EXPECT_LE(std::abs(st2[1].w), 1 * kDeg + 1e-15);
}

// ---------------------------------------------------------------- SBC / SSC

// The errors of the formation laws, measured by `relative`.
struct Errors {
  double el = 0, epsi = 0;
};
Errors sbc_errors(const UnicycleState& lead, const UnicycleState& f, const SbcTarget& t,
                  double delta) {
  const Relative r = relative(lead, f, delta);
  return {t.l_d - r.l, wrap_angle(t.psi_d - r.psi())};
}

TEST(Relative, DirectionCosinesMatchTheAngleDefinitions) {
  // relative() gets cos and sin of psi and gamma by rotating the offset vector
  // into the leader's and the follower's frames; they must be the angles the
  // laws are written in: psi = atan2(r) - theta_i, gamma = theta_i + psi - theta_f.
  const double delta = 0.7;
  for (int k = 0; k < 64; ++k) {
    UnicycleState lead, f;
    lead.p = Vec2(3.0 * std::cos(1.3 * k), -2.0 + 0.1 * k);
    lead.theta = -3.1 + 0.097 * k;
    f.p = lead.p + Vec2(-8.0 + 0.25 * k, 6.0 * std::sin(0.7 * k));
    f.theta = 2.9 - 0.091 * k;
    const Vec2 r = f.p + delta * heading(f.theta) - lead.p;
    const double psi = wrap_angle(std::atan2(r.y(), r.x()) - lead.theta);
    const double gamma = wrap_angle(lead.theta + psi - f.theta);
    const Relative rel = relative(lead, f, delta);
    EXPECT_NEAR(rel.l, r.norm(), 1e-12);
    EXPECT_NEAR(wrap_angle(rel.psi() - psi), 0.0, 1e-12) << k;
    EXPECT_NEAR(wrap_angle(rel.gamma() - gamma), 0.0, 1e-12) << k;
    EXPECT_NEAR(rel.cos_psi * rel.cos_psi + rel.sin_psi * rel.sin_psi, 1.0, 1e-12);
    EXPECT_NEAR(rel.cos_gamma * rel.cos_gamma + rel.sin_gamma * rel.sin_gamma, 1.0, 1e-12);
  }
}

void step(UnicycleState& s, double dt) {
  const Pose p = integrate_unicycle({s.p, s.theta}, {s.v, s.w}, dt);
  s.p = p.p;
  s.theta = p.theta;
}

constexpr double kDt = 1e-3;
constexpr double kV = 1.0, kW = 0.1;  // the leader's arc: radius 10 = 5 d
constexpr double kD = 2.0, kDelta = 0.15;

UnicycleState leader_start() {
  UnicycleState s;
  s.p = Vec2(0, 0);
  s.theta = 0.2;
  s.v = kV;
  s.w = kW;
  return s;
}

// World position of a slot of the leader at `lead`.
Vec2 at_slot(const UnicycleState& lead, Vec2 slot) {
  return lead.p + slot.x() * heading(lead.theta) + slot.y() * heading(lead.theta + kPi / 2);
}

class SbcDecay : public ::testing::TestWithParam<Gains> {};

TEST_P(SbcDecay, ErrorsDecayAtGainRatesBehindCurvingLeader) {
  const Gains g = GetParam();
  const SbcTarget t{std::sqrt(std::pow(kSqrt3 * kD / 2 - kDelta, 2) + kD * kD / 4),
                    std::atan2(kD / 2, -kSqrt3 * kD / 2 + kDelta), 0, 0};
  UnicycleState lead = leader_start();
  UnicycleState f;
  f.p = at_slot(lead, Vec2(-kSqrt3 * kD / 2 + 0.4, kD / 2 + 0.9));
  f.theta = lead.theta - 0.3;
  const Errors e0 = sbc_errors(lead, f, t, kDelta);
  ASSERT_GT(std::abs(e0.el), 0.2);
  ASSERT_GT(std::abs(e0.epsi), 0.1);

  const double T = std::max(10 / g.k1, 10 / g.k2);
  const int n = static_cast<int>(std::lround(T / kDt));
  const double checks[] = {0.5, 1.0, 2.0};  // in units of 1/k
  double max_el_late = 0, max_epsi_late = 0;
  for (int i = 1; i <= n; ++i) {
    const Command u = sbc_command(lead, f, t, kDelta, g);
    f.v = u.v;
    f.w = u.w;
    step(lead, kDt);
    step(f, kDt);
    const double time = i * kDt;
    const Errors e = sbc_errors(lead, f, t, kDelta);
    for (double c : checks) {
      if (i == std::lround(c / g.k1 / kDt)) {
        EXPECT_NEAR(e.el / (e0.el * std::exp(-g.k1 * time)), 1.0, 0.02) << "e_l at t=" << time;
      }
      if (i == std::lround(c / g.k2 / kDt)) {
        EXPECT_NEAR(e.epsi / (e0.epsi * std::exp(-g.k2 * time)), 1.0, 0.02)
            << "e_psi at t=" << time;
      }
    }
    if (time >= 10 / g.k1 - 1e-9) max_el_late = std::max(max_el_late, std::abs(e.el));
    if (time >= 10 / g.k2 - 1e-9) max_epsi_late = std::max(max_epsi_late, std::abs(e.epsi));
  }
  EXPECT_LT(max_el_late, 1e-3);
  EXPECT_LT(max_epsi_late, 1e-3);
  // The leader really curved (about 1 rad for k = 1).
  EXPECT_NEAR(lead.theta, 0.2 + kW * n * kDt, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Gains, SbcDecay,
                         ::testing::Values(Gains{1.0, 1.0}, Gains{2.0, 2.0}, Gains{1.0, 2.0},
                                           Gains{2.0, 1.0}));

// The bearing kept in another frame than the leader's (a follower of a
// follower, in the formation leader's): with the leader's own frame it is
// eq. (2) itself.
TEST(SbcInFrame, InTheLeadersOwnFrameItIsEq2) {
  const SbcTarget t{2.1, 2.4, 0.05, -0.02};
  for (int i = 0; i < 8; ++i) {
    UnicycleState lead, f;
    lead.p = Vec2(0.3 * i, -0.7 * i);
    lead.theta = -2.5 + 0.7 * i;
    lead.v = 0.4 + 0.3 * i;
    lead.w = 0.6 - 0.2 * i;
    f.p = lead.p + Vec2(-1.5 + 0.2 * i, 1.1 - 0.4 * i);
    f.theta = 1.9 - 0.5 * i;
    const Command eq2 = sbc_command(lead, f, t, kDelta, {1.0, 2.0});
    const Command framed = sbc_command_in_frame(lead, heading(lead.theta), f, heading(f.theta),
                                                heading(lead.theta), lead.w, t, kDelta, {1.0, 2.0});
    EXPECT_NEAR(framed.v, eq2.v, 1e-12) << i;
    EXPECT_NEAR(framed.w, eq2.w, 1e-12) << i;
  }
}

// In a frame turning steadily while the leader's own heading swings back and
// forth (a front-rank agent turning about the formation leader), the
// separation and the bearing in that frame decay at the gains' rates.
TEST(SbcInFrame, ErrorsInTheFrameDecayWhileTheLeadersHeadingSwings) {
  const Gains g{1.0, 2.0};
  const SbcTarget t{2.0, 2.6, 0, 0};
  UnicycleState lead = leader_start();
  double frame = 0.2;
  UnicycleState f;
  f.p = lead.p + Vec2(-1.2, 0.9);
  f.theta = lead.theta + 0.4;
  auto errors = [&] {
    const Vec2 r = f.p + kDelta * heading(f.theta) - lead.p;
    const Vec2 e = heading(frame);
    const double psi = std::atan2(e.x() * r.y() - e.y() * r.x(), e.dot(r));
    return Errors{t.l_d - r.norm(), wrap_angle(t.psi_d - psi)};
  };
  const Errors e0 = errors();
  ASSERT_GT(std::abs(e0.el), 0.2);
  ASSERT_GT(std::abs(e0.epsi), 0.1);
  const int n = static_cast<int>(std::lround(10 / kDt));
  double swing = 0;
  for (int i = 1; i <= n; ++i) {
    lead.w = 1.5 * std::sin(2.0 * i * kDt);  // its heading swings by 0.75 rad either way
    const Command u = sbc_command_in_frame(lead, heading(lead.theta), f, heading(f.theta),
                                           heading(frame), kW, t, kDelta, g);
    f.v = u.v;
    f.w = u.w;
    step(lead, kDt);
    step(f, kDt);
    frame += kW * kDt;
    swing = std::max(swing, std::abs(wrap_angle(lead.theta - frame)));
    if (i == std::lround(1.0 / kDt)) {
      EXPECT_NEAR(errors().el / (e0.el * std::exp(-g.k1 * 1.0)), 1.0, 0.02);
      EXPECT_NEAR(errors().epsi / (e0.epsi * std::exp(-g.k2 * 1.0)), 1.0, 0.02);
    }
  }
  EXPECT_GT(swing, 0.5);
  EXPECT_LT(std::abs(errors().el), 1e-3);
  EXPECT_LT(std::abs(errors().epsi), 1e-3);
}

class SscDecay : public ::testing::TestWithParam<Gains> {};

TEST_P(SscDecay, BothSeparationsDecayAtGainRatesBehindCurvingLeader) {
  const Gains g = GetParam();
  const double l12 = std::sqrt(std::pow(kSqrt3 * kD / 2 - kDelta, 2) + kD * kD / 4);
  const SbcTarget t12{l12, std::atan2(kD / 2, -kSqrt3 * kD / 2 + kDelta), 0, 0};
  const SbcTarget t13{l12, std::atan2(-kD / 2, -kSqrt3 * kD / 2 + kDelta), 0, 0};
  const SbcTarget t23{std::sqrt(kDelta * kDelta + kD * kD), std::atan2(-kD, kDelta), 0, 0};

  UnicycleState a1 = leader_start();
  UnicycleState a2, a3;
  // A2 starts off its slot too: SSC must hold l13 and l23 whatever A2 does.
  a2.p = at_slot(a1, Vec2(-kSqrt3 * kD / 2 - 0.2, kD / 2 + 0.1));
  a2.theta = a1.theta + 0.1;
  a3.p = at_slot(a1, Vec2(-kSqrt3 * kD / 2 + 0.5, -kD / 2 + 0.4));
  a3.theta = a1.theta + 0.2;
  const double e13_0 = l12 - relative(a1, a3, kDelta).l;
  const double e23_0 = t23.l_d - relative(a2, a3, kDelta).l;
  ASSERT_GT(std::abs(e13_0), 0.1);
  ASSERT_GT(std::abs(e23_0), 0.1);

  const double T = std::max(10 / g.k1, 10 / g.k2);
  const int n = static_cast<int>(std::lround(T / kDt));
  const double checks[] = {0.5, 1.0, 2.0};
  double max13 = 0, max23 = 0;
  int guarded = 0;
  for (int i = 1; i <= n; ++i) {
    const Command u2 = sbc_command(a1, a2, t12, kDelta, g);
    a2.v = u2.v;
    a2.w = u2.w;
    const SscResult r = ssc_command(a1, a2, a3, t13.l_d, t23.l_d, t13, t23, kDelta, g);
    guarded += r.guarded ? 1 : 0;
    a3.v = r.command.v;
    a3.w = r.command.w;
    step(a1, kDt);
    step(a2, kDt);
    step(a3, kDt);
    const double time = i * kDt;
    const double e13 = l12 - relative(a1, a3, kDelta).l;
    const double e23 = t23.l_d - relative(a2, a3, kDelta).l;
    for (double c : checks) {
      if (i == std::lround(c / g.k1 / kDt)) {
        EXPECT_NEAR(e13 / (e13_0 * std::exp(-g.k1 * time)), 1.0, 0.02) << "e13 at t=" << time;
      }
      if (i == std::lround(c / g.k2 / kDt)) {
        EXPECT_NEAR(e23 / (e23_0 * std::exp(-g.k2 * time)), 1.0, 0.02) << "e23 at t=" << time;
      }
    }
    if (time >= 10 / g.k1 - 1e-9) max13 = std::max(max13, std::abs(e13));
    if (time >= 10 / g.k2 - 1e-9) max23 = std::max(max23, std::abs(e23));
  }
  EXPECT_EQ(guarded, 0);
  EXPECT_LT(max13, 1e-3);
  EXPECT_LT(max23, 1e-3);
  // A2 settled too, so the triangle is whole.
  const Errors e2 = sbc_errors(a1, a2, t12, kDelta);
  EXPECT_LT(std::abs(e2.el), 1e-3);
  EXPECT_LT(std::abs(e2.epsi), 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Gains, SscDecay,
                         ::testing::Values(Gains{1.0, 1.0}, Gains{2.0, 2.0}, Gains{1.0, 2.0},
                                           Gains{2.0, 1.0}));

TEST(Sbc, HoldsAnExactFormationWithoutCorrection) {
  // On target behind a straight leader, the follower drives exactly like the leader.
  const SbcTarget t{std::sqrt(std::pow(kSqrt3 * kD / 2 - kDelta, 2) + kD * kD / 4),
                    std::atan2(kD / 2, -kSqrt3 * kD / 2 + kDelta), 0, 0};
  UnicycleState lead;
  lead.theta = 0.5;
  lead.v = 1.3;
  lead.w = 0;
  UnicycleState f;
  f.p = at_slot(lead, Vec2(-kSqrt3 * kD / 2, kD / 2));
  f.theta = 0.5;
  const Command u = sbc_command(lead, f, t, kDelta, {1.0, 1.0});
  EXPECT_NEAR(u.v, 1.3, 1e-12);
  EXPECT_NEAR(u.w, 0.0, 1e-12);
}

TEST(Ssc, GuardEngagesNearCollinearityOnTheNearerLeader) {
  const Gains g{1.0, 1.5};
  const SbcTarget fi{3.0, kPi, 0, 0}, fj{1.0, kPi, 0, 0};
  UnicycleState li, lj, f;
  li.p = Vec2(0, 0);
  li.v = 1;
  li.w = 0.1;
  lj.p = Vec2(-2, 0);
  lj.v = 0.8;
  lj.w = -0.05;
  f.p = Vec2(-4, 0.01);  // nearly on the line through both leaders
  f.theta = 0.05;
  const SscResult r = ssc_command(li, lj, f, 4.0, 2.0, fi, fj, 0.15, g);
  EXPECT_TRUE(r.guarded);
  const Command sj = sbc_command(lj, f, fj, 0.15, g);  // lj is nearer
  EXPECT_DOUBLE_EQ(r.command.v, sj.v);
  EXPECT_DOUBLE_EQ(r.command.w, sj.w);

  // Leaders swapped: the nearer one is now leader i, with fallback i.
  const SscResult r2 = ssc_command(lj, li, f, 2.0, 4.0, fj, fi, 0.15, g);
  EXPECT_TRUE(r2.guarded);
  EXPECT_DOUBLE_EQ(r2.command.v, sj.v);
  EXPECT_DOUBLE_EQ(r2.command.w, sj.w);

  // Follower between the leaders, also collinear.
  UnicycleState mid;
  mid.p = Vec2(-0.6, 0.01);
  mid.theta = 0;
  const SscResult r3 = ssc_command(li, lj, mid, 1.0, 1.0, fi, fj, 0.15, g);
  EXPECT_TRUE(r3.guarded);
  const Relative ri = relative(li, mid, 0.15), rj = relative(lj, mid, 0.15);
  const Command near =
      ri.l <= rj.l ? sbc_command(li, mid, fi, 0.15, g) : sbc_command(lj, mid, fj, 0.15, g);
  EXPECT_DOUBLE_EQ(r3.command.v, near.v);
  EXPECT_DOUBLE_EQ(r3.command.w, near.w);
}

TEST(Ssc, GuardThresholdAndPaperTriangle) {
  const Gains g{1.0, 1.0};
  const Scene s = triangle_scene(kD, kDelta, 20);
  const Formation form(s.formations[0]);
  std::vector<UnicycleState> st(3);
  for (int i = 0; i < 3; ++i) {
    st[i].p = Vec2(s.formations[0].agents[i].x, s.formations[0].agents[i].y);
    st[i].theta = 20 * kDeg;
    st[i].v = 1.0;
  }
  const FollowerLaw& law = form.law(2);
  const SscResult r = ssc_command(st[0], st[1], st[2], law.target_i.l_d, law.target_j.l_d,
                                  law.target_i, law.target_j, kDelta, g);
  EXPECT_FALSE(r.guarded);
  // On target with all leaders driving straight at v = 1: the follower does too.
  EXPECT_NEAR(r.command.v, 1.0, 1e-12);
  EXPECT_NEAR(r.command.w, 0.0, 1e-12);
  // sin(g_jk - g_ik) is about sin 60 deg here: even a guard of 0.8 is not reached...
  EXPECT_FALSE(ssc_command(st[0], st[1], st[2], law.target_i.l_d, law.target_j.l_d, law.target_i,
                           law.target_j, kDelta, g, 0.8)
                   .guarded);
  // ...but 0.9 is.
  EXPECT_TRUE(ssc_command(st[0], st[1], st[2], law.target_i.l_d, law.target_j.l_d, law.target_i,
                          law.target_j, kDelta, g, 0.9)
                  .guarded);
}

TEST(Ssc, CommandSolvesTheSeparationRates) {
  // Away from the guard, the command makes l_ik' = k1 (l_ik_d - l_ik) and
  // l_jk' = k2 (l_jk_d - l_jk) at this instant (finite differences).
  const Gains g{1.3, 0.7};
  UnicycleState li, lj, f;
  li.p = Vec2(1, 2);
  li.theta = 0.3;
  li.v = 1.2;
  li.w = 0.2;
  lj.p = Vec2(-1, 3.5);
  lj.theta = 0.1;
  lj.v = 0.9;
  lj.w = -0.3;
  f.p = Vec2(-0.8, 0.9);
  f.theta = 0.6;
  const double lik_d = 2.2, ljk_d = 2.5;
  const SscResult r = ssc_command(li, lj, f, lik_d, ljk_d, {}, {}, 0.2, g);
  ASSERT_FALSE(r.guarded);
  f.v = r.command.v;
  f.w = r.command.w;
  const double h = 1e-6;
  auto ahead = [&](UnicycleState s) {
    step(s, h);
    return s;
  };
  const double lik0 = relative(li, f, 0.2).l, ljk0 = relative(lj, f, 0.2).l;
  const double lik1 = relative(ahead(li), ahead(f), 0.2).l;
  const double ljk1 = relative(ahead(lj), ahead(f), 0.2).l;
  EXPECT_NEAR((lik1 - lik0) / h, g.k1 * (lik_d - lik0), 1e-5);
  EXPECT_NEAR((ljk1 - ljk0) / h, g.k2 * (ljk_d - ljk0), 1e-5);
}

TEST(Saturate, ClipsAndReports) {
  Command u{12.0, -7.0};
  EXPECT_TRUE(saturate(u, 10.0, 5.0));
  EXPECT_EQ(u.v, 10.0);
  EXPECT_EQ(u.w, -5.0);

  u = {-12.0, 7.0};
  EXPECT_TRUE(saturate(u, 10.0, 5.0));
  EXPECT_EQ(u.v, -10.0);
  EXPECT_EQ(u.w, 5.0);

  u = {3.0, 6.0};  // only w
  EXPECT_TRUE(saturate(u, 10.0, 5.0));
  EXPECT_EQ(u.v, 3.0);
  EXPECT_EQ(u.w, 5.0);

  u = {-11.0, 0.5};  // only v
  EXPECT_TRUE(saturate(u, 10.0, 5.0));
  EXPECT_EQ(u.v, -10.0);
  EXPECT_EQ(u.w, 0.5);

  u = {10.0, -5.0};  // exactly at the limits: not clipped
  EXPECT_FALSE(saturate(u, 10.0, 5.0));
  EXPECT_EQ(u.v, 10.0);
  EXPECT_EQ(u.w, -5.0);

  u = {2.5, -1.25};
  EXPECT_FALSE(saturate(u, 10.0, 5.0));
  EXPECT_EQ(u.v, 2.5);
  EXPECT_EQ(u.w, -1.25);
}

}  // namespace
}  // namespace formsim

namespace formsim {
namespace {

// formation.reshape. The commanded shape blends toward a target (here the
// slots halved about the leader): every desired pair distance follows, the
// followers' targets carry the rate (eqs. (2), (3)'s l_d dot), and the
// error is measured against the shape commanded, not the one of the scene.
TEST(FormationReshape, BlendsTheCommandedShapeTowardTheTarget) {
  Scene s = triangle_scene(20, 1);
  Formation f(s.formations[0]);
  std::vector<double> before;
  for (const auto& p : f.pairs()) before.push_back(p.desired);
  std::vector<Vec2> half = f.slots();
  for (Vec2& q : half) q *= 0.25;
  f.set_reshape(half, 2.0 / 3.0, 0.1);  // 1 - (2/3)(1 - 0.25) = 0.5 of the way
  EXPECT_DOUBLE_EQ(f.reshape(), 2.0 / 3.0);
  for (std::size_t k = 0; k < before.size(); ++k)
    EXPECT_NEAR(f.pairs()[k].desired, 0.5 * before[k], 1e-12);
  EXPECT_LT(f.law(1).target_i.l_d_dot, 0);  // shrinking: the separation falls
  // Agents standing on the shrunk slots have no error; on the scene's, they have.
  std::vector<UnicycleState> at(3);
  for (int i = 0; i < 3; ++i)
    at[static_cast<std::size_t>(i)].p = f.slots()[static_cast<std::size_t>(i)];
  double max_err = 1, sum_sq = 1;
  f.error(at, max_err, sum_sq);
  EXPECT_NEAR(max_err, 0, 1e-12);
  for (int i = 0; i < 3; ++i) at[static_cast<std::size_t>(i)].p *= 2;
  f.error(at, max_err, sum_sq);
  EXPECT_GT(max_err, 0.4);
  // Back to 1 and still: the targets are the scene's again, with no rate.
  f.set_reshape(half, 0, 0);
  for (std::size_t k = 0; k < before.size(); ++k)
    EXPECT_NEAR(f.pairs()[k].desired, before[k], 1e-12);
  EXPECT_EQ(f.law(1).target_i.l_d_dot, 0);
}

}  // namespace
}  // namespace formsim
