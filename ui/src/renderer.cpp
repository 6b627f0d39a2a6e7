#include "formsim/ui/renderer.hpp"

#include "formsim/scene/obstacle_motion.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace formsim::ui {

namespace {

constexpr int kShift = 4;  // sub-pixel bits for OpenCV drawing
constexpr double kOne = 1 << kShift;

cv::Point fx(const cv::Point2d& p) {
  return {static_cast<int>(std::lround(p.x * kOne)), static_cast<int>(std::lround(p.y * kOne))};
}

int thick(double w) { return std::max(1, static_cast<int>(std::lround(w))); }

std::vector<cv::Point> to_fx(const Camera& cam, const std::vector<Vec2>& pts) {
  std::vector<cv::Point> out;
  out.reserve(pts.size());
  for (const auto& p : pts) out.push_back(fx(cam.to_pixel(p)));
  return out;
}

// Fills a polygon with `color` at its alpha, blending only its bounding box.
void blend_fill(cv::Mat& img, const std::vector<cv::Point>& fxpts, const Color& color) {
  if (fxpts.size() < 3 || color.a == 0) return;
  cv::Rect box = cv::boundingRect(fxpts);
  box = cv::Rect(box.x >> kShift, box.y >> kShift, (box.width >> kShift) + 2,
                 (box.height >> kShift) + 2) &
        cv::Rect(0, 0, img.cols, img.rows);
  if (box.empty()) return;
  if (color.a == 255) {
    cv::fillPoly(img, std::vector<std::vector<cv::Point>>{fxpts}, color.bgr(), cv::LINE_AA,
                 kShift);
    return;
  }
  cv::Mat roi = img(box);
  cv::Mat layer = roi.clone();
  std::vector<cv::Point> local = fxpts;
  const cv::Point off(box.x * static_cast<int>(kOne), box.y * static_cast<int>(kOne));
  for (auto& p : local) p -= off;
  cv::fillPoly(layer, std::vector<std::vector<cv::Point>>{local}, color.bgr(), cv::LINE_AA,
               kShift);
  cv::addWeighted(layer, color.alpha(), roi, 1.0 - color.alpha(), 0.0, roi);
}

// Draws with `draw` on a copy of the region and blends it in at `alpha`.
template <class F>
void blend_draw(cv::Mat& img, cv::Rect box, double alpha, F&& draw) {
  box &= cv::Rect(0, 0, img.cols, img.rows);
  if (box.empty()) return;
  if (alpha >= 1.0) {
    draw(img);
    return;
  }
  cv::Mat roi = img(box);
  cv::Mat saved = roi.clone();
  draw(img);
  cv::addWeighted(roi, alpha, saved, 1.0 - alpha, 0.0, roi);
}

std::vector<Vec2> obstacle_outline(const Obstacle& o) {
  std::vector<Vec2> pts;
  if (o.kind == Obstacle::Kind::Box) {
    const double a = o.angle_deg * M_PI / 180.0;
    const Vec2 ux(std::cos(a), std::sin(a));
    const Vec2 uy(-std::sin(a), std::cos(a));
    const double hx = 0.5 * o.size.x(), hy = 0.5 * o.size.y();
    pts = {o.center - hx * ux - hy * uy, o.center + hx * ux - hy * uy,
           o.center + hx * ux + hy * uy, o.center - hx * ux + hy * uy};
  } else if (o.kind == Obstacle::Kind::Polygon) {
    pts = o.points;
  }
  return pts;
}

void arrow(cv::Mat& img, const cv::Point2d& from, const cv::Point2d& to, const cv::Scalar& c,
           int thickness) {
  const double len = std::hypot(to.x - from.x, to.y - from.y);
  if (len < 1) return;
  cv::arrowedLine(img, fx(from), fx(to), c, thickness, cv::LINE_AA, kShift,
                  std::min(0.35, 10.0 / len));
}

}  // namespace

Renderer::Renderer(const Scene& scene, cv::Size size, const Theme& theme)
    : size_(size), theme_(theme) {
  set_scene(scene);
}

