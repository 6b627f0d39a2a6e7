#include "formsim/ui/plot.hpp"

#include "plot_scene.hpp"

#include "formsim/io/atomic_file.hpp"
#include "formsim/scene/formations.hpp"
#include "formsim/scene/obstacle_motion.hpp"
#include "formsim/ui/camera.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

namespace formsim::ui {

using namespace plot_detail;

// ------------------------------------------------------------ run figure

cv::Mat plot_run(const Scene& scene, const RunRecord& run, const Metrics* metrics,
                 const Theme& theme, cv::Size size) {
  const Style st(theme, size.width / 1400.0);
  cv::Mat img(size, CV_8UC3, st.background);
  const int W = size.width, H = size.height;
  auto P = [&](double v) { return static_cast<int>(std::lround(st.px(v))); };

  // Title.
  text(img, planner_title(scene, run.label, metrics), {P(90), P(40)}, st.title_font(), st.ink,
       st.title_thick());

  // Trajectory panel: the top 56 % of the figure.
  const int traj_bottom = static_cast<int>(H * 0.56);
  const cv::Rect traj_box(P(95), P(78), W - P(95) - P(30), traj_bottom - P(78) - P(120));
  const auto [xr, yr] = trajectory_ranges(scene, {&run});
  const Axes ax = Axes::equal(traj_box, xr, yr);
  draw_scene(img, ax, scene, theme, st);
  const auto snaps = pick_snapshots(run);
  for (const auto* s : snaps) draw_snapshot(img, ax, scene, *s, theme, st, false);
  for (std::size_t i = 0; i < run.paths.size(); ++i)
    draw_path(img, ax, run.paths[i], theme.agent_color(scene, i).bgr(), thick(st.px(2)));
  for (const auto* s : snaps) draw_snapshot(img, ax, scene, *s, theme, st, true);
  draw_contacts(img, ax, run.contacts, st);
  ax.draw_frame(img, st, "x (scene units, 0.1 m)", "y (scene units)", "", {}, false);

  std::vector<LegendEntry> legend;
  const std::vector<AgentSpec> agents = all_agents(scene);
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const bool leader = agents[i].role == Role::Leader;
    std::string l = agents[i].id;
    l += leader ? " path (leader)" : " path";
    legend.push_back({l, theme.agent_color(scene, i).bgr(), LegendEntry::Kind::Line});
  }
  legend.push_back(
      {"formation snapshot", theme.agent_color(0, true).bgr(), LegendEntry::Kind::Disk});
  legend.push_back({"free region at snapshot", theme.free_region.bgr(), LegendEntry::Kind::Fill,
                    std::max(0.18, theme.free_region.alpha())});
  legend.push_back({"obstacle", theme.obstacle.bgr(), LegendEntry::Kind::Fill, 1.0});
  if (std::any_of(run.snapshots.begin(), run.snapshots.end(),
                  [](const PlotSnapshot& s) { return !s.commanded_slots.empty(); }))
    legend.push_back(
        {"reshaped slots (ring)", theme.agent_color(0, true).bgr(), LegendEntry::Kind::Line});
  if (max_obstacle_speed(scene) > 0)
    legend.push_back(
        {"moving obstacle", theme.moving_obstacle.bgr(), LegendEntry::Kind::Fill, 0.75});
  legend.push_back({"goal", theme.goal.bgr(), LegendEntry::Kind::Line});
  {
    char buf[64];
    std::snprintf(buf, sizeof buf, "contact (%zu)", run.contacts.size());
    legend.push_back({buf, st.marker, LegendEntry::Kind::Cross});
  }
  draw_legend(img, legend, {ax.area().x, ax.area().y + ax.area().height + P(72)},
              W - ax.area().x - P(30), st);

