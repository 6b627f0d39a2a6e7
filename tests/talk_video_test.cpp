// What makes a video readable in a talk: agents drawn large enough, a
// legend, a title, the Table 1 step once, and compare's panel layout.
#include "formsim/ui/captions.hpp"
#include "formsim/ui/compare.hpp"
#include "formsim/ui/panel_layout.hpp"
#include "formsim/ui/renderer.hpp"
#include "formsim/ui/theme.hpp"
#include "frame_support.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>

using namespace formsim;
using namespace formsim::ui;

namespace {

Scene open_scene() {
  Scene s;
  s.name = "talk-test";
  s.bounds = Bounds{0, 0, 300, 220};
  s.formations[0].formation.agent_radius = 1.8;
  AgentSpec a1{"A1", Role::Leader, {}, 40, 110, 0, {}};
  AgentSpec a2{"A2", Role::Sbc, {"A1"}, 22.7, 120, 0, {}};
  AgentSpec a3{"A3", Role::Ssc, {"A1", "A2"}, 22.7, 100, 0, {}};
  s.formations[0].agents = {a1, a2, a3};
  s.formations[0].leader.goal = Vec2(280, 110);
  return s;
}

using formsim::test::start_frame;

// A frame whose planner drew everything the free-region planner draws.
Frame planning_frame(const Scene& s) {
  Frame f = start_frame(s);
  f.step = 1;
  f.time = 0.01;
  PlannerView& v = f.planners.front();
  v.free_region = {Vec2(20, 90), Vec2(60, 90), Vec2(60, 130), Vec2(20, 130)};
  v.swept_region = {Vec2(20, 90), Vec2(120, 90), Vec2(120, 130), Vec2(20, 130)};
  v.sensed_points = {Vec2(130, 80), Vec2(131, 81), Vec2(132, 82)};
  v.step = TableStep::Avoid;
  v.goal_heading = 0;
  v.chosen_heading = 0.5;
  return f;
}

int count_near(const cv::Mat& img, const Color& c, int tol = 10) {
  int n = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      if (std::abs(p[0] - c.b) <= tol && std::abs(p[1] - c.g) <= tol && std::abs(p[2] - c.r) <= tol)
        ++n;
    }
  return n;
}

int differing(const cv::Mat& a, const cv::Mat& b, cv::Rect where) {
  cv::Mat d, g;
  cv::absdiff(a(where), b(where), d);
  cv::cvtColor(d, g, cv::COLOR_BGR2GRAY);
  return cv::countNonZero(g > 8);
}

cv::Mat render(const Scene& s, cv::Size size, const RenderOptions& o, const Frame& f) {
  Renderer r(s, size, builtin_theme());
  r.set_options(o);
  cv::Mat img;
  r.draw(f, img);
  return img;
}

}  // namespace

TEST(AgentScale, DefaultMakesAgentsFourteenPixelsAcross) {
  const Scene s = open_scene();
  Renderer r(s, cv::Size(1280, 720), builtin_theme());
  const double true_px = 2 * r.camera().to_pixels(1.8);
  ASSERT_LT(true_px, kMinAgentPixels);
  EXPECT_DOUBLE_EQ(r.agent_scale(), kMinAgentPixels / true_px);
  EXPECT_NEAR(2 * r.agent_radius_px(), kMinAgentPixels, 1e-9);
  // Agents already that large keep their true size.
  EXPECT_DOUBLE_EQ(default_agent_scale(20.0), 1.0);
  // At 1080 pixels high the smallest agent grows as the lines and text do.
  Renderer big(s, cv::Size(1920, 1080), builtin_theme());
  EXPECT_NEAR(2 * big.agent_radius_px(), 1.5 * kMinAgentPixels, 1e-9);
  EXPECT_DOUBLE_EQ(default_agent_scale(20.0, 1.5), 21.0 / 20.0);
  RenderOptions o;
  o.agent_scale = 1;
  r.set_options(o);
  EXPECT_DOUBLE_EQ(r.agent_scale(), 1.0);
  EXPECT_NEAR(2 * r.agent_radius_px(), true_px, 1e-9);
}

