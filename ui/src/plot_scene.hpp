// The plots' scene drawing (plot.cpp): obstacles, moving obstacles' paths,
// formation snapshots, paths and contacts on a figure's axes. Internal to
// formsim_ui.
#pragma once

#include "plot_toolkit.hpp"

#include "formsim/scene/formations.hpp"
#include "formsim/scene/obstacle_motion.hpp"
#include "formsim/ui/camera.hpp"
#include "formsim/ui/plot.hpp"
#include "formsim/ui/theme.hpp"

#include <map>

namespace formsim::ui::plot_detail {

// ------------------------------------------------------- scene drawing

// The plot's axes as the view obstacle_shape maps through: world points to
// pixels of the axes' area, lengths at its (equal) scale.
struct AxesView {
  const Axes& ax;
  cv::Point2d to_pixel(const Vec2& p) const { return ax.local(p); }
  double to_pixels(double length) const { return ax.scale_x() * length; }
};

inline ObstacleShape obstacle_shape(const Axes& ax, const Obstacle& o) {
  return render_detail::obstacle_shape(o, AxesView{ax});
}

inline std::vector<cv::Point> to_fx(const Axes& ax, const std::vector<Vec2>& pts) {
  std::vector<cv::Point> out;
  out.reserve(pts.size());
  for (const auto& p : pts) out.push_back(fx(ax.local(p)));
  return out;
}

// The region a trajectory figure shows: the scene's bounds, widened to hold
// every path point.
inline std::pair<Range, Range> trajectory_ranges(const Scene& scene,
                                                 const std::vector<const RunRecord*>& runs) {
  const WorldRect v = scene_view_rect(scene);
  double x0 = v.xmin, x1 = v.xmax, y0 = v.ymin, y1 = v.ymax;
  for (const RunRecord* r : runs)
    for (const auto& path : r->paths)
      for (const auto& p : path) {
        x0 = std::min(x0, p.x() - 3);
        x1 = std::max(x1, p.x() + 3);
        y0 = std::min(y0, p.y() - 3);
        y1 = std::max(y1, p.y() + 3);
      }
  return {{x0, x1}, {y0, y1}};
}

// The way a moving obstacle's reference point goes: its waypoint path, or
// for a constant velocity the line it covers in `duration`.
inline void draw_motion_path(cv::Mat& roi, const Axes& ax, const Obstacle& o, double duration,
                             const Theme& th, const Style& st) {
  std::vector<Vec2> path = motion_path(o);
  if (path.empty())
    path = {obstacle_reference(o), obstacle_reference(o) + motion_offset(o, duration)};
  cv::polylines(roi, std::vector<std::vector<cv::Point>>{to_fx(ax, path)}, false,
                th.motion_path.bgr(), thick(st.px(1.5)), cv::LINE_AA, kShift);
}

inline void draw_scene(cv::Mat& img, const Axes& ax, const Scene& scene, const Theme& th,
                       const Style& st) {
  cv::Mat roi = img(ax.area());
  roi.setTo(th.background.bgr());
  if (scene.bounds) {
    const auto& b = *scene.bounds;
    const cv::Point2d p0 = ax.local(b.xmin, b.ymax), p1 = ax.local(b.xmax, b.ymin);
    cv::rectangle(roi, fx(p0), fx(p1), th.bounds.bgr(), thick(st.px(2.5)), cv::LINE_AA, kShift);
  }
  for (const auto& o : scene.obstacles) {
    if (o.motion) {
      // A moving obstacle: its path, and its start drawn faintly;
      // the snapshots show where it was.
      draw_motion_path(roi, ax, o, scene.time.duration, th, st);
      fill_blend(roi, obstacle_shape(ax, o), th.moving_obstacle.bgr(), 0.3);
      continue;
    }
    render_detail::draw_obstacle_shape(roi, obstacle_shape(ax, o), th.obstacle.bgr(),
                                       th.obstacle_edge.bgr(), thick(st.px(1)));
  }
  // The goals: a ring of the goal tolerance and a filled centre.
  for (const FormationEntry& e : scene.formations) {
    const LeaderSpec& L = e.leader;
    const cv::Point2d g = ax.local(L.goal);
    const double gr = std::max(st.px(5), ax.scale_x() * L.goal_tolerance);
    cv::circle(roi, fx(g), static_cast<int>(std::lround(gr * kOne)), th.goal.bgr(), thick(st.px(2)),
               cv::LINE_AA, kShift);
    cv::drawMarker(roi, cv::Point(static_cast<int>(g.x), static_cast<int>(g.y)), th.goal.bgr(),
                   cv::MARKER_STAR, static_cast<int>(st.px(16)), thick(st.px(2)), cv::LINE_AA);
  }
}

inline std::vector<std::vector<int>> leader_indices(const Scene& scene) {
  const std::vector<AgentSpec> agents = all_agents(scene);
  std::map<std::string, int> index;
  for (std::size_t i = 0; i < agents.size(); ++i) index[agents[i].id] = static_cast<int>(i);
  std::vector<std::vector<int>> out(agents.size());
  for (std::size_t i = 0; i < agents.size(); ++i)
    for (const auto& id : agents[i].leaders)
      if (auto it = index.find(id); it != index.end()) out[i].push_back(it->second);
  return out;
}

inline void draw_snapshot(cv::Mat& img, const Axes& ax, const Scene& scene, const PlotSnapshot& s,
                          const Theme& th, const Style& st, bool label) {
  cv::Mat roi = img(ax.area());
  if (s.free_region.size() >= 3) {
    const auto pts = to_fx(ax, s.free_region);
    fill_blend(roi, pts, th.free_region.bgr(), std::max(0.18, th.free_region.alpha()));
    cv::polylines(roi, std::vector<std::vector<cv::Point>>{pts}, true, th.swept_region.bgr(),
                  thick(st.px(1)), cv::LINE_AA, kShift);
  }
  // The other formations' free regions, in their leaders' colours.
  for (std::size_t k = 0; k < s.other_free_regions.size() && k + 1 < scene.formations.size(); ++k) {
    if (s.other_free_regions[k].size() < 3) continue;
    const auto pts = to_fx(ax, s.other_free_regions[k]);
    const cv::Scalar c = th.agent_color(scene, first_agent(scene, k + 1)).bgr();
    fill_blend(roi, pts, c, std::max(0.18, th.free_region.alpha()));
    cv::polylines(roi, std::vector<std::vector<cv::Point>>{pts}, true, c, thick(st.px(1)),
                  cv::LINE_AA, kShift);
  }
  for (const ObstacleShift& m : s.obstacle_shifts) {
    if (m.obstacle < 0 || static_cast<std::size_t>(m.obstacle) >= scene.obstacles.size()) continue;
    const ObstacleShape shape = obstacle_shape(
        ax, translated(scene.obstacles[static_cast<std::size_t>(m.obstacle)], m.offset));
    fill_blend(roi, shape, th.moving_obstacle.bgr(), 0.75);
    render_detail::outline_obstacle(roi, shape, th.obstacle_edge.bgr(), thick(st.px(1)));
  }
  const auto leaders = leader_indices(scene);
  for (std::size_t i = 0; i < s.agents.size() && i < leaders.size(); ++i)
    for (int j : leaders[i])
      if (j >= 0 && static_cast<std::size_t>(j) < s.agents.size())
        cv::line(roi, fx(ax.local(s.agents[i].p)), fx(ax.local(s.agents[j].p)),
                 th.formation_edge.bgr(), thick(st.px(1.2)), cv::LINE_AA, kShift);
  const double r =
      std::max(st.px(3), ax.scale_x() * scene.formations.front().formation.agent_radius);
  // The commanded (reshaped) slots, as rings the agents are steered into.
  for (std::size_t i = 0; i < s.commanded_slots.size(); ++i)
    cv::circle(roi, fx(ax.local(s.commanded_slots[i])), static_cast<int>(std::lround(r * kOne)),
               th.agent_color(scene, i).bgr(), thick(st.px(1.2)), cv::LINE_AA, kShift);
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    const cv::Point2d c = ax.local(s.agents[i].p);
    cv::circle(roi, fx(c), static_cast<int>(std::lround(r * kOne)), th.agent_color(scene, i).bgr(),
               cv::FILLED, cv::LINE_AA, kShift);
    cv::circle(roi, fx(c), static_cast<int>(std::lround(r * kOne)), th.agent_outline.bgr(), 1,
               cv::LINE_AA, kShift);
    const cv::Point2d h =
        c + cv::Point2d(std::cos(s.agents[i].theta), -std::sin(s.agents[i].theta)) * r;
    cv::line(roi, fx(c), fx(h), th.heading.bgr(), thick(st.px(1.5)), cv::LINE_AA, kShift);
  }
  if (label && !s.agents.empty()) {
    const cv::Point2d c = ax.local(s.agents[0].p);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%gs", std::round(s.t * 10) / 10);
    const double f = st.tick_font() * 0.9;
    text(roi, buf,
         cv::Point(static_cast<int>(c.x + r + st.px(3)), static_cast<int>(c.y - r - st.px(3))), f,
         st.background, st.text_thick() + thick(st.px(2.5)));
    text(roi, buf,
         cv::Point(static_cast<int>(c.x + r + st.px(3)), static_cast<int>(c.y - r - st.px(3))), f,
         st.ink, st.text_thick());
  }
}

