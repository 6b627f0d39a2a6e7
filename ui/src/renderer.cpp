#include "formsim/ui/renderer.hpp"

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

namespace {

constexpr int kShift = 4;  // sub-pixel bits for OpenCV drawing
constexpr double kOne = 1 << kShift;

cv::Point fx(const cv::Point2d& p) {
  return {static_cast<int>(std::lround(p.x * kOne)), static_cast<int>(std::lround(p.y * kOne))};
}

int thick(double w) { return std::max(1, static_cast<int>(std::lround(w))); }

// World points to fixed-point pixels, into `out` (reused: no allocation per
// frame once it has grown).
void to_fx(const Camera& cam, const std::vector<Vec2>& pts, std::vector<cv::Point>& out) {
  out.clear();
  for (const auto& p : pts) out.push_back(fx(cam.to_pixel(p)));
}

void fill_poly(cv::Mat& img, const std::vector<cv::Point>& fxpts, const cv::Scalar& color) {
  const cv::Point* pts = fxpts.data();
  const int n = static_cast<int>(fxpts.size());
  cv::fillPoly(img, &pts, &n, 1, color, cv::LINE_AA, kShift);
}

void poly_line(cv::Mat& img, const std::vector<cv::Point>& fxpts, bool closed,
               const cv::Scalar& color, int thickness) {
  const cv::Point* pts = fxpts.data();
  const int n = static_cast<int>(fxpts.size());
  cv::polylines(img, &pts, &n, 1, closed, color, thickness, cv::LINE_AA, kShift);
}

// The pixel box of fixed-point points, grown by `margin` pixels.
cv::Rect pixel_box(const std::vector<cv::Point>& fxpts, int margin) {
  const cv::Rect b = cv::boundingRect(fxpts);
  return {(b.x >> kShift) - margin, (b.y >> kShift) - margin, (b.width >> kShift) + 2 * margin + 2,
          (b.height >> kShift) + 2 * margin + 2};
}

// x / 255 rounded, exact for x <= 255 * 255: no division in the blend loop.
inline unsigned div255(unsigned x) {
  x += 128;
  return (x + (x >> 8)) >> 8;
}

// Moves each pixel of `img` towards `color` by alpha times its coverage in
// `mask` (0..255, same size). With the coverage drawn antialiased this is
// what drawing on a copy and cv::addWeighted gave, without the copy or two
// float passes over the whole box (a trail's box is most of the image, its
// line a few pixels of it).
void blend_coverage(cv::Mat img, const cv::Mat& mask, const cv::Scalar& color, double alpha) {
  const unsigned a = static_cast<unsigned>(std::lround(std::clamp(alpha, 0.0, 1.0) * 255));
  const unsigned c[3] = {static_cast<unsigned>(color[0]), static_cast<unsigned>(color[1]),
                         static_cast<unsigned>(color[2])};
  for (int y = 0; y < img.rows; ++y) {
    const std::uint8_t* m = mask.ptr<std::uint8_t>(y);
    std::uint8_t* row = img.ptr<std::uint8_t>(y);
    for (int x = 0; x < img.cols; ++x) {
      if ((x & 7) == 0 && x + 8 <= img.cols) {  // skip empty runs 8 at a time
        std::uint64_t word;
        std::memcpy(&word, m + x, sizeof word);
        if (word == 0) {
          x += 7;
          continue;
        }
      }
      if (m[x] == 0) continue;
      const unsigned w = div255(a * m[x]);  // alpha x coverage, 0..255
      std::uint8_t* px = row + 3 * x;
      for (int k = 0; k < 3; ++k)
        px[k] = static_cast<std::uint8_t>(div255(px[k] * (255 - w) + c[k] * w));
    }
  }
}

// Fills `box` with `color` at `alpha`.
void blend_solid(cv::Mat& img, cv::Rect box, const cv::Scalar& color, double alpha) {
  box &= cv::Rect(0, 0, img.cols, img.rows);
  if (box.empty()) return;
  const unsigned a = static_cast<unsigned>(std::lround(std::clamp(alpha, 0.0, 1.0) * 255));
  const unsigned keep = 255 - a;
  const unsigned ca[3] = {static_cast<unsigned>(color[0]) * a, static_cast<unsigned>(color[1]) * a,
                          static_cast<unsigned>(color[2]) * a};
  for (int y = box.y; y < box.y + box.height; ++y) {
    std::uint8_t* px = img.ptr<std::uint8_t>(y) + 3 * box.x;
    for (int x = 0; x < box.width; ++x, px += 3)
      for (int k = 0; k < 3; ++k) px[k] = static_cast<std::uint8_t>(div255(px[k] * keep + ca[k]));
  }
}

// Draws with draw(target, colour) at `alpha` inside `box`: straight onto the
// image when opaque, else as coverage into `mask` (a reused image-sized
// 8-bit buffer) that is then blended in.
template <class F>
void blend_draw(cv::Mat& img, cv::Mat& mask, cv::Rect box, const cv::Scalar& color, double alpha,
                F&& draw) {
  box &= cv::Rect(0, 0, img.cols, img.rows);
  if (box.empty() || alpha <= 0) return;
  if (alpha >= 1.0) {
    draw(img, color);
    return;
  }
  if (mask.size() != img.size() || mask.type() != CV_8UC1) mask.create(img.size(), CV_8UC1);
  mask(box).setTo(0);
  draw(mask, cv::Scalar(255));
  blend_coverage(img(box), mask(box), color, alpha);
}

// Fills a polygon with `color` at its alpha.
void blend_fill(cv::Mat& img, cv::Mat& mask, const std::vector<cv::Point>& fxpts,
                const Color& color) {
  if (fxpts.size() < 3 || color.a == 0) return;
  blend_draw(img, mask, pixel_box(fxpts, 0), color.bgr(), color.alpha(),
             [&](cv::Mat& m, const cv::Scalar& c) { fill_poly(m, fxpts, c); });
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
  trail_tiles_.clear();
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
  trail_tiles_.clear();  // in pixels of the old camera
  // Every formation's goal disk outline in pixels: fixed while the camera is.
  const double r_px = std::max(3.0, camera_.to_pixels(scene_.formation.agent_radius));
  goal_disks_.assign(formation_count(scene_), {});
  for (std::size_t f = 0; f < goal_disks_.size(); ++f) {
    const LeaderSpec& leader = leader_of(scene_, f);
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
  std::vector<cv::Point> pts;
  to_fx(camera_, obstacle_outline(o), pts);
  if (pts.size() < 3) return;
  fill_poly(img, pts, fill.bgr());
  poly_line(img, pts, true, theme_.obstacle_edge.bgr(), edge);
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
  blend_draw(img, mask, pixel_box(pts, 6), c.bgr(), c.alpha(), [&](cv::Mat& m, const cv::Scalar& col) {
    poly_line(m, pts, false, col, w);
    // The waypoints as small rings: the handles the editor drags.
    const int r = static_cast<int>(std::lround(px(3.5) * kOne));
    for (std::size_t i = 1; i < pts.size(); ++i) cv::circle(m, pts[i], r, col, w, cv::LINE_AA, kShift);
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
  }
  for (const auto& sweep : view.moving_sweeps) {
    to_fx(camera_, sweep, pts_);
    blend_fill(img, mask_, pts_, theme_.moving_sweep);
  }
  if (view.route.size() >= 2) {
    to_fx(camera_, view.route, pts_);
    const int w = thick(px(theme_.overlay_width));
    blend_draw(img, mask_, pixel_box(pts_, w + 2), theme_.route.bgr(), theme_.route.alpha(),
               [&](cv::Mat& m, const cv::Scalar& c) { poly_line(m, pts_, false, c, w); });
  }
  for (const auto& p : view.sensed_points)
    stamp_dot(img, fx(camera_.to_pixel(p)), theme_.sensed_point.bgr());
  if (leader >= frame.agents.size()) return;
  // Heading arrows from the leader.
  const Vec2 lp = frame.agents[leader].p;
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
  const char* label = to_string(view.step);
  const cv::Point org(static_cast<int>(from.x + camera_.to_pixels(scene_.formation.agent_radius) + px(6)),
                      static_cast<int>(from.y - px(8)));
  stamp_text(img, text_stamp(5, label, fs, thick(px(3))), org, theme_.background.bgr());
  stamp_text(img, text_stamp(6, label, fs, thick(px(1))), org, theme_.hud_text.bgr());
}

const Renderer::TextStamp& Renderer::text_stamp(std::size_t slot, std::string_view text,
                                                double scale, int thickness) {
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

void Renderer::draw_hud(const Frame& frame, cv::Mat& img) {
  const bool has_planner = !frame.planner.free_region.empty() ||
                           !frame.planner.swept_region.empty() ||
                           !frame.planner.sensed_points.empty();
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
  if (frame.finished && frame.reached_goal)
    hud_lines_[n++].assign(to_string(TableStep::Arrived));
  else if (has_planner)
    hud_lines_[n++].assign(to_string(frame.planner.step));
  const double fs = theme_.font_scale * px(1.0);
  const int th = thick(px(1));
  int base = 0;
  const cv::Size one = cv::getTextSize("Hg", cv::FONT_HERSHEY_SIMPLEX, fs, th, &base);
  int width = 0;
  for (std::size_t i = 0; i < n; ++i)
    width = std::max(width, text_stamp(i, hud_lines_[i], fs, th).size.width);
  const int pad = static_cast<int>(px(8));
  const int lh = one.height + static_cast<int>(px(7));
  const cv::Rect box(pad, pad, width + 2 * pad, static_cast<int>(n) * lh + pad);
  const Color& bg = theme_.hud_background;
  blend_solid(img, box, bg.bgr(), bg.alpha());
  for (std::size_t i = 0; i < n; ++i)
    stamp_text(img, text_stamps_[i], cv::Point(2 * pad, pad + static_cast<int>(i + 1) * lh),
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

void Renderer::draw(const Frame& frame, cv::Mat& out) {
  accumulate(frame);
  ensure_background();
  // Static content (grid, bounds, obstacles) comes from the cached layer.
  background_.copyTo(out);

  // The free region goes under everything else.
  // With several formations each one's is tinted in its leader's colour.
  // (A frame from elsewhere may carry fewer planners than the scene has formations.)
  const std::size_t planners = std::min(formation_count(scene_), 1 + frame.other_planners.size());
  if (options_.planner_overlays)
    for (std::size_t k = 0; k < planners; ++k) {
      const PlannerView& view = planner_of(frame, k);
      if (view.free_region.empty()) continue;
      to_fx(camera_, view.free_region, pts_);
      Color fill = k == 0 ? theme_.free_region : theme_.agent_color(scene_, first_agent(scene_, k));
      fill.a = theme_.free_region.a;
      blend_fill(out, mask_, pts_, fill);
    }

  const double r_px = std::max(3.0, camera_.to_pixels(scene_.formation.agent_radius));

  // Goals: tolerance disk (cached with the background), ring and crosshair.
  for (std::size_t k = 0; k < goal_disks_.size(); ++k) {
    const LeaderSpec& goal = leader_of(scene_, k);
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
    for (std::size_t i = 0; i < trails_.size() && i < scene_.agents.size(); ++i) {
      extend_trail(i, w);
      blend_trail(i, theme_.agent_color(scene_, i).bgr(), out);
    }
  }

  if (options_.planner_overlays) {
    for (std::size_t k = 0; k < planners; ++k) {
      const PlannerView& view = planner_of(frame, k);
      const bool has_planner = !view.free_region.empty() || !view.swept_region.empty() ||
                               !view.sensed_points.empty();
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
      const int r = static_cast<int>(std::lround(r_px * kOne));
      for (std::size_t i = 0; i < slots.size(); ++i)
        cv::circle(out, fx(camera_.to_pixel(slots[i])), r, theme_.agent_color(scene_, first + i).bgr(),
                   thick(px(theme_.agent_outline_width)) + 1, cv::LINE_AA, kShift);
    }

  // Agents: disks with an outline and a heading tick.
  for (std::size_t i = 0; i < frame.agents.size(); ++i) {
    const auto& a = frame.agents[i];
    if (!a.p.allFinite()) continue;
    const cv::Point2d c = camera_.to_pixel(a.p);
    const int r = static_cast<int>(std::lround(r_px * kOne));
    cv::circle(out, fx(c), r, theme_.agent_color(scene_, i).bgr(), cv::FILLED, cv::LINE_AA,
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