TEST(AgentScale, DrawsAgentsLargerButNotTheirTrails) {
  const Scene s = open_scene();
  const Frame f = start_frame(s);
  const Theme theme = builtin_theme();
  RenderOptions one, three;
  one.agent_scale = 1;
  three.agent_scale = 3;
  const int at_one = count_near(render(s, {1280, 720}, one, f), theme.leader);
  const int at_three = count_near(render(s, {1280, 720}, three, f), theme.leader);
  const int by_default = count_near(render(s, {1280, 720}, RenderOptions{}, f), theme.leader);
  ASSERT_GT(at_one, 20);
  EXPECT_GT(at_three, 6 * at_one);  // area grows with the square of the scale
  EXPECT_GT(by_default, at_one * 5 / 4);
}

TEST(Legend, NamesWhatThePlannerDrewAndOnlyThat) {
  const Scene s = open_scene();
  Renderer r(s, cv::Size(1280, 720), builtin_theme());
  cv::Mat img;
  Frame plain = start_frame(s);  // `straight`: no regions, no points
  r.draw(plain, img);
  EXPECT_TRUE(r.legend_items().none());
  r.draw(planning_frame(s), img);
  const LegendItems items = r.legend_items();
  for (LegendItem i : {LegendItem::FreeRegion, LegendItem::SweptRegion, LegendItem::ChosenHeading,
                       LegendItem::GoalHeading, LegendItem::SensedPoints})
    EXPECT_TRUE(has(items, i)) << legend_label(i);
  for (LegendItem i : {LegendItem::PredictedMotion, LegendItem::Route, LegendItem::Contact})
    EXPECT_FALSE(has(items, i)) << legend_label(i);
}

TEST(Legend, DrawnOnlyWhenAskedAndOnlyWithEntries) {
  const Scene s = open_scene();
  const Theme theme = builtin_theme();
  RenderOptions on, off;
  on.legend = true;
  const cv::Size size(1280, 720);
  const cv::Mat with = render(s, size, on, planning_frame(s));
  const cv::Mat without = render(s, size, off, planning_frame(s));
  LegendItems items;
  for (LegendItem i : {LegendItem::FreeRegion, LegendItem::SweptRegion, LegendItem::ChosenHeading,
                       LegendItem::GoalHeading, LegendItem::SensedPoints})
    add(items, i);
  const cv::Size box = legend_size(items, theme.font_scale, 1.0);
  const cv::Rect corner(size.width - box.width - 40, 0, box.width + 40, box.height + 40);
  EXPECT_GT(differing(with, without, corner), 500);
  // Its swatches in the overlays' colours.
  EXPECT_GT(count_near(with(corner), theme.sensed_point, 20), 3);
  EXPECT_EQ(count_near(without(corner), theme.sensed_point, 20), 0);
  // Nothing drawn, nothing named: no legend box at all.
  const Frame plain = start_frame(s);
  EXPECT_EQ(differing(render(s, size, on, plain), render(s, size, off, plain),
                      cv::Rect(cv::Point(0, 0), size)),
            0);
}

TEST(Legend, ScalesWithTheImage) {
  LegendItems items;
  add(items, LegendItem::FreeRegion);
  add(items, LegendItem::GoalHeading);
  const cv::Size at720 = legend_size(items, 0.5, 1.0), at1080 = legend_size(items, 0.5, 1.5);
  EXPECT_NEAR(at1080.width, 1.5 * at720.width, 0.1 * at720.width);
  EXPECT_NEAR(at1080.height, 1.5 * at720.height, 0.1 * at720.height);
}

