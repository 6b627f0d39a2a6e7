#include "formsim/ui/renderer.hpp"

#include "render_primitives.hpp"

#include "formsim/scene/formations.hpp"

#include "formsim/scene/obstacle_motion.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>

namespace formsim::ui {

using namespace render_detail;

Renderer::Renderer(const Scene& scene, cv::Size size, const Theme& theme)
    : size_(size), theme_(theme) {
  set_scene(scene);
}

void Renderer::set_scene(const Scene& scene) {
  scene_ = scene;
  agents_ = all_agents(scene_);
  planner_name_ = scene.formations.front().leader.planner;
  std::map<std::string, int> index;
  for (std::size_t i = 0; i < agents_.size(); ++i) index[agents_[i].id] = static_cast<int>(i);
  leader_index_.assign(agents_.size(), {});
  for (std::size_t i = 0; i < agents_.size(); ++i)
    for (const auto& id : agents_[i].leaders)
      if (auto it = index.find(id); it != index.end()) leader_index_[i].push_back(it->second);
  fit_camera();
  trails_.assign(agents_.size(), {});
  if (trails_.size() != agents_.size()) reset();
}

double default_agent_scale(double diameter_px, double unit) {
  return diameter_px > 0 ? std::max(1.0, kMinAgentPixels * unit / diameter_px) : 1.0;
}

void Renderer::set_options(const RenderOptions& o) {
  const bool refit =
      o.title != options_.title || o.unit_height != options_.unit_height || o.hud != options_.hud;
  options_ = o;
  if (refit) fit_camera();
}

int Renderer::title_band() const {
  return title_band_height(options_.title, theme_.font_scale, unit());
}

void Renderer::fit_camera() {
  const int band = title_band();
  camera_ = Camera::fit(scene_, size_, theme_.margin_px, band);
  // A scene that leaves room above it goes below the HUD (and the legend
  // beside it) instead of under them, at the same scale.
  if (options_.hud) {
    const int pad = static_cast<int>(px(8));
    const int hud = static_cast<int>(4 + scene_.formations.size()) * hud_line_height() + 2 * pad;
    const double spare =
        size_.height - band - 2.0 * theme_.margin_px - camera_.to_pixels(camera_.view().height());
    if (spare >= hud) camera_ = Camera::fit(scene_, size_, theme_.margin_px, band + hud);
  }
  background_valid_ = false;
}

double Renderer::agent_scale() const {
  if (options_.agent_scale > 0) return options_.agent_scale;
  const double radius = scene_.formations.front().formation.agent_radius;
  return default_agent_scale(2 * camera_.to_pixels(radius), unit());
}

double Renderer::agent_radius_px() const {
  const double true_px = camera_.to_pixels(scene_.formations.front().formation.agent_radius);
  return std::max(3.0, true_px * agent_scale());
}

void Renderer::set_camera(const Camera& camera) {
  if (camera != camera_ || camera.image_size() != size_) {
    camera_ = camera;
    size_ = camera.image_size();
    background_valid_ = false;
  }
}

void Renderer::reset() {
  trails_.assign(agents_.size(), {});
  trail_tiles_.clear();
  contacts_.clear();
  drawn_.reset();
  last_step_.reset();
  last_time_ = -1;
}

double Renderer::unit() const {
  const int h = options_.unit_height > 0 ? options_.unit_height : size_.height;
  return std::max(0.5, h / 720.0);
}

double Renderer::px(double width_at_720) const { return width_at_720 * unit(); }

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
  trail_tiles_.clear();  // in pixels of the old camera
  // Every formation's goal disk outline in pixels: fixed while the camera is.
  const double r_px =
      std::max(3.0, camera_.to_pixels(scene_.formations.front().formation.agent_radius));
  goal_disks_.assign(scene_.formations.size(), {});
  for (std::size_t f = 0; f < goal_disks_.size(); ++f) {
    const LeaderSpec& leader = scene_.formations[f].leader;
    const cv::Point2d g = camera_.to_pixel(leader.goal);
    const double gr = std::max(r_px, camera_.to_pixels(leader.goal_tolerance));
    for (int k = 0; k < 48; ++k) {
      const double a = 2 * M_PI * k / 48;
      goal_disks_[f].push_back(fx({g.x + gr * std::cos(a), g.y + gr * std::sin(a)}));
    }
  }
  // Sensed-point disks at each quarter-pixel offset, as cv::circle draws them.
  const int r = std::max(1, static_cast<int>(std::lround(px(theme_.sensed_point_radius) * kOne)));
  dot_half_ = (r >> kShift) + 2;
  constexpr int kQuarter = 1 << (kShift - 2);
  for (int k = 0; k < 16; ++k) {
    cv::Mat& stamp = dot_stamps_[static_cast<std::size_t>(k)];
    stamp.create(2 * dot_half_ + 1, 2 * dot_half_ + 1, CV_8UC1);
    stamp.setTo(0);
    const cv::Point c((dot_half_ << kShift) + (k % 4) * kQuarter,
                      (dot_half_ << kShift) + (k / 4) * kQuarter);
    cv::circle(stamp, c, r, cv::Scalar(255), cv::FILLED, cv::LINE_AA, kShift);
  }
  background_valid_ = true;
}

