// The renderer's layers over the scene: obstacles, moving obstacles and
// their predictions, the planner's overlays, the HUD and the trails.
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

void Renderer::draw_obstacle(const Obstacle& o, const Color& fill, cv::Mat& img) const {
  draw_obstacle_shape(img, obstacle_shape(o, camera_), fill.bgr(), theme_.obstacle_edge.bgr(),
                      thick(px(theme_.obstacle_edge_width)));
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
  std::vector<cv::Point> pts;
  to_fx(camera_, path, pts);
  cv::Mat mask;  // drawn once, into the cached background
  blend_draw(img, mask, pixel_box(pts, 6), c.bgr(), c.alpha(),
             [&](cv::Mat& m, const cv::Scalar& col) {
               poly_line(m, pts, false, col, w);
               // The waypoints as small rings: the handles the editor drags.
               const int r = static_cast<int>(std::lround(px(3.5) * kOne));
               for (std::size_t i = 1; i < pts.size(); ++i)
                 cv::circle(m, pts[i], r, col, w, cv::LINE_AA, kShift);
             });
}

void Renderer::draw_moving(const Frame& frame, cv::Mat& img) const {
  for (const ObstacleShift& s : frame.obstacle_shifts)
    if (s.obstacle >= 0 && static_cast<std::size_t>(s.obstacle) < scene_.obstacles.size())
      draw_obstacle(translated(scene_.obstacles[static_cast<std::size_t>(s.obstacle)], s.offset),
                    theme_.moving_obstacle, img);
}

void Renderer::draw_planner(const PlannerView& view, const Frame& frame, cv::Mat& img,
                            std::size_t leader) {
  // (The free region is drawn first, under everything else, by draw().)
  if (view.swept_region.size() >= 2) {
    to_fx(camera_, view.swept_region, pts_);
    const int w = thick(px(theme_.overlay_width));
    blend_draw(img, mask_, pixel_box(pts_, w + 2), theme_.swept_region.bgr(),
               theme_.swept_region.alpha(),
               [&](cv::Mat& m, const cv::Scalar& c) { poly_line(m, pts_, true, c, w); });
    add(drawn_, LegendItem::SweptRegion);
  }
  for (const auto& sweep : view.moving_sweeps) {
    to_fx(camera_, sweep, pts_);
    blend_fill(img, mask_, pts_, theme_.moving_sweep);
    add(drawn_, LegendItem::PredictedMotion);
  }
  if (view.route.size() >= 2) {
    to_fx(camera_, view.route, pts_);
    const int w = thick(px(theme_.overlay_width));
    blend_draw(img, mask_, pixel_box(pts_, w + 2), theme_.route.bgr(), theme_.route.alpha(),
               [&](cv::Mat& m, const cv::Scalar& c) { poly_line(m, pts_, false, c, w); });
    add(drawn_, LegendItem::Route);
  }
  for (const auto& p : view.sensed_points)
    stamp_dot(img, fx(camera_.to_pixel(p)), theme_.sensed_point.bgr());
  if (!view.sensed_points.empty()) add(drawn_, LegendItem::SensedPoints);
  if (leader >= frame.agents.size()) return;
  // Heading arrows from the leader.
  const Vec2 lp = frame.agents[leader].p;
  const cv::Point2d from = camera_.to_pixel(lp);
  const double len =
      std::max(px(40), camera_.to_pixels(scene_.formations.front().formation.spacing));
  auto tip = [&](double heading) {
    return cv::Point2d(from.x + len * std::cos(heading), from.y - len * std::sin(heading));
  };
  const int aw = thick(px(theme_.arrow_width));
  arrow(img, from, tip(view.goal_heading), theme_.goal_heading.bgr(), aw, px(10));
  arrow(img, from, tip(view.chosen_heading), theme_.chosen_heading.bgr(), aw, px(10));
  add(drawn_, LegendItem::GoalHeading);
  add(drawn_, LegendItem::ChosenHeading);
  // (The Table 1 step is the HUD's; beside the leader it would cover the obstacles.)
}

