// The plots' drawing toolkit (plot.cpp): antialiased primitives at
// sub-pixel precision, data ranges and ticks, axes that map data onto pixels,
// and legends. Internal to formsim_ui.
#pragma once

#include "render_primitives.hpp"

#include "formsim/ui/theme.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

namespace formsim::ui::plot_detail {

using render_detail::Align;
using render_detail::fx;
using render_detail::kFont;
using render_detail::kOne;
using render_detail::kShift;
using render_detail::ObstacleShape;
using render_detail::text;
using render_detail::text_size;
using render_detail::thick;

// Sizes scale with the figure's width (designed at 1400 px); the inks are
// the theme's figure colours.
struct Style {
  double u = 1;
  cv::Scalar background, ink, grid, muted, marker, legend_edge;
  Style(const Theme& th, double scale)
      : u(scale),
        background(th.figure_background.bgr()),
        ink(th.figure_ink.bgr()),
        grid(th.figure_grid.bgr()),
        muted(th.figure_muted.bgr()),
        marker(th.figure_marker.bgr()),
        legend_edge(th.figure_legend_edge.bgr()) {}
  double tick_font() const { return 0.48 * u; }
  double label_font() const { return 0.56 * u; }
  double title_font() const { return 0.66 * u; }
  int text_thick() const { return thick(1.0 * u); }
  int title_thick() const { return thick(1.6 * u); }
  double px(double v) const { return v * u; }
};

// Text rotated 90 degrees counter-clockwise, centred on `center`.
inline void text_vertical(cv::Mat& img, const std::string& s, cv::Point center, double scale,
                          const cv::Scalar& c, int thick) {
  int base = 0;
  const cv::Size sz = cv::getTextSize(s, kFont, scale, thick, &base);
  cv::Mat mask(sz.height + base + 4, sz.width + 4, CV_8U, cv::Scalar(0));
  cv::putText(mask, s, cv::Point(2, sz.height + 2), kFont, scale, cv::Scalar(255), thick,
              cv::LINE_AA);
  cv::Mat rot;
  cv::rotate(mask, rot, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect dst(center.x - rot.cols / 2, center.y - rot.rows / 2, rot.cols, rot.rows);
  const cv::Rect clip = dst & cv::Rect(0, 0, img.cols, img.rows);
  for (int y = clip.y; y < clip.y + clip.height; ++y)
    for (int x = clip.x; x < clip.x + clip.width; ++x) {
      const double a = rot.at<std::uint8_t>(y - dst.y, x - dst.x) / 255.0;
      if (a <= 0) continue;
      auto& px = img.at<cv::Vec3b>(y, x);
      for (int k = 0; k < 3; ++k)
        px[k] = cv::saturate_cast<std::uint8_t>(px[k] * (1 - a) + c[k] * a);
    }
}

// Fills an obstacle, or a polygon (sub-pixel points), blended at `alpha`:
// drawn on a copy of its pixel box, which is then weighed in.
inline void fill_blend(cv::Mat& img, const ObstacleShape& shape, const cv::Scalar& c,
                       double alpha) {
  if (!shape.circle && shape.corners.size() < 3) return;
  const cv::Rect box = render_detail::pixel_box(shape, 0) & cv::Rect(0, 0, img.cols, img.rows);
  if (box.empty()) return;
  cv::Mat roi = img(box);
  cv::Mat layer = roi.clone();
  const cv::Point off(box.x * static_cast<int>(kOne), box.y * static_cast<int>(kOne));
  render_detail::fill_obstacle(layer, render_detail::shifted(shape, -off), c);
  cv::addWeighted(layer, alpha, roi, 1.0 - alpha, 0.0, roi);
}

inline void fill_blend(cv::Mat& img, const std::vector<cv::Point>& pts, const cv::Scalar& c,
                       double alpha) {
  ObstacleShape polygon;
  polygon.corners = pts;
  fill_blend(img, polygon, c, alpha);
}

// A polyline with optional dashes, in image pixels.
inline void polyline(cv::Mat& img, const std::vector<cv::Point2d>& pts, const cv::Scalar& c,
                     int thick, bool dashed, double dash = 9, double gap = 6) {
  if (pts.size() < 2) return;
  if (!dashed) {
    std::vector<cv::Point> q;
    q.reserve(pts.size());
    for (const auto& p : pts) q.push_back(fx(p));
    cv::polylines(img, std::vector<std::vector<cv::Point>>{q}, false, c, thick, cv::LINE_AA,
                  kShift);
    return;
  }
  double phase = 0;  // distance into the current dash+gap period
  const double period = dash + gap;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const cv::Point2d a = pts[i - 1], b = pts[i];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    double s = 0;
    while (s < len) {
      const double in_period = std::fmod(phase + s, period);
      const bool on = in_period < dash;
      const double left = on ? dash - in_period : period - in_period;
      const double e = std::min(len, s + left);
      if (on) {
        const cv::Point2d p0 = a + (b - a) * (s / len), p1 = a + (b - a) * (e / len);
        cv::line(img, fx(p0), fx(p1), c, thick, cv::LINE_AA, kShift);
      }
      s = e;
    }
    phase = std::fmod(phase + len, period);
  }
}

struct Range {
  double lo = 0, hi = 1;
  double span() const { return hi - lo; }
};

// The range of the finite values, padded; a degenerate range is widened.
inline Range data_range(const std::vector<double>& v, bool from_zero, double pad = 0.06) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double x : v)
    if (std::isfinite(x)) {
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  if (!std::isfinite(lo)) return {0, 1};
  if (from_zero) {
    lo = std::min(lo, 0.0);
    hi = std::max(hi, 0.0);
  }
  // A span below a millionth (a formation that never moved has errors of
  // float rounding) has nothing to show: ticks over it would all read 0.000000.
  if (hi - lo < 1e-6 * std::max(1.0, std::abs(hi))) {
    const double w = std::max(1.0, std::abs(hi) * 0.5);
    return {from_zero && lo >= 0 ? 0.0 : lo - w, hi + w};
  }
  const double p = (hi - lo) * pad;
  return {(from_zero && lo >= 0) ? lo : lo - p, hi + p};
}

