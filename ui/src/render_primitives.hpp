// The drawing primitives of the renderer (renderer.cpp, renderer_overlays.cpp),
// the plots (plot_toolkit.hpp) and the editor: sub-pixel points, polygons,
// alpha blending by coverage masks, obstacles and arrows. Internal to
// formsim_ui.
#pragma once

#include "formsim/scene/geometry.hpp"
#include "formsim/scene/scene.hpp"
#include "formsim/ui/camera.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace formsim::ui::render_detail {

constexpr int kShift = 4;  // sub-pixel bits for OpenCV drawing
constexpr double kOne = 1 << kShift;

inline cv::Point fx(const cv::Point2d& p) {
  return {static_cast<int>(std::lround(p.x * kOne)), static_cast<int>(std::lround(p.y * kOne))};
}

inline int thick(double w) { return std::max(1, static_cast<int>(std::lround(w))); }

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

inline cv::Size text_size(const std::string& s, double scale, int thickness) {
  int base = 0;
  return cv::getTextSize(s, kFont, scale, thickness, &base);
}

enum class Align { Left, Center, Right };

// `at` is the baseline point; alignment is horizontal.
inline void text(cv::Mat& img, const std::string& s, cv::Point at, double scale,
                 const cv::Scalar& c, int thickness, Align align = Align::Left) {
  if (align != Align::Left) {
    const cv::Size sz = text_size(s, scale, thickness);
    at.x -= align == Align::Center ? sz.width / 2 : sz.width;
  }
  cv::putText(img, s, at, kFont, scale, c, thickness, cv::LINE_AA);
}

// World points to fixed-point pixels, into `out` (reused: no allocation per
// frame once it has grown).
inline void to_fx(const Camera& cam, const std::vector<Vec2>& pts, std::vector<cv::Point>& out) {
  out.clear();
  for (const auto& p : pts) out.push_back(fx(cam.to_pixel(p)));
}

inline void fill_poly(cv::Mat& img, const std::vector<cv::Point>& fxpts, const cv::Scalar& color) {
  const cv::Point* pts = fxpts.data();
  const int n = static_cast<int>(fxpts.size());
  cv::fillPoly(img, &pts, &n, 1, color, cv::LINE_AA, kShift);
}

inline void poly_line(cv::Mat& img, const std::vector<cv::Point>& fxpts, bool closed,
                      const cv::Scalar& color, int thickness) {
  const cv::Point* pts = fxpts.data();
  const int n = static_cast<int>(fxpts.size());
  cv::polylines(img, &pts, &n, 1, closed, color, thickness, cv::LINE_AA, kShift);
}

// The pixel box of fixed-point points, grown by `margin` pixels.
inline cv::Rect pixel_box(const std::vector<cv::Point>& fxpts, int margin) {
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
inline void blend_coverage(cv::Mat img, const cv::Mat& mask, const cv::Scalar& color,
                           double alpha) {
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

// Weighs `color` into `box` at `alpha` with cv::addWeighted's rounding: the
// editor's and the split screen's panels. (blend_solid is the renderer's.)
inline void blend_rect(cv::Mat& img, cv::Rect box, const cv::Scalar& color, double alpha) {
  box &= cv::Rect(0, 0, img.cols, img.rows);
  if (box.empty()) return;
  cv::Mat roi = img(box);
  const cv::Mat layer(roi.size(), roi.type(), color);
  cv::addWeighted(layer, alpha, roi, 1.0 - alpha, 0.0, roi);
}

// Fills `box` with `color` at `alpha`.
inline void blend_solid(cv::Mat& img, cv::Rect box, const cv::Scalar& color, double alpha) {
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
inline void blend_draw(cv::Mat& img, cv::Mat& mask, cv::Rect box, const cv::Scalar& color,
                       double alpha, F&& draw) {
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
inline void blend_fill(cv::Mat& img, cv::Mat& mask, const std::vector<cv::Point>& fxpts,
                       const Color& color) {
  if (fxpts.size() < 3 || color.a == 0) return;
  blend_draw(img, mask, pixel_box(fxpts, 0), color.bgr(), color.alpha(),
             [&](cv::Mat& m, const cv::Scalar& c) { fill_poly(m, fxpts, c); });
}

// A box's or a polygon's corners in world coordinates; none for a circle.
inline std::vector<Vec2> obstacle_corners(const Obstacle& o) {
  if (o.kind == Obstacle::Kind::Box) {
    const auto c = geom::box_corners(o.center, o.size, o.angle_deg);
    return {c.begin(), c.end()};
  }
  if (o.kind == Obstacle::Kind::Polygon) return o.points;
  return {};
}

// An obstacle in fixed-point pixels. A circle stays a centre and a radius
// for cv::circle, which polygonises it for its radius in pixels (5-degree
// steps from 15 px up, coarser below): within a third of a pixel of the
// true circle at any zoom, where a fixed number of sides in world units
// shows its corners on a large circle.
struct ObstacleShape {
  bool circle = false;
  cv::Point center;                // a circle's
  int radius = 0;                  // a circle's
  std::vector<cv::Point> corners;  // a box's or a polygon's
};

// `view` maps world points (to_pixel) and lengths (to_pixels) to pixels:
// a Camera, or the plots' axes.
template <class View>
ObstacleShape obstacle_shape(const Obstacle& o, const View& view) {
  ObstacleShape s;
  if (o.kind == Obstacle::Kind::Circle) {
    s.circle = true;
    s.center = fx(view.to_pixel(o.center));
    s.radius = static_cast<int>(std::lround(view.to_pixels(o.radius) * kOne));
    return s;
  }
  for (const auto& p : obstacle_corners(o)) s.corners.push_back(fx(view.to_pixel(p)));
  return s;
}

inline ObstacleShape shifted(ObstacleShape s, cv::Point by) {
  s.center += by;
  for (auto& p : s.corners) p += by;
  return s;
}

inline cv::Rect pixel_box(const ObstacleShape& s, int margin) {
  if (!s.circle) return pixel_box(s.corners, margin);
  const cv::Point r(s.radius, s.radius);
  return pixel_box(std::vector<cv::Point>{s.center - r, s.center + r}, margin);
}

inline void fill_obstacle(cv::Mat& img, const ObstacleShape& s, const cv::Scalar& color) {
  if (s.circle)
    cv::circle(img, s.center, s.radius, color, cv::FILLED, cv::LINE_AA, kShift);
  else if (s.corners.size() >= 3)
    fill_poly(img, s.corners, color);
}

inline void outline_obstacle(cv::Mat& img, const ObstacleShape& s, const cv::Scalar& color,
                             int thickness) {
  if (s.circle)
    cv::circle(img, s.center, s.radius, color, thickness, cv::LINE_AA, kShift);
  else if (s.corners.size() >= 3)
    poly_line(img, s.corners, true, color, thickness);
}

inline void draw_obstacle_shape(cv::Mat& img, const ObstacleShape& s, const cv::Scalar& fill,
                                const cv::Scalar& edge, int edge_thickness) {
  fill_obstacle(img, s, fill);
  outline_obstacle(img, s, edge, edge_thickness);
}

// `head_px`: the length of the head's strokes.
inline void arrow(cv::Mat& img, const cv::Point2d& from, const cv::Point2d& to, const cv::Scalar& c,
                  int thickness, double head_px = 10) {
  const double len = std::hypot(to.x - from.x, to.y - from.y);
  if (len < 1) return;
  cv::arrowedLine(img, fx(from), fx(to), c, thickness, cv::LINE_AA, kShift,
                  std::min(0.35, head_px / len));
}

}  // namespace formsim::ui::render_detail