inline void draw_path(cv::Mat& img, const Axes& ax, const std::vector<Vec2>& path,
                      const cv::Scalar& c, int thick, bool dashed = false) {
  std::vector<double> xs, ys;
  xs.reserve(path.size());
  ys.reserve(path.size());
  for (const auto& p : path) {
    xs.push_back(p.x());
    ys.push_back(p.y());
  }
  ax.line(img, xs, ys, c, thick, dashed);
}

inline void draw_contacts(cv::Mat& img, const Axes& ax, const std::vector<PlotContact>& contacts,
                          const Style& st) {
  cv::Mat roi = img(ax.area());
  for (const auto& c : contacts) {
    const cv::Point2d p = ax.local(c.point);
    cv::drawMarker(
        roi, cv::Point(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))),
        st.marker, cv::MARKER_TILTED_CROSS, static_cast<int>(st.px(14)), thick(st.px(2.4)),
        cv::LINE_AA);
  }
}

// Snapshot times: a round interval that gives at most about ten of them.
inline std::vector<const PlotSnapshot*> pick_snapshots(const RunRecord& run) {
  std::vector<const PlotSnapshot*> out;
  if (run.snapshots.empty()) return out;
  const double T = std::max(run.end_time, 1e-9);
  double every = 1;
  for (double c : {1.0, 2.0, 5.0, 10.0, 15.0, 20.0, 30.0, 60.0, 120.0, 300.0, 600.0}) {
    every = c;
    if (T / c <= 10.5) break;
  }
  double next = 0;
  for (const auto& s : run.snapshots)
    if (s.t + 1e-6 >= next) {
      out.push_back(&s);
      next = (std::floor(s.t / every + 1e-6) + 1) * every;
    }
  // The final state always, unless it crowds the one before.
  const PlotSnapshot* last = &run.snapshots.back();
  if (out.back() != last) {
    if (last->t - out.back()->t < 0.4 * every)
      out.back() = last;
    else
      out.push_back(last);
  }
  return out;
}

inline std::string planner_title(const Scene& scene, const std::string& planner, const Metrics* m) {
  std::string t = scene.name.empty() ? std::string("scene") : scene.name;
  t += "  |  planner ";
  t += planner;
  if (m) {
    char buf[160];
    if (m->time_to_goal)
      std::snprintf(buf, sizeof buf, "  |  contacts %d  |  goal reached at %.1f s", m->contacts,
                    *m->time_to_goal);
    else
      std::snprintf(buf, sizeof buf, "  |  contacts %d  |  goal %s (%.1f s)", m->contacts,
                    m->outcome == "unreachable" ? "unreachable" : "not reached", m->sim_time);
    t += buf;
  }
  return t;
}

}  // namespace formsim::ui::plot_detail