void Renderer::set_scene(const Scene& scene) {
  scene_ = scene;
  planner_name_ = scene.leader.planner;
  std::map<std::string, int> index;
  for (std::size_t i = 0; i < scene_.agents.size(); ++i)
    index[scene_.agents[i].id] = static_cast<int>(i);
  leader_index_.assign(scene_.agents.size(), {});
  for (std::size_t i = 0; i < scene_.agents.size(); ++i)
    for (const auto& id : scene_.agents[i].leaders)
      if (auto it = index.find(id); it != index.end()) leader_index_[i].push_back(it->second);
  camera_ = Camera::fit(scene_, size_, theme_.margin_px);
  background_valid_ = false;
  trails_.assign(scene_.agents.size(), {});
  if (trails_.size() != scene_.agents.size()) reset();
}

void Renderer::set_camera(const Camera& camera) {
  if (camera != camera_ || camera.image_size() != size_) {
    camera_ = camera;
    size_ = camera.image_size();
    background_valid_ = false;
  }
}

void Renderer::reset() {
  trails_.assign(scene_.agents.size(), {});
  contacts_.clear();
  last_step_.reset();
  last_time_ = -1;
}

double Renderer::px(double width_at_720) const {
  return width_at_720 * std::max(0.5, size_.height / 720.0);
}

void Renderer::accumulate(const Frame& frame) {
  if (last_step_ && *last_step_ == frame.step && frame.time == last_time_) return;
  if (frame.time < last_time_) reset();  // a new run
  last_step_ = frame.step;
  last_time_ = frame.time;
  if (trails_.size() != frame.agents.size()) trails_.assign(frame.agents.size(), {});
  // Keep a trail point every half pixel of motion, at least.
  const double spacing = 0.5 / std::max(camera_.scale(), 1e-9);
  for (std::size_t i = 0; i < frame.agents.size(); ++i) {
    auto& trail = trails_[i];
    const Vec2& p = frame.agents[i].p;
    if (!p.allFinite()) continue;
    if (trail.empty() || (p - trail.back()).norm() >= spacing) trail.push_back(p);
  }
  for (const auto& c : frame.new_contacts) contacts_.push_back(c.point);
}

void Renderer::ensure_background() {
  if (background_valid_ && background_.size() == size_) return;
  background_.create(size_, CV_8UC3);
  draw_background(background_);
  background_valid_ = true;
}

void Renderer::draw_background(cv::Mat& img) const {
  img.setTo(theme_.background.bgr());
  const WorldRect& v = camera_.view();
  // Grid, clipped to the view.
  if (theme_.grid_spacing > 0 && camera_.to_pixels(theme_.grid_spacing) >= 8) {
    const double g = theme_.grid_spacing;
    const cv::Scalar c = theme_.grid.bgr();
    for (double x = std::ceil(v.xmin / g) * g; x <= v.xmax + 1e-9; x += g)
      cv::line(img, fx(camera_.to_pixel({x, v.ymin})), fx(camera_.to_pixel({x, v.ymax})), c, 1,
               cv::LINE_AA, kShift);
    for (double y = std::ceil(v.ymin / g) * g; y <= v.ymax + 1e-9; y += g)
      cv::line(img, fx(camera_.to_pixel({v.xmin, y})), fx(camera_.to_pixel({v.xmax, y})), c, 1,
               cv::LINE_AA, kShift);
  }
  if (scene_.bounds) {
    const auto& b = *scene_.bounds;
    cv::rectangle(img, fx(camera_.to_pixel({b.xmin, b.ymax})),
                  fx(camera_.to_pixel({b.xmax, b.ymin})), theme_.bounds.bgr(),
                  thick(px(theme_.bounds_width)), cv::LINE_AA, kShift);
  }
  // Static obstacles only: moving ones are drawn on every frame (draw_moving),
  // over their paths drawn here.
  for (const auto& o : scene_.obstacles)
    if (o.motion) draw_motion_path(o, img);
  for (const auto& o : scene_.obstacles)
    if (!o.motion) draw_obstacle(o, theme_.obstacle, img);
}

void Renderer::draw_obstacle(const Obstacle& o, const Color& fill, cv::Mat& img) const {
  const int edge = thick(px(theme_.obstacle_edge_width));
  if (o.kind == Obstacle::Kind::Circle) {
    const cv::Point c = fx(camera_.to_pixel(o.center));
    const int r = static_cast<int>(std::lround(camera_.to_pixels(o.radius) * kOne));
    cv::circle(img, c, r, fill.bgr(), cv::FILLED, cv::LINE_AA, kShift);
    cv::circle(img, c, r, theme_.obstacle_edge.bgr(), edge, cv::LINE_AA, kShift);
    return;
  }
  const auto pts = to_fx(camera_, obstacle_outline(o));
  if (pts.size() < 3) return;
  const std::vector<std::vector<cv::Point>> polys{pts};
  cv::fillPoly(img, polys, fill.bgr(), cv::LINE_AA, kShift);
  cv::polylines(img, polys, true, theme_.obstacle_edge.bgr(), edge, cv::LINE_AA, kShift);
}

