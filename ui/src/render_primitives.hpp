// The renderer's drawing primitives (renderer.cpp, renderer_overlays.cpp):
// sub-pixel points, polygons, alpha blending by coverage masks, obstacle
// outlines and arrows. Internal to formsim_ui.
#pragma once

#include "formsim/scene/scene.hpp"
#include "formsim/ui/camera.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace formsim::ui::render_detail {

constexpr int kShift = 4;  // sub-pixel bits for OpenCV drawing
constexpr double kOne = 1 << kShift;

inline cv::Point fx(const cv::Point2d& p) {
  return {static_cast<int>(std::lround(p.x * kOne)), static_cast<int>(std::lround(p.y * kOne))};
}

inline int thick(double w) { return std::max(1, static_cast<int>(std::lround(w))); }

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
inline void blend_coverage(cv::Mat img, const cv::Mat& mask, const cv::Scalar& color, double alpha) {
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
inline void blend_draw(cv::Mat& img, cv::Mat& mask, cv::Rect box, const cv::Scalar& color, double alpha,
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
inline void blend_fill(cv::Mat& img, cv::Mat& mask, const std::vector<cv::Point>& fxpts,
                const Color& color) {
  if (fxpts.size() < 3 || color.a == 0) return;
  blend_draw(img, mask, pixel_box(fxpts, 0), color.bgr(), color.alpha(),
             [&](cv::Mat& m, const cv::Scalar& c) { fill_poly(m, fxpts, c); });
}

inline std::vector<Vec2> obstacle_outline(const Obstacle& o) {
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

inline void arrow(cv::Mat& img, const cv::Point2d& from, const cv::Point2d& to, const cv::Scalar& c,
           int thickness) {
  const double len = std::hypot(to.x - from.x, to.y - from.y);
  if (len < 1) return;
  cv::arrowedLine(img, fx(from), fx(to), c, thickness, cv::LINE_AA, kShift,
                  std::min(0.35, 10.0 / len));
}

}  // namespace formsim::ui::render_detail