const Renderer::TextStamp& Renderer::text_stamp(std::size_t slot, std::string_view text,
                                                double scale, int thickness) {
  if (text_stamps_.size() <= slot) text_stamps_.resize(slot + 1);
  TextStamp& t = text_stamps_[slot];
  if (!t.coverage.empty() && t.text == text && t.scale == scale && t.thickness == thickness)
    return t;
  t.text.assign(text);
  t.scale = scale;
  t.thickness = thickness;
  int base = 0;
  t.size = cv::getTextSize(t.text, cv::FONT_HERSHEY_SIMPLEX, scale, thickness, &base);
  // Strokes reach past the text box by about half their thickness.
  const int margin = thickness + 3;
  t.coverage.create(t.size.height + base + 2 * margin, t.size.width + 2 * margin, CV_8UC1);
  t.coverage.setTo(0);
  t.offset = cv::Point(-margin, -(t.size.height + margin));
  cv::putText(t.coverage, t.text, -t.offset, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255),
              thickness, cv::LINE_AA);
  return t;
}

void Renderer::stamp_text(cv::Mat& img, const TextStamp& t, cv::Point org,
                          const cv::Scalar& color) {
  const cv::Rect at(org + t.offset, t.coverage.size());
  const cv::Rect clip = at & cv::Rect(0, 0, img.cols, img.rows);
  if (!clip.empty()) blend_coverage(img(clip), t.coverage(clip - at.tl()), color, 1.0);
}

int Renderer::hud_line_height() const {
  int base = 0;
  const cv::Size one = cv::getTextSize("Hg", cv::FONT_HERSHEY_SIMPLEX, theme_.font_scale * px(1.0),
                                       thick(px(1)), &base);
  return one.height + static_cast<int>(px(7));
}

void Renderer::draw_hud(const Frame& frame, cv::Mat& img) {
  auto has_planner = [&](std::size_t k) {
    const PlannerView& v = frame.planners[k];
    return !v.free_region.empty() || !v.swept_region.empty() || !v.sensed_points.empty();
  };
  const std::size_t planners = std::min(scene_.formations.size(), frame.planners.size());
  if (hud_lines_.size() < 4 + planners) hud_lines_.resize(4 + planners);
  // The lines are assigned, not rebuilt, so their buffers are reused.
  char buf[128];
  std::size_t n = 0;
  std::snprintf(buf, sizeof buf, "t = %.2f s", frame.time);
  hud_lines_[n++].assign(buf);
  std::snprintf(buf, sizeof buf, "contacts %d", frame.contacts_total);
  hud_lines_[n++].assign(buf);
  std::snprintf(buf, sizeof buf, "formation error %.3f", frame.formation_error);
  hud_lines_[n++].assign(buf);
  hud_lines_[n++].assign("planner ").append(planner_name_.empty() ? "-" : planner_name_);
  // The Table 1 step: one line, or one per formation named by its leader.
  if (frame.finished && frame.reached_goal)
    hud_lines_[n++].assign(to_string(TableStep::Arrived));
  else
    for (std::size_t k = 0; k < planners; ++k) {
      if (!has_planner(k)) continue;
      std::string& line = hud_lines_[n++];
      line.clear();
      if (planners > 1) line.append(agents_[first_agent(scene_, k)].id).append(": ");
      line.append(to_string(frame.planners[k].step));
    }
  const double fs = theme_.font_scale * px(1.0);
  const int th = thick(px(1));
  int width = 0;
  for (std::size_t i = 0; i < n; ++i)
    width = std::max(width, text_stamp(i, hud_lines_[i], fs, th).size.width);
  const int pad = static_cast<int>(px(8));
  const int top = title_band() + pad;
  const int lh = hud_line_height();
  const cv::Rect box(pad, top, width + 2 * pad, static_cast<int>(n) * lh + pad);
  const Color& bg = theme_.hud_background;
  blend_solid(img, box, bg.bgr(), bg.alpha());
  for (std::size_t i = 0; i < n; ++i)
    stamp_text(img, text_stamps_[i], cv::Point(2 * pad, top + static_cast<int>(i + 1) * lh),
               theme_.hud_text.bgr());
}