void Renderer::draw_motion_path(const Obstacle& o, cv::Mat& img) const {
  std::vector<Vec2> path = motion_path(o);
  if (path.empty()) {
    // A constant velocity: the line it travels over the scene's duration.
    const Vec2 from = obstacle_reference(o);
    path = {from, from + motion_offset(o, scene_.time.duration)};
  }
  const Color& c = theme_.motion_path;
  const int w = thick(px(theme_.overlay_width));
  const auto pts = to_fx(camera_, path);
  cv::Rect box = cv::boundingRect(pts);
  box = cv::Rect((box.x >> kShift) - 6, (box.y >> kShift) - 6, (box.width >> kShift) + 13,
                 (box.height >> kShift) + 13);
  blend_draw(img, box, c.alpha(), [&](cv::Mat& m) {
    cv::polylines(m, std::vector<std::vector<cv::Point>>{pts}, false, c.bgr(), w, cv::LINE_AA, kShift);
    // The waypoints as small rings: the handles the editor drags.
    const int r = static_cast<int>(std::lround(px(3.5) * kOne));
    for (std::size_t i = 1; i < pts.size(); ++i) cv::circle(m, pts[i], r, c.bgr(), w, cv::LINE_AA, kShift);
  });
}

void Renderer::draw_moving(const Frame& frame, cv::Mat& img) const {
  for (const ObstacleShift& s : frame.obstacle_shifts)
    if (s.obstacle >= 0 && static_cast<std::size_t>(s.obstacle) < scene_.obstacles.size())
      draw_obstacle(translated(scene_.obstacles[static_cast<std::size_t>(s.obstacle)], s.offset),
                    theme_.moving_obstacle, img);
}

void Renderer::draw_planner(const PlannerView& view, const Frame& frame, cv::Mat& img) const {
  if (!view.free_region.empty()) blend_fill(img, to_fx(camera_, view.free_region), theme_.free_region);
  if (view.swept_region.size() >= 2) {
    const auto pts = to_fx(camera_, view.swept_region);
    const Color& c = theme_.swept_region;
    cv::Rect box = cv::boundingRect(pts);
    box = cv::Rect((box.x >> kShift) - 4, (box.y >> kShift) - 4, (box.width >> kShift) + 9,
                   (box.height >> kShift) + 9);
    blend_draw(img, box, c.alpha(), [&](cv::Mat& m) {
      cv::polylines(m, std::vector<std::vector<cv::Point>>{pts}, true, c.bgr(),
                    thick(px(theme_.overlay_width)), cv::LINE_AA, kShift);
    });
  }
  for (const auto& sweep : view.moving_sweeps) blend_fill(img, to_fx(camera_, sweep), theme_.moving_sweep);
  const int r = std::max(1, static_cast<int>(std::lround(px(theme_.sensed_point_radius) * kOne)));
  for (const auto& p : view.sensed_points)
    cv::circle(img, fx(camera_.to_pixel(p)), r, theme_.sensed_point.bgr(), cv::FILLED,
               cv::LINE_AA, kShift);
  if (frame.agents.empty()) return;
  // Heading arrows from the leader.
  const Vec2 lp = frame.agents.front().p;
  const cv::Point2d from = camera_.to_pixel(lp);
  const double len = std::max(px(40), camera_.to_pixels(scene_.formation.spacing));
  auto tip = [&](double heading) {
    return cv::Point2d(from.x + len * std::cos(heading), from.y - len * std::sin(heading));
  };
  const int aw = thick(px(theme_.arrow_width));
  arrow(img, from, tip(view.goal_heading), theme_.goal_heading.bgr(), aw);
  arrow(img, from, tip(view.chosen_heading), theme_.chosen_heading.bgr(), aw);
  // The Table 1 step beside the leader.
  const double fs = theme_.font_scale * px(1.0) * 0.9;
  const std::string label = to_string(view.step);
  const cv::Point org(static_cast<int>(from.x + camera_.to_pixels(scene_.formation.agent_radius) + px(6)),
                      static_cast<int>(from.y - px(8)));
  cv::putText(img, label, org, cv::FONT_HERSHEY_SIMPLEX, fs, theme_.background.bgr(),
              thick(px(3)), cv::LINE_AA);
  cv::putText(img, label, org, cv::FONT_HERSHEY_SIMPLEX, fs, theme_.hud_text.bgr(), thick(px(1)),
              cv::LINE_AA);
}