struct Ticks {
  std::vector<double> values;
  double step = 1;
};

inline Ticks nice_ticks(Range r, int target) {
  Ticks t;
  const double raw = std::max(r.span(), 1e-12) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  const double nice = f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10;
  t.step = nice * mag;
  for (double v = std::ceil(r.lo / t.step - 1e-9) * t.step; v <= r.hi + 1e-9 * t.step; v += t.step)
    t.values.push_back(std::abs(v) < 1e-9 * t.step ? 0.0 : v);
  return t;
}

inline std::string tick_label(double v, double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", std::min(decimals, 6), v);
  return buf;
}

inline std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// A data rectangle mapped onto a pixel rectangle.
class Axes {
 public:
  Axes(cv::Rect area, Range x, Range y) : area_(area), x_(x), y_(y) {}
  // Shrinks `outer` so that one unit is the same length on both axes, and
  // centres the result.
  static Axes equal(cv::Rect outer, Range x, Range y) {
    const double s = std::min(outer.width / x.span(), outer.height / y.span());
    const int w = static_cast<int>(std::lround(s * x.span()));
    const int h = static_cast<int>(std::lround(s * y.span()));
    return Axes(cv::Rect(outer.x + (outer.width - w) / 2, outer.y + (outer.height - h) / 2, w, h),
                x, y);
  }

  cv::Point2d px(double x, double y) const {
    return {area_.x + (x - x_.lo) / x_.span() * area_.width,
            area_.y + area_.height - (y - y_.lo) / y_.span() * area_.height};
  }
  cv::Point2d px(const Vec2& p) const { return px(p.x(), p.y()); }
  // In the clip image (area's ROI) rather than the figure.
  cv::Point2d local(double x, double y) const {
    const cv::Point2d p = px(x, y);
    return {p.x - area_.x, p.y - area_.y};
  }
  cv::Point2d local(const Vec2& p) const { return local(p.x(), p.y()); }
  double scale_x() const { return area_.width / x_.span(); }
  const cv::Rect& area() const { return area_; }
  const Range& xr() const { return x_; }
  const Range& yr() const { return y_; }