TEST(Title, DrawnInABandAboveTheScene) {
  const Scene s = open_scene();
  const Theme theme = builtin_theme();
  const cv::Size size(1280, 720);
  RenderOptions titled;
  titled.title = "Free-region planner";
  Renderer r(s, size, theme);
  r.set_options(titled);
  cv::Mat with;
  r.draw(start_frame(s), with);
  const int band = title_band_height(titled.title, theme.font_scale, 1.0);
  ASSERT_GT(band, 10);
  // The scene moved below the band.
  EXPECT_GE(r.camera().to_pixel({0, 220}).y, band);
  const cv::Mat without = render(s, size, RenderOptions{}, start_frame(s));
  // Between the HUD (top left) and the legend (top right), centred.
  const cv::Rect left(size.width / 4, 0, size.width / 4, band);
  const cv::Rect right(size.width / 2, 0, size.width / 4, band);
  EXPECT_GT(count_near(with(left), theme.hud_text, 30), 30);
  EXPECT_GT(count_near(with(right), theme.hud_text, 30), 30);
  EXPECT_EQ(count_near(without(left), theme.hud_text, 30), 0);
  EXPECT_EQ(count_near(without(right), theme.hud_text, 30), 0);
}

TEST(TableStep, ShownInTheHudOnly) {
  const Scene s = open_scene();
  const cv::Size size(1280, 720);
  Frame avoid = planning_frame(s), go = planning_frame(s);
  go.planners.front().step = TableStep::GoToDestination;
  RenderOptions no_hud;
  no_hud.hud = false;
  // Without the HUD the step leaves no mark anywhere.
  EXPECT_EQ(differing(render(s, size, no_hud, avoid), render(s, size, no_hud, go),
                      cv::Rect(cv::Point(0, 0), size)),
            0);
  // With it, it changes the HUD's corner and nothing else.
  const cv::Mat a = render(s, size, RenderOptions{}, avoid),
                g = render(s, size, RenderOptions{}, go);
  const cv::Rect hud(0, 0, 400, 200);
  EXPECT_GT(differing(a, g, hud), 50);
  cv::Mat a_rest = a.clone(), g_rest = g.clone();
  a_rest(hud).setTo(0);
  g_rest(hud).setTo(0);
  EXPECT_EQ(differing(a_rest, g_rest, cv::Rect(cv::Point(0, 0), size)), 0);
}

TEST(PanelLayout, ChoosesTheGridThatShowsTheSceneLargest) {
  const cv::Size area(1280, 720);
  auto grid = [&](int n, double aspect) {
    const PanelGrid g = choose_panel_grid(area, n, aspect, 40, 16);
    return std::pair(g.cols, g.rows);
  };
  EXPECT_EQ(grid(1, 1.36), std::pair(1, 1));
  EXPECT_EQ(grid(2, 0.5), std::pair(2, 1));   // tall: side by side
  EXPECT_EQ(grid(2, 1.36), std::pair(2, 1));  // the paper's scene
  EXPECT_EQ(grid(2, 4.0), std::pair(1, 2));   // wide: stacked
  EXPECT_EQ(grid(3, 0.5), std::pair(3, 1));
  EXPECT_EQ(grid(3, 3.0), std::pair(2, 2));
  EXPECT_EQ(grid(3, 6.0), std::pair(1, 3));
  EXPECT_EQ(grid(4, 1.6), std::pair(2, 2));
  EXPECT_EQ(grid(4, 0.3), std::pair(4, 1));
  EXPECT_EQ(grid(4, 8.0), std::pair(1, 4));
}

TEST(PanelLayout, NoOtherGridGivesALargerScale) {
  const cv::Size area(1920, 1040);
  for (int n = 1; n <= 9; ++n)
    for (double aspect : {0.2, 0.5, 0.8, 1.0, 1.36, 1.78, 2.5, 4.0, 9.0}) {
      const PanelGrid best = choose_panel_grid(area, n, aspect, 50, 16);
      ASSERT_GE(best.cols * best.rows, n);
      const double s = panel_view_scale(area, best, aspect, 50, 16);
      for (int cols = 1; cols <= n; ++cols) {
        const PanelGrid g{cols, (n + cols - 1) / cols};
        EXPECT_LE(panel_view_scale(area, g, aspect, 50, 16), s * (1 + 1e-9))
            << n << " panels, aspect " << aspect << ", " << cols << " columns";
      }
    }
}