void Renderer::draw_hud(const Frame& frame, cv::Mat& img) const {
  const bool has_planner = !frame.planner.free_region.empty() ||
                           !frame.planner.swept_region.empty() ||
                           !frame.planner.sensed_points.empty();
  char buf[128];
  std::vector<std::string> lines;
  std::snprintf(buf, sizeof buf, "t = %.2f s", frame.time);
  lines.emplace_back(buf);
  std::snprintf(buf, sizeof buf, "contacts %d", frame.contacts_total);
  lines.emplace_back(buf);
  std::snprintf(buf, sizeof buf, "formation error %.3f", frame.formation_error);
  lines.emplace_back(buf);
  lines.push_back("planner " + (planner_name_.empty() ? std::string("-") : planner_name_));
  if (frame.finished && frame.reached_goal)
    lines.emplace_back(to_string(TableStep::Arrived));
  else if (has_planner)
    lines.emplace_back(to_string(frame.planner.step));
  const double fs = theme_.font_scale * px(1.0);
  const int th = thick(px(1));
  int base = 0;
  const cv::Size one = cv::getTextSize("Hg", cv::FONT_HERSHEY_SIMPLEX, fs, th, &base);
  int width = 0;
  for (const auto& l : lines)
    width = std::max(width, cv::getTextSize(l, cv::FONT_HERSHEY_SIMPLEX, fs, th, &base).width);
  const int pad = static_cast<int>(px(8));
  const int lh = one.height + static_cast<int>(px(7));
  const cv::Rect box(pad, pad, width + 2 * pad, static_cast<int>(lines.size()) * lh + pad);
  const Color& bg = theme_.hud_background;
  blend_draw(img, box, bg.alpha(),
             [&](cv::Mat& m) { cv::rectangle(m, box, bg.bgr(), cv::FILLED, cv::LINE_AA); });
  for (std::size_t i = 0; i < lines.size(); ++i)
    cv::putText(img, lines[i], cv::Point(2 * pad, pad + static_cast<int>(i + 1) * lh),
                cv::FONT_HERSHEY_SIMPLEX, fs, theme_.hud_text.bgr(), th, cv::LINE_AA);
}