  // Time series, 2 x 2.
  std::vector<double> t, ferr, clr, v, w;
  for (const auto& s : run.samples) {
    t.push_back(s.t);
    ferr.push_back(s.formation_error);
    clr.push_back(std::isfinite(s.min_clearance) && s.min_clearance < 1e6 ? s.min_clearance : NAN);
    v.push_back(s.leader_speed);
    w.push_back(s.leader_turn_rate * 180 / M_PI);
  }
  const Range tr{0, std::max(1.0, run.end_time)};
  const int left = P(95), right = W - P(30), mid_gap = P(110);
  const int cw = (right - left - mid_gap) / 2;
  const int top = traj_bottom + P(40);
  const int row_gap = P(120);
  const int ch = (H - top - P(75) - row_gap) / 2;
  const cv::Rect cells[4] = {{left, top, cw, ch},
                             {left + cw + mid_gap, top, cw, ch},
                             {left, top + ch + row_gap, cw, ch},
                             {left + cw + mid_gap, top + ch + row_gap, cw, ch}};
  const double eps = scene.formations.front().formation.epsilon;
  // Room above the data for the legend box.
  auto headroom = [](Range r) {
    r.hi += 0.3 * r.span();
    return r;
  };
  auto contact_ticks = [&](const Axes& a) {
    cv::Mat roi = img(a.area());
    for (const auto& c : run.contacts) {
      const cv::Point2d p = a.local(c.t, a.yr().lo);
      cv::drawMarker(roi, cv::Point(static_cast<int>(p.x), static_cast<int>(p.y - st.px(8))),
                     st.marker, cv::MARKER_TILTED_CROSS, P(11), thick(st.px(2)), cv::LINE_AA);
    }
  };
  const cv::Scalar leader_c = theme.agent_color(0, true).bgr();
  const cv::Scalar blue = theme.series_color(0).bgr();
  {
    const Axes a(cells[0], tr, headroom(data_range(ferr, true)));
    a.draw_frame(img, st, "time (s)", "error / d", "formation error (max over pairs)");
    a.vline(img, scene.formations.front().formation.settle_time, st.muted, 1, true);
    a.line(img, t, ferr, blue, thick(st.px(2)));
    contact_ticks(a);
    draw_legend(img,
                {{"|l - l_d| / d", blue, LegendEntry::Kind::Line},
                 {"settle time", st.muted, LegendEntry::Kind::Dashed}},
                {a.area().x + a.area().width - P(300), a.area().y + P(8)}, P(292), st);
  }
  {
    std::vector<double> with_eps = clr;
    with_eps.push_back(eps);
    with_eps.push_back(0);
    const Axes a(cells[1], tr, headroom(data_range(with_eps, true)));
    a.draw_frame(img, st, "time (s)", "clearance (units)", "minimum clearance");
    a.hline(img, eps, st.marker, thick(st.px(1.6)), true);
    a.hline(img, 0, st.ink, 1, false);
    a.line(img, t, clr, blue, thick(st.px(2)));
    contact_ticks(a);
    char buf[64];
    std::snprintf(buf, sizeof buf, "epsilon = %g", eps);
    draw_legend(img,
                {{"min clearance", blue, LegendEntry::Kind::Line},
                 {buf, st.marker, LegendEntry::Kind::Dashed}},
                {a.area().x + a.area().width - P(300), a.area().y + P(8)}, P(292), st);
  }
  {
    std::vector<double> vr = v;
    vr.push_back(scene.formations.front().leader.speed);
    const Axes a(cells[2], tr, data_range(vr, true));
    a.draw_frame(img, st, "time (s)", "speed (units/s)", "leader speed v1 (commanded)");
    a.line(img, t, v, leader_c, thick(st.px(2)));
  }
  {
    const Axes a(cells[3], tr, data_range(w, false));
    a.draw_frame(img, st, "time (s)", "turn rate (deg/s)", "leader turn rate w1 (commanded)");
    a.hline(img, 0, st.muted, 1, false);
    a.line(img, t, w, leader_c, thick(st.px(2)));
  }
  return img;
}

// -------------------------------------------------------- compare figure