  // Grid, frame, ticks, tick labels, axis labels and title.
  void draw_frame(cv::Mat& img, const Style& st, const std::string& xlabel,
                  const std::string& ylabel, const std::string& title,
                  const std::vector<std::pair<double, std::string>>& xticks = {},
                  bool grid = true) const {
    const int tt = st.text_thick();
    const double tf = st.tick_font();
    const int tick = static_cast<int>(st.px(6));
    std::vector<std::pair<double, std::string>> xt = xticks;
    if (xt.empty()) {
      const Ticks t = nice_ticks(x_, std::max(3, area_.width / static_cast<int>(st.px(110))));
      for (double v : t.values) xt.emplace_back(v, tick_label(v, t.step));
    }
    const Ticks yt = nice_ticks(y_, std::max(3, area_.height / static_cast<int>(st.px(55))));
    if (grid) {
      for (const auto& [v, s] : xt) {
        const int x = static_cast<int>(std::lround(px(v, 0).x));
        cv::line(img, {x, area_.y}, {x, area_.y + area_.height}, st.grid, 1);
      }
      for (double v : yt.values) {
        const int y = static_cast<int>(std::lround(px(0, v).y));
        cv::line(img, {area_.x, y}, {area_.x + area_.width, y}, st.grid, 1);
      }
    }
    cv::rectangle(img, area_, st.ink, thick(st.px(1.2)));
    const int th = text_size("0", tf, tt).height;
    for (const auto& [v, s] : xt) {
      const int x = static_cast<int>(std::lround(px(v, 0).x));
      const int yb = area_.y + area_.height;
      cv::line(img, {x, yb}, {x, yb + tick}, st.ink, thick(st.px(1)));
      text(img, s, {x, yb + tick + th + static_cast<int>(st.px(5))}, tf, st.ink, tt, Align::Center);
    }
    int widest = 0;
    for (double v : yt.values) {
      const int y = static_cast<int>(std::lround(px(0, v).y));
      cv::line(img, {area_.x - tick, y}, {area_.x, y}, st.ink, thick(st.px(1)));
      const std::string s = tick_label(v, yt.step);
      widest = std::max(widest, text_size(s, tf, tt).width);
      text(img, s, {area_.x - tick - static_cast<int>(st.px(4)), y + th / 2}, tf, st.ink, tt,
           Align::Right);
    }
    const double lf = st.label_font();
    const int lh = text_size("Hg", lf, tt).height;
    if (!xlabel.empty())
      text(img, xlabel,
           {area_.x + area_.width / 2,
            area_.y + area_.height + tick + th + lh + static_cast<int>(st.px(16))},
           lf, st.ink, tt, Align::Center);
    if (!ylabel.empty())
      text_vertical(img, ylabel,
                    {area_.x - tick - widest - static_cast<int>(st.px(10)) - lh / 2,
                     area_.y + area_.height / 2},
                    lf, st.ink, tt);
    if (!title.empty())
      text(img, title, {area_.x, area_.y - static_cast<int>(st.px(10))}, st.label_font(), st.ink,
           st.title_thick());
  }

  // A line through data points (breaks at non-finite values), clipped.
  void line(cv::Mat& img, const std::vector<double>& xs, const std::vector<double>& ys,
            const cv::Scalar& c, int thick, bool dashed = false) const {
    cv::Mat roi = img(area_);
    std::vector<cv::Point2d> run;
    auto flush = [&] {
      if (run.size() >= 2) polyline(roi, run, c, thick, dashed);
      run.clear();
    };
    for (std::size_t i = 0; i < xs.size() && i < ys.size(); ++i) {
      if (!std::isfinite(xs[i]) || !std::isfinite(ys[i])) {
        flush();
        continue;
      }
      run.push_back(local(xs[i], ys[i]));
    }
    flush();
  }
  void hline(cv::Mat& img, double y, const cv::Scalar& c, int thick, bool dashed) const {
    line(img, {x_.lo, x_.hi}, {y, y}, c, thick, dashed);
  }
  void vline(cv::Mat& img, double x, const cv::Scalar& c, int thick, bool dashed) const {
    line(img, {x, x}, {y_.lo, y_.hi}, c, thick, dashed);
  }

 private:
  cv::Rect area_;
  Range x_, y_;
};