void Renderer::draw(const Frame& frame, cv::Mat& out) {
  accumulate(frame);
  ensure_background();
  background_.copyTo(out);

  // The free region goes under everything else.
  if (options_.planner_overlays && !frame.planner.free_region.empty())
    blend_fill(out, to_fx(camera_, frame.planner.free_region), theme_.free_region);

  const double r_px = std::max(3.0, camera_.to_pixels(scene_.formation.agent_radius));

  // Goal: tolerance disk, ring and crosshair.
  {
    const cv::Point2d g = camera_.to_pixel(scene_.leader.goal);
    const double gr = std::max(r_px, camera_.to_pixels(scene_.leader.goal_tolerance));
    Color fill = theme_.goal;
    fill.a = 50;
    std::vector<cv::Point> disk;
    for (int k = 0; k < 48; ++k) {
      const double a = 2 * M_PI * k / 48;
      disk.push_back(fx({g.x + gr * std::cos(a), g.y + gr * std::sin(a)}));
    }
    blend_fill(out, disk, fill);
    const int w = thick(px(2));
    cv::circle(out, fx(g), static_cast<int>(std::lround(gr * kOne)), theme_.goal.bgr(), w,
               cv::LINE_AA, kShift);
    const double c = gr + px(6);
    cv::line(out, fx({g.x - c, g.y}), fx({g.x + c, g.y}), theme_.goal.bgr(), thick(px(1)),
             cv::LINE_AA, kShift);
    cv::line(out, fx({g.x, g.y - c}), fx({g.x, g.y + c}), theme_.goal.bgr(), thick(px(1)),
             cv::LINE_AA, kShift);
  }

  if (options_.trails) {
    const int w = thick(px(theme_.trail_width));
    for (std::size_t i = 0; i < trails_.size() && i < scene_.agents.size(); ++i) {
      if (trails_[i].size() < 2) continue;
      const auto pts = to_fx(camera_, trails_[i]);
      const bool leader = scene_.agents[i].role == Role::Leader;
      const Color& c = theme_.agent_color(i, leader);
      cv::Rect box = cv::boundingRect(pts);
      box = cv::Rect((box.x >> kShift) - w - 2, (box.y >> kShift) - w - 2,
                     (box.width >> kShift) + 2 * w + 5, (box.height >> kShift) + 2 * w + 5);
      blend_draw(out, box, theme_.trail_opacity, [&](cv::Mat& m) {
        cv::polylines(m, std::vector<std::vector<cv::Point>>{pts}, false, c.bgr(), w, cv::LINE_AA,
                      kShift);
      });
    }
  }

  if (options_.planner_overlays) {
    PlannerView rest = frame.planner;
    rest.free_region.clear();  // already drawn
    const bool has_planner = !frame.planner.free_region.empty() ||
                             !frame.planner.swept_region.empty() ||
                             !frame.planner.sensed_points.empty();
    if (has_planner) draw_planner(rest, frame, out);
  }

  draw_moving(frame, out);

  if (options_.formation_edges) {
    const Color& c = theme_.formation_edge;
    const int w = thick(px(theme_.formation_edge_width));
    std::vector<cv::Point> corners;
    for (const auto& a : frame.agents)
      if (a.p.allFinite()) corners.push_back(fx(camera_.to_pixel(a.p)));
    cv::Rect box = corners.empty() ? cv::Rect() : cv::boundingRect(corners);
    box = cv::Rect((box.x >> kShift) - w - 2, (box.y >> kShift) - w - 2,
                   (box.width >> kShift) + 2 * w + 5, (box.height >> kShift) + 2 * w + 5);
    blend_draw(out, box, c.alpha(), [&](cv::Mat& m) {
      for (std::size_t i = 0; i < leader_index_.size() && i < frame.agents.size(); ++i)
        for (int j : leader_index_[i])
          if (j >= 0 && static_cast<std::size_t>(j) < frame.agents.size())
            cv::line(m, fx(camera_.to_pixel(frame.agents[j].p)),
                     fx(camera_.to_pixel(frame.agents[i].p)), c.bgr(), w, cv::LINE_AA, kShift);
    });
  }

  // Agents: disks with an outline and a heading tick.
  for (std::size_t i = 0; i < frame.agents.size(); ++i) {
    const auto& a = frame.agents[i];
    if (!a.p.allFinite()) continue;
    const bool leader = i < scene_.agents.size() && scene_.agents[i].role == Role::Leader;
    const cv::Point2d c = camera_.to_pixel(a.p);
    const int r = static_cast<int>(std::lround(r_px * kOne));
    cv::circle(out, fx(c), r, theme_.agent_color(i, leader).bgr(), cv::FILLED, cv::LINE_AA,
               kShift);
    cv::circle(out, fx(c), r, theme_.agent_outline.bgr(), thick(px(theme_.agent_outline_width)),
               cv::LINE_AA, kShift);
    const cv::Point2d e(std::cos(a.theta), -std::sin(a.theta));
    const cv::Point2d t0 = c + e * (0.35 * r_px);
    const cv::Point2d t1 = c + e * (r_px + std::max(3.0, 0.6 * r_px));
    cv::line(out, fx(t0), fx(t1), theme_.agent_outline.bgr(),
             thick(px(theme_.heading_width)) + 1, cv::LINE_AA, kShift);
    cv::line(out, fx(t0), fx(c + e * r_px), theme_.heading.bgr(), thick(px(theme_.heading_width)),
             cv::LINE_AA, kShift);
  }

  if (options_.contacts) {
    const int size = static_cast<int>(std::lround(px(theme_.contact_size)));
    for (const auto& p : contacts_) {
      const cv::Point2d q = camera_.to_pixel(p);
      cv::drawMarker(out, cv::Point(static_cast<int>(std::lround(q.x)), static_cast<int>(std::lround(q.y))),
                     theme_.contact.bgr(), cv::MARKER_TILTED_CROSS, size,
                     thick(px(theme_.contact_width)), cv::LINE_AA);
    }
  }

  if (options_.hud) draw_hud(frame, out);
}

}  // namespace formsim::ui