cv::Mat plot_compare(const Scene& scene, const std::vector<RunRecord>& runs,
                     const std::vector<Metrics>& metrics, const Theme& theme, cv::Size size) {
  const Style st(theme, size.width / 1400.0);
  cv::Mat img(size, CV_8UC3, st.background);
  const int W = size.width, H = size.height;
  auto P = [&](double v) { return static_cast<int>(std::lround(st.px(v))); };

  std::string title = scene.name.empty() ? std::string("scene") : scene.name;
  title += "  |  leader paths by planner";
  text(img, title, {P(90), P(40)}, st.title_font(), st.ink, st.title_thick());

  const int traj_bottom = static_cast<int>(H * 0.66);
  const cv::Rect traj_box(P(95), P(78), W - P(95) - P(30), traj_bottom - P(78) - P(120));
  std::vector<const RunRecord*> ptrs;
  for (const auto& r : runs) ptrs.push_back(&r);
  const auto [xr, yr] = trajectory_ranges(scene, ptrs);
  const Axes ax = Axes::equal(traj_box, xr, yr);
  draw_scene(img, ax, scene, theme, st);
  std::vector<LegendEntry> legend;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto& r = runs[k];
    const cv::Scalar c = theme.series_color(k).bgr();
    if (!r.paths.empty()) draw_path(img, ax, r.paths[0], c, thick(st.px(2.6)), k % 2 == 1);
    // The final formation, in the planner's colour.
    if (!r.snapshots.empty()) {
      cv::Mat roi = img(ax.area());
      const double rad =
          std::max(st.px(3), ax.scale_x() * scene.formations.front().formation.agent_radius);
      for (const auto& a : r.snapshots.back().agents) {
        cv::circle(roi, fx(ax.local(a.p)), static_cast<int>(std::lround(rad * kOne)), c, cv::FILLED,
                   cv::LINE_AA, kShift);
        cv::circle(roi, fx(ax.local(a.p)), static_cast<int>(std::lround(rad * kOne)), st.ink, 1,
                   cv::LINE_AA, kShift);
      }
    }
    std::string l = r.label;
    l += " leader";
    legend.push_back({l, c, k % 2 == 1 ? LegendEntry::Kind::Dashed : LegendEntry::Kind::Line});
  }
  std::size_t total_contacts = 0;
  for (const auto& r : runs) {
    draw_contacts(img, ax, r.contacts, st);
    total_contacts += r.contacts.size();
  }
  ax.draw_frame(img, st, "x (scene units, 0.1 m)", "y (scene units)", "", {}, false);
  legend.push_back({"final formation", st.muted, LegendEntry::Kind::Disk});
  legend.push_back({"obstacle", theme.obstacle.bgr(), LegendEntry::Kind::Fill, 1.0});
  if (max_obstacle_speed(scene) > 0)
    legend.push_back(
        {"moving obstacle", theme.moving_obstacle.bgr(), LegendEntry::Kind::Fill, 0.75});
  {
    char buf[64];
    std::snprintf(buf, sizeof buf, "contact (%zu, any planner)", total_contacts);
    legend.push_back({buf, st.marker, LegendEntry::Kind::Cross});
  }
  draw_legend(img, legend, {ax.area().x, ax.area().y + ax.area().height + P(72)},
              W - ax.area().x - P(30), st);

  // Metric bars.
  struct Bar {
    const char* title;
    std::vector<double> values;
  };
  std::vector<Bar> bars = {{"contacts", {}},
                           {"time to goal (s)", {}},
                           {"path length", {}},
                           {"min clearance", {}},
                           {"formation error rms", {}}};
  for (const auto& m : metrics) {
    bars[0].values.push_back(m.contacts);
    bars[1].values.push_back(m.time_to_goal ? *m.time_to_goal : NAN);
    bars[2].values.push_back(m.path_length);
    bars[3].values.push_back(m.min_clearance);
    bars[4].values.push_back(m.formation_error_rms);
  }
  const int n = static_cast<int>(bars.size());
  const int left = P(80), right = W - P(20), gap = P(75);
  const int bw = (right - left - (n - 1) * gap) / n;
  const int top = traj_bottom + P(55);
  const int bh = H - top - P(60);
  std::vector<std::pair<double, std::string>> xt;
  for (std::size_t k = 0; k < metrics.size(); ++k)
    xt.emplace_back(double(k), k < runs.size() ? runs[k].label : metrics[k].planner);
  for (int b = 0; b < n; ++b) {
    std::vector<double> vals = bars[b].values;
    const Range yr2 = data_range(vals, true, 0.18);
    const Axes a(cv::Rect(left + b * (bw + gap), top, bw, bh),
                 {-0.6, static_cast<double>(std::max<std::size_t>(1, metrics.size())) - 0.4}, yr2);
    a.draw_frame(img, st, "", "", bars[b].title, xt);
    cv::Mat roi = img(a.area());
    const double half = 0.32;
    for (std::size_t k = 0; k < vals.size(); ++k) {
      const double x = static_cast<double>(k);
      if (!std::isfinite(vals[k])) {
        const cv::Point2d p = a.local(x, yr2.lo + 0.08 * yr2.span());
        text(roi, "n/a", {static_cast<int>(p.x), static_cast<int>(p.y)}, st.tick_font(), st.muted,
             st.text_thick(), Align::Center);
        continue;
      }
      const cv::Point2d p0 = a.local(x - half, std::max(yr2.lo, 0.0));
      const cv::Point2d p1 = a.local(x + half, vals[k]);
      cv::rectangle(roi, fx(p0), fx(p1), theme.series_color(k).bgr(), cv::FILLED, cv::LINE_AA,
                    kShift);
      const bool whole = std::abs(vals[k] - std::round(vals[k])) < 1e-9;
      const std::string s = (whole || std::abs(vals[k]) >= 100) ? fmt("%.0f", vals[k])
                            : std::abs(vals[k]) >= 10           ? fmt("%.1f", vals[k])
                                                                : fmt("%.3g", vals[k]);
      const double ytext = std::min(p0.y, p1.y) - st.px(6);
      text(roi, s,
           {static_cast<int>(p1.x - (p1.x - p0.x) / 2),
            static_cast<int>(std::max(ytext, st.px(14)))},
           st.tick_font(), st.ink, st.text_thick(), Align::Center);
    }
  }
  return img;
}