// Legend entries: what the swatch looks like.
struct LegendEntry {
  enum class Kind { Line, Dashed, Cross, Fill, Disk, Marker };
  std::string label;
  cv::Scalar color;
  Kind kind = Kind::Line;
  double alpha = 1;
};

inline void draw_swatch(cv::Mat& img, const LegendEntry& e, cv::Rect sw, const Style& st) {
  const cv::Point mid(sw.x + sw.width / 2, sw.y + sw.height / 2);
  const int t = thick(st.px(2.5));
  switch (e.kind) {
    case LegendEntry::Kind::Line:
      cv::line(img, {sw.x, mid.y}, {sw.x + sw.width, mid.y}, e.color, t, cv::LINE_AA);
      break;
    case LegendEntry::Kind::Dashed:
      polyline(img, {cv::Point2d(sw.x, mid.y), cv::Point2d(sw.x + sw.width, mid.y)}, e.color, t,
               true, st.px(7), st.px(4));
      break;
    case LegendEntry::Kind::Cross:
      cv::drawMarker(img, mid, e.color, cv::MARKER_TILTED_CROSS, static_cast<int>(st.px(13)),
                     thick(st.px(2.2)), cv::LINE_AA);
      break;
    case LegendEntry::Kind::Fill: {
      const std::vector<cv::Point> pts{fx({double(sw.x), double(sw.y)}),
                                       fx({double(sw.x + sw.width), double(sw.y)}),
                                       fx({double(sw.x + sw.width), double(sw.y + sw.height)}),
                                       fx({double(sw.x), double(sw.y + sw.height)})};
      fill_blend(img, pts, e.color, e.alpha);
      cv::rectangle(img, sw, e.color, 1, cv::LINE_AA);
      break;
    }
    case LegendEntry::Kind::Disk:
      cv::circle(img, mid, sw.height / 2, e.color, cv::FILLED, cv::LINE_AA);
      cv::circle(img, mid, sw.height / 2, st.ink, 1, cv::LINE_AA);
      break;
    case LegendEntry::Kind::Marker:
      cv::line(img, {sw.x, mid.y}, {sw.x + sw.width, mid.y}, e.color, t, cv::LINE_AA);
      cv::circle(img, mid, static_cast<int>(st.px(4.5)), e.color, cv::FILLED, cv::LINE_AA);
      break;
  }
}

// A legend laid out in rows within `width`, its top-left at `origin`; returns its height.
inline int draw_legend(cv::Mat& img, const std::vector<LegendEntry>& entries, cv::Point origin,
                       int width, const Style& st, bool boxed = true) {
  if (entries.empty()) return 0;
  const double f = st.tick_font() * 1.05;
  const int tt = st.text_thick();
  const int sw = static_cast<int>(st.px(30)), sh = static_cast<int>(st.px(14));
  const int gap = static_cast<int>(st.px(22)), pad = static_cast<int>(st.px(9));
  const int row_h = std::max(sh, text_size("Hg", f, tt).height) + static_cast<int>(st.px(10));
  // Lay out first to size the box.
  std::vector<cv::Point> at;
  int x = pad, y = pad, max_x = 0;
  for (const auto& e : entries) {
    const int w = sw + static_cast<int>(st.px(7)) + text_size(e.label, f, tt).width;
    if (x > pad && x + w > width - pad) {
      x = pad;
      y += row_h;
    }
    at.emplace_back(x, y);
    x += w + gap;
    max_x = std::max(max_x, x - gap);
  }
  const int height = y + row_h + pad - static_cast<int>(st.px(6));
  const cv::Rect box(origin.x, origin.y, std::min(width, max_x + pad), height);
  if (boxed) {
    cv::rectangle(img, box, st.background, cv::FILLED);
    cv::rectangle(img, box, st.legend_edge, 1);
  }
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const cv::Point p = origin + at[i];
    const cv::Rect swr(p.x, p.y + (row_h - static_cast<int>(st.px(10)) - sh) / 2, sw, sh);
    draw_swatch(img, entries[i], swr, st);
    const int th = text_size("H", f, tt).height;
    text(img, entries[i].label, {p.x + sw + static_cast<int>(st.px(7)), swr.y + sh / 2 + th / 2}, f,
         st.ink, tt);
  }
  return height;
}

}  // namespace formsim::ui::plot_detail