void Renderer::extend_trail(std::size_t agent, int thickness) {
  TrailTiles& t = trail_tiles_[agent];
  const std::vector<Vec2>& trail = trails_[agent];
  if (t.drawn > trail.size()) t = TrailTiles{};  // the trail was reset
  if (trail.size() < 2 || t.drawn == trail.size()) return;
  const cv::Rect image(cv::Point(0, 0), size_);
  const int across = (size_.width + kTrailTile - 1) / kTrailTile;
  const int down = (size_.height + kTrailTile - 1) / kTrailTile;
  if (t.slot.empty()) t.slot.assign(static_cast<std::size_t>(across * down), -1);
  // From the last point drawn: polylines draws segment by segment, so adding
  // segments gives what drawing the whole trail again would (but for the
  // antialiased rim of that one joint, whose round cap is drawn twice).
  const std::size_t from = t.drawn == 0 ? 0 : t.drawn - 1;
  pts_.clear();
  for (std::size_t k = from; k < trail.size(); ++k) pts_.push_back(fx(camera_.to_pixel(trail[k])));
  t.drawn = trail.size();
  const cv::Rect box = pixel_box(pts_, thickness + 2) & image;
  if (box.empty()) return;
  const int tx0 = box.x / kTrailTile, tx1 = (box.x + box.width - 1) / kTrailTile;
  const int ty0 = box.y / kTrailTile, ty1 = (box.y + box.height - 1) / kTrailTile;
  auto tile_rect = [&](int tx, int ty) {
    return cv::Rect(tx * kTrailTile, ty * kTrailTile, kTrailTile, kTrailTile) & image;
  };
  // The tiles' coverage into the scratch mask, the new segments on top, back.
  if (mask_.size() != size_ || mask_.type() != CV_8UC1) mask_.create(size_, CV_8UC1);
  for (int ty = ty0; ty <= ty1; ++ty)
    for (int tx = tx0; tx <= tx1; ++tx) {
      const cv::Rect r = tile_rect(tx, ty);
      const int s = t.slot[static_cast<std::size_t>(ty * across + tx)];
      if (s >= 0)
        t.tiles[static_cast<std::size_t>(s)](cv::Rect(0, 0, r.width, r.height)).copyTo(mask_(r));
      else
        mask_(r).setTo(0);
    }
  poly_line(mask_, pts_, false, cv::Scalar(255), thickness);
  for (int ty = ty0; ty <= ty1; ++ty)
    for (int tx = tx0; tx <= tx1; ++tx) {
      const cv::Rect r = tile_rect(tx, ty);
      int& s = t.slot[static_cast<std::size_t>(ty * across + tx)];
      if (s < 0) {
        if (cv::countNonZero(mask_(r)) == 0) continue;
        s = static_cast<int>(t.tiles.size());
        t.tiles.emplace_back(kTrailTile, kTrailTile, CV_8UC1, cv::Scalar(0));
        t.origins.push_back(r.tl());
      }
      mask_(r).copyTo(t.tiles[static_cast<std::size_t>(s)](cv::Rect(0, 0, r.width, r.height)));
    }
}

void Renderer::blend_trail(std::size_t agent, const cv::Scalar& color, cv::Mat& img) const {
  const TrailTiles& t = trail_tiles_[agent];
  const cv::Rect image(cv::Point(0, 0), size_);
  for (std::size_t s = 0; s < t.tiles.size(); ++s) {
    const cv::Rect r = cv::Rect(t.origins[s], cv::Size(kTrailTile, kTrailTile)) & image;
    blend_coverage(img(r), t.tiles[s](cv::Rect(0, 0, r.width, r.height)), color,
                   theme_.trail_opacity);
  }
}

}  // namespace formsim::ui