void Renderer::stamp_dot(cv::Mat& img, cv::Point p, const cv::Scalar& color) const {
  static_assert(kShift >= 2, "stamps are a quarter pixel apart");
  const int qx = (p.x + (1 << (kShift - 3))) >> (kShift - 2);  // nearest quarter pixel
  const int qy = (p.y + (1 << (kShift - 3))) >> (kShift - 2);
  const cv::Mat& stamp = dot_stamps_[static_cast<std::size_t>((qy & 3) * 4 + (qx & 3))];
  const cv::Rect at((qx >> 2) - dot_half_, (qy >> 2) - dot_half_, stamp.cols, stamp.rows);
  const cv::Rect clip = at & cv::Rect(0, 0, img.cols, img.rows);
  if (clip.empty()) return;
  blend_coverage(img(clip), stamp(clip - at.tl()), color, 1.0);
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
  draw_title(img, options_.title, theme_, unit());
}

void Renderer::draw(const Frame& frame, cv::Mat& out) {
  accumulate(frame);
  ensure_background();
  // Static content (grid, bounds, obstacles) comes from the cached layer.
  background_.copyTo(out);

  // The free region goes under everything else.
  // With several formations each one's is tinted in its leader's colour.
  // (A frame from elsewhere may carry fewer planners than the scene has formations.)
  const std::size_t planners = std::min(scene_.formations.size(), frame.planners.size());
  if (options_.planner_overlays)
    for (std::size_t k = 0; k < planners; ++k) {
      const PlannerView& view = planner_of(frame, k);
      if (view.free_region.empty()) continue;
      to_fx(camera_, view.free_region, pts_);
      Color fill = k == 0 ? theme_.free_region : theme_.agent_color(scene_, first_agent(scene_, k));
      fill.a = theme_.free_region.a;
      blend_fill(out, mask_, pts_, fill);
      add(drawn_, LegendItem::FreeRegion);
    }

  const double r_px =
      std::max(3.0, camera_.to_pixels(scene_.formations.front().formation.agent_radius));
  const double agent_px = agent_radius_px();  // agents and their slots, drawn enlarged

  // Goals: tolerance disk (cached with the background), ring and crosshair.
  for (std::size_t k = 0; k < goal_disks_.size(); ++k) {
    const LeaderSpec& goal = scene_.formations[k].leader;
    const cv::Point2d g = camera_.to_pixel(goal.goal);
    const double gr = std::max(r_px, camera_.to_pixels(goal.goal_tolerance));
    Color fill = theme_.goal;
    fill.a = 50;
    blend_fill(out, mask_, goal_disks_[k], fill);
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
    if (trail_tiles_.size() != trails_.size()) trail_tiles_.assign(trails_.size(), {});
    for (std::size_t i = 0; i < trails_.size() && i < agents_.size(); ++i) {
      extend_trail(i, w);
      blend_trail(i, theme_.agent_color(scene_, i).bgr(), out);
    }
  }

  if (options_.planner_overlays) {
    for (std::size_t k = 0; k < planners; ++k) {
      const PlannerView& view = planner_of(frame, k);
      const bool has_planner =
          !view.free_region.empty() || !view.swept_region.empty() || !view.sensed_points.empty();
      if (has_planner) draw_planner(view, frame, out, first_agent(scene_, k));
    }
  }

  draw_moving(frame, out);

  if (options_.formation_edges) {
    const Color& c = theme_.formation_edge;
    const int w = thick(px(theme_.formation_edge_width));
    pts_.clear();
    for (const auto& a : frame.agents)
      if (a.p.allFinite()) pts_.push_back(fx(camera_.to_pixel(a.p)));
    const cv::Rect box = pts_.empty() ? cv::Rect() : pixel_box(pts_, w + 2);
    blend_draw(out, mask_, box, c.bgr(), c.alpha(), [&](cv::Mat& m, const cv::Scalar& col) {
      for (std::size_t i = 0; i < leader_index_.size() && i < frame.agents.size(); ++i)
        for (int j : leader_index_[i])
          if (j >= 0 && static_cast<std::size_t>(j) < frame.agents.size())
            cv::line(m, fx(camera_.to_pixel(frame.agents[j].p)),
                     fx(camera_.to_pixel(frame.agents[i].p)), col, w, cv::LINE_AA, kShift);
    });
  }

  // The commanded (reshaped) slots: rings the agents are steered into.
  if (options_.planner_overlays)
    for (std::size_t k = 0; k < planners; ++k) {
      const std::vector<Vec2>& slots = planner_of(frame, k).commanded_slots;
      const std::size_t first = first_agent(scene_, k);
      const int r = static_cast<int>(std::lround(agent_px * kOne));
      for (std::size_t i = 0; i < slots.size(); ++i)
        cv::circle(out, fx(camera_.to_pixel(slots[i])), r,
                   theme_.agent_color(scene_, first + i).bgr(),
                   thick(px(theme_.agent_outline_width)) + 1, cv::LINE_AA, kShift);
    }

  // Agents: disks with an outline and a heading tick.
  for (std::size_t i = 0; i < frame.agents.size(); ++i) {
    const auto& a = frame.agents[i];
    if (!a.p.allFinite()) continue;
    const cv::Point2d c = camera_.to_pixel(a.p);
    const int r = static_cast<int>(std::lround(agent_px * kOne));
    cv::circle(out, fx(c), r, theme_.agent_color(scene_, i).bgr(), cv::FILLED, cv::LINE_AA, kShift);
    cv::circle(out, fx(c), r, theme_.agent_outline.bgr(), thick(px(theme_.agent_outline_width)),
               cv::LINE_AA, kShift);
    const cv::Point2d e(std::cos(a.theta), -std::sin(a.theta));
    const cv::Point2d t0 = c + e * (0.35 * agent_px);
    const cv::Point2d t1 = c + e * (agent_px + std::max(3.0, 0.6 * agent_px));
    cv::line(out, fx(t0), fx(t1), theme_.agent_outline.bgr(), thick(px(theme_.heading_width)) + 1,
             cv::LINE_AA, kShift);
    cv::line(out, fx(t0), fx(c + e * agent_px), theme_.heading.bgr(),
             thick(px(theme_.heading_width)), cv::LINE_AA, kShift);
  }

  if (options_.contacts) {
    const int size = static_cast<int>(std::lround(px(theme_.contact_size)));
    for (const auto& p : contacts_) {
      const cv::Point2d q = camera_.to_pixel(p);
      cv::drawMarker(
          out, cv::Point(static_cast<int>(std::lround(q.x)), static_cast<int>(std::lround(q.y))),
          theme_.contact.bgr(), cv::MARKER_TILTED_CROSS, size, thick(px(theme_.contact_width)),
          cv::LINE_AA);
    }
    if (!contacts_.empty()) add(drawn_, LegendItem::Contact);
  }

  if (options_.hud) draw_hud(frame, out);
  if (options_.legend) {
    const cv::Size box = legend_size(drawn_, theme_.font_scale, unit());
    const int pad = static_cast<int>(px(8));
    draw_legend(out, {size_.width - pad - box.width, title_band() + pad}, drawn_, theme_, unit());
  }
}

}  // namespace formsim::ui