TEST(SplitScreen, PanelsFillTheFrameBelowTheTitle) {
  Scene wide = open_scene();
  wide.bounds = Bounds{0, 0, 400, 100};
  const Theme theme = builtin_theme();
  SplitScreenOptions o;
  o.title = "compare";
  const SplitScreen split(wide, {"free_region", "leader_only"}, cv::Size(1280, 720), theme, o);
  const int band = title_band_height(o.title, theme.font_scale, 1.0);
  ASSERT_EQ(split.panels(), 2u);
  EXPECT_EQ(split.panel_rect(0), cv::Rect(0, band, 1280, (720 - band) / 2));  // stacked
  EXPECT_EQ(split.panel_rect(1).y, band + (720 - band) / 2);
  const SplitScreen tall(open_scene(), {"a", "b"}, cv::Size(1280, 720), theme, {});
  EXPECT_EQ(tall.panel_rect(1), cv::Rect(640, 0, 640, 720));  // side by side
}

TEST(SplitScreen, OneLegendForTheFrame) {
  const Scene s = open_scene();
  const Theme theme = builtin_theme();
  SplitScreenOptions on;
  on.legend = true;
  SplitScreen with(s, {"a", "b"}, cv::Size(1280, 720), theme, on);
  SplitScreen without(s, {"a", "b"}, cv::Size(1280, 720), theme, {});
  for (SplitScreen* split : {&with, &without}) {
    split->draw(0, planning_frame(s));
    split->draw(1, start_frame(s));
  }
  // Panel 1 drew no overlay, panel 0 did: the frame's legend, top right, names them.
  EXPECT_TRUE(with.renderer(1).legend_items().none());
  EXPECT_GT(count_near(with.image()(cv::Rect(1040, 0, 240, 160)), theme.sensed_point, 20), 3);
  EXPECT_EQ(count_near(without.image()(cv::Rect(1040, 0, 240, 160)), theme.sensed_point, 20), 0);
  // Panel 0's own corner carries none.
  EXPECT_EQ(count_near(with.image()(cv::Rect(400, 0, 240, 100)), theme.sensed_point, 20), 0);
}

TEST(TableStep, EveryFormationsStepInTheHud) {
  Scene s = open_scene();
  FormationEntry second = s.formations[0];
  second.agents = {AgentSpec{"B1", Role::Leader, {}, 200, 60, 0, {}},
                   AgentSpec{"B2", Role::Sbc, {"B1"}, 182.7, 70, 0, {}}};
  s.formations.push_back(second);
  Frame f = planning_frame(s);
  for (const auto& a : s.formations[1].agents) {
    AgentFrame af;
    af.p = Vec2(a.x, a.y);
    f.agents.push_back(af);
  }
  f.planners.resize(2);
  f.planners[1] = f.planners[0];
  Frame other = f;
  other.planners[1].step = TableStep::GoToDestination;
  const cv::Size size(1280, 720);
  const cv::Mat a = render(s, size, RenderOptions{}, f),
                b = render(s, size, RenderOptions{}, other);
  EXPECT_GT(differing(a, b, cv::Rect(0, 0, 400, 220)), 50);  // the HUD's second step line
  EXPECT_EQ(differing(a, b, cv::Rect(400, 0, 880, 720)), 0);
}

TEST(Title, AWideSceneGoesBelowTheHudNotUnderIt) {
  Scene wide = open_scene();
  wide.bounds = Bounds{0, 0, 400, 100};
  Renderer r(wide, cv::Size(1280, 720), builtin_theme());
  const cv::Mat img = render(wide, cv::Size(1280, 720), RenderOptions{}, planning_frame(wide));
  // The scene starts below the HUD's box.
  const double scene_top = r.camera().to_pixel({0, 100}).y;
  int hud_bottom = 0;
  for (int y = 0; y < 300; ++y)
    if (img.at<cv::Vec3b>(y, 12)[0] >= 250)  // the HUD's white over the paper's B of 242
      hud_bottom = y;
  EXPECT_GT(hud_bottom, 50);
  EXPECT_GT(scene_top, hud_bottom);
  RenderOptions no_hud;
  no_hud.hud = false;
  r.set_options(no_hud);
  EXPECT_LT(r.camera().to_pixel({0, 100}).y, scene_top);  // centred again
}