// ------------------------------------------------------------ line charts

void draw_chart(cv::Mat& img, cv::Rect area, const Chart& chart, const Theme& theme) {
  const Style st(theme, img.cols / 1200.0);
  auto P = [&](double v) { return static_cast<int>(std::lround(st.px(v))); };
  std::vector<double> xs, ys;
  for (const auto& s : chart.series) {
    xs.insert(xs.end(), s.x.begin(), s.x.end());
    ys.insert(ys.end(), s.y.begin(), s.y.end());
  }
  for (const auto& [x, note] : chart.vlines) xs.push_back(x);
  Range xr = data_range(xs, false, 0.04);
  for (const auto& [x, l] : chart.xticks) {
    xr.lo = std::min(xr.lo, x - 0.5);
    xr.hi = std::max(xr.hi, x + 0.5);
  }
  const Range yr = data_range(ys, chart.y_from_zero, 0.1);
  bool labelled = false;
  for (const auto& s : chart.series) labelled = labelled || !s.label.empty();
  const int legend_w = labelled ? P(275) : 0;  // the legend sits right of the axes
  const cv::Rect plot(area.x + P(95), area.y + P(40), area.width - P(95) - P(20) - legend_w,
                      area.height - P(40) - P(80));
  const Axes a(plot, xr, yr);
  a.draw_frame(img, st, chart.xlabel, chart.ylabel, chart.title, chart.xticks);
  for (const auto& [x, note] : chart.vlines) {
    a.vline(img, x, st.marker, thick(st.px(1.6)), true);
    const cv::Point2d p = a.px(x, yr.hi);
    text(img, note, {static_cast<int>(p.x + st.px(6)), static_cast<int>(p.y + st.px(20))},
         st.tick_font(), st.marker, st.text_thick());
  }
  std::vector<LegendEntry> legend;
  for (const auto& s : chart.series) {
    a.line(img, s.x, s.y, s.color, thick(st.px(2.2)), s.dashed);
    if (s.markers) {
      cv::Mat roi = img(a.area());
      for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
        if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]))
          cv::circle(roi, fx(a.local(s.x[i], s.y[i])), static_cast<int>(st.px(4) * kOne), s.color,
                     cv::FILLED, cv::LINE_AA, kShift);
    }
    if (!s.label.empty())
      legend.push_back(
          {s.label, s.color, s.dashed ? LegendEntry::Kind::Dashed : LegendEntry::Kind::Marker});
  }
  if (legend.size() > 12) legend.resize(12);
  draw_legend(img, legend, {plot.x + plot.width + P(12), plot.y}, legend_w - P(12), st, false);
}

cv::Mat plot_charts(const std::string& title, const std::vector<Chart>& charts, const Theme& theme,
                    cv::Size size) {
  const Style st(theme, size.width / 1200.0);
  cv::Mat img(size, CV_8UC3, st.background);
  text(img, title, {static_cast<int>(st.px(95)), static_cast<int>(st.px(38))}, st.title_font(),
       st.ink, st.title_thick());
  if (charts.empty()) return img;
  const int top = static_cast<int>(st.px(55));
  const int h = (size.height - top) / static_cast<int>(charts.size());
  for (std::size_t i = 0; i < charts.size(); ++i)
    draw_chart(img, cv::Rect(0, top + static_cast<int>(i) * h, size.width, h), charts[i], theme);
  return img;
}

}  // namespace formsim::ui
