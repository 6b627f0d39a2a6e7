#include "formsim/ui/plot.hpp"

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

// ---------------------------------------------------------------- recorder

PlotRecorder::PlotRecorder(const Simulation& sim, double snapshot_interval)
    : interval_(snapshot_interval > 0 ? snapshot_interval : 1.0) {
  rec_.label = sim.planner_name();
  rec_.paths.assign(sim.scene().agents.size(), {});
  add(sim.frame(), sim.clearance_now());
}

void PlotRecorder::after_step(const Simulation& sim, const Frame& frame) {
  // The clearance query is the costly part: sample it at 20 Hz of sim time.
  if (frame.time - last_clearance_t_ >= 0.05 - 1e-9) {
    last_clearance_ = sim.clearance_now();
    last_clearance_t_ = frame.time;
  }
  add(frame, last_clearance_);
}

void PlotRecorder::add(const Frame& frame, double clearance) {
  PlotSample s;
  s.t = frame.time;
  s.formation_error = frame.formation_error;
  s.min_clearance = clearance;
  if (!frame.agents.empty()) {
    s.leader_speed = frame.agents[0].v;
    s.leader_turn_rate = frame.agents[0].w;
  }
  s.contacts = frame.contacts_total;
  rec_.samples.push_back(s);

  if (rec_.paths.size() < frame.agents.size()) rec_.paths.resize(frame.agents.size());
  for (std::size_t i = 0; i < frame.agents.size(); ++i) {
    auto& path = rec_.paths[i];
    const Vec2& p = frame.agents[i].p;
    // Keep a point every 0.1 scene units: enough for a smooth line.
    if (path.empty() || (p - path.back()).squaredNorm() > 0.01) path.push_back(p);
  }
  for (const auto& c : frame.new_contacts) rec_.contacts.push_back({c.time, c.point});

  // The latest frame, in place: assigning into last_ reuses its buffers, so
  // recording allocates only when a snapshot is kept.
  PlotSnapshot& snap = last_;
  snap.t = frame.time;
  snap.agents = frame.agents;
  snap.free_region = frame.planner.free_region;
  snap.other_free_regions.resize(frame.other_planners.size());
  for (std::size_t k = 0; k < frame.other_planners.size(); ++k)
    snap.other_free_regions[k] = frame.other_planners[k].free_region;
  snap.obstacle_shifts = frame.obstacle_shifts;
  snap.commanded_slots = frame.planner.commanded_slots;
  if (frame.time + 1e-9 >= next_snapshot_) {
    rec_.snapshots.push_back(snap);
    next_snapshot_ = (std::floor(frame.time / interval_ + 1e-9) + 1) * interval_;
  }
  rec_.end_time = frame.time;
  rec_.reached_goal = frame.reached_goal;
  if (frame.finished && (rec_.snapshots.empty() || rec_.snapshots.back().t != frame.time))
    rec_.snapshots.push_back(last_);
}

// ------------------------------------------------------------ primitives

namespace {

constexpr int kShift = 4;
constexpr double kOne = 1 << kShift;
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kInk(40, 36, 35);
const cv::Scalar kGridInk(228, 226, 222);
const cv::Scalar kMuted(110, 104, 100);
const cv::Scalar kRed(30, 30, 220);

cv::Point fx(const cv::Point2d& p) {
  return {static_cast<int>(std::lround(p.x * kOne)), static_cast<int>(std::lround(p.y * kOne))};
}

int lw(double w) { return std::max(1, static_cast<int>(std::lround(w))); }

// Sizes scale with the figure's width (designed at 1400 px).
struct Style {
  double u = 1;
  double tick_font() const { return 0.48 * u; }
  double label_font() const { return 0.56 * u; }
  double title_font() const { return 0.66 * u; }
  int text_thick() const { return lw(1.0 * u); }
  int title_thick() const { return lw(1.6 * u); }
  double px(double v) const { return v * u; }
};

cv::Size text_size(const std::string& s, double scale, int thick) {
  int base = 0;
  cv::Size sz = cv::getTextSize(s, kFont, scale, thick, &base);
  return sz;
}

enum class Align { Left, Center, Right };

// `at` is the baseline point; alignment is horizontal.
void text(cv::Mat& img, const std::string& s, cv::Point at, double scale, const cv::Scalar& c,
          int thick, Align align = Align::Left) {
  const cv::Size sz = text_size(s, scale, thick);
  if (align == Align::Center) at.x -= sz.width / 2;
  if (align == Align::Right) at.x -= sz.width;
  cv::putText(img, s, at, kFont, scale, c, thick, cv::LINE_AA);
}

// Text rotated 90 degrees counter-clockwise, centred on `center`.
void text_vertical(cv::Mat& img, const std::string& s, cv::Point center, double scale,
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

// Fills a polygon (sub-pixel points) blended at `alpha`.
void fill_blend(cv::Mat& img, const std::vector<cv::Point>& pts, const cv::Scalar& c,
                double alpha) {
  if (pts.size() < 3) return;
  cv::Rect box = cv::boundingRect(pts);
  box = cv::Rect(box.x >> kShift, box.y >> kShift, (box.width >> kShift) + 2,
                 (box.height >> kShift) + 2) &
        cv::Rect(0, 0, img.cols, img.rows);
  if (box.empty()) return;
  cv::Mat roi = img(box);
  cv::Mat layer = roi.clone();
  std::vector<cv::Point> local = pts;
  const cv::Point off(box.x * static_cast<int>(kOne), box.y * static_cast<int>(kOne));
  for (auto& p : local) p -= off;
  cv::fillPoly(layer, std::vector<std::vector<cv::Point>>{local}, c, cv::LINE_AA, kShift);
  cv::addWeighted(layer, alpha, roi, 1.0 - alpha, 0.0, roi);
}

// A polyline with optional dashes, in image pixels.
void polyline(cv::Mat& img, const std::vector<cv::Point2d>& pts, const cv::Scalar& c, int thick,
              bool dashed, double dash = 9, double gap = 6) {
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
Range data_range(const std::vector<double>& v, bool from_zero, double pad = 0.06) {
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
  if (hi - lo < 1e-12) {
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

Ticks nice_ticks(Range r, int target) {
  Ticks t;
  const double raw = std::max(r.span(), 1e-12) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  const double nice = f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10;
  t.step = nice * mag;
  for (double v = std::ceil(r.lo / t.step - 1e-9) * t.step; v <= r.hi + 1e-9 * t.step;
       v += t.step)
    t.values.push_back(std::abs(v) < 1e-9 * t.step ? 0.0 : v);
  return t;
}

std::string tick_label(double v, double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", std::min(decimals, 6), v);
  return buf;
}

std::string fmt(const char* f, double v) {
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
        cv::line(img, {x, area_.y}, {x, area_.y + area_.height}, kGridInk, 1);
      }
      for (double v : yt.values) {
        const int y = static_cast<int>(std::lround(px(0, v).y));
        cv::line(img, {area_.x, y}, {area_.x + area_.width, y}, kGridInk, 1);
      }
    }
    cv::rectangle(img, area_, kInk, lw(st.px(1.2)));
    const int th = text_size("0", tf, tt).height;
    for (const auto& [v, s] : xt) {
      const int x = static_cast<int>(std::lround(px(v, 0).x));
      const int yb = area_.y + area_.height;
      cv::line(img, {x, yb}, {x, yb + tick}, kInk, lw(st.px(1)));
      text(img, s, {x, yb + tick + th + static_cast<int>(st.px(5))}, tf, kInk, tt, Align::Center);
    }
    int widest = 0;
    for (double v : yt.values) {
      const int y = static_cast<int>(std::lround(px(0, v).y));
      cv::line(img, {area_.x - tick, y}, {area_.x, y}, kInk, lw(st.px(1)));
      const std::string s = tick_label(v, yt.step);
      widest = std::max(widest, text_size(s, tf, tt).width);
      text(img, s, {area_.x - tick - static_cast<int>(st.px(4)), y + th / 2}, tf, kInk, tt,
           Align::Right);
    }
    const double lf = st.label_font();
    const int lh = text_size("Hg", lf, tt).height;
    if (!xlabel.empty())
      text(img, xlabel,
           {area_.x + area_.width / 2, area_.y + area_.height + tick + th + lh +
                                            static_cast<int>(st.px(16))},
           lf, kInk, tt, Align::Center);
    if (!ylabel.empty())
      text_vertical(img, ylabel,
                    {area_.x - tick - widest - static_cast<int>(st.px(10)) - lh / 2,
                     area_.y + area_.height / 2},
                    lf, kInk, tt);
    if (!title.empty())
      text(img, title, {area_.x, area_.y - static_cast<int>(st.px(10))}, st.label_font(), kInk,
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

void draw_swatch(cv::Mat& img, const LegendEntry& e, cv::Rect sw, const Style& st) {
  const cv::Point mid(sw.x + sw.width / 2, sw.y + sw.height / 2);
  const int t = lw(st.px(2.5));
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
                     lw(st.px(2.2)), cv::LINE_AA);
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
      cv::circle(img, mid, sw.height / 2, kInk, 1, cv::LINE_AA);
      break;
    case LegendEntry::Kind::Marker:
      cv::line(img, {sw.x, mid.y}, {sw.x + sw.width, mid.y}, e.color, t, cv::LINE_AA);
      cv::circle(img, mid, static_cast<int>(st.px(4.5)), e.color, cv::FILLED, cv::LINE_AA);
      break;
  }
}

// A legend laid out in rows within `width`, its top-left at `origin`; returns its height.
int draw_legend(cv::Mat& img, const std::vector<LegendEntry>& entries, cv::Point origin,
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
    cv::rectangle(img, box, kWhite, cv::FILLED);
    cv::rectangle(img, box, cv::Scalar(190, 186, 182), 1);
  }
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const cv::Point p = origin + at[i];
    const cv::Rect swr(p.x, p.y + (row_h - static_cast<int>(st.px(10)) - sh) / 2, sw, sh);
    draw_swatch(img, entries[i], swr, st);
    const int th = text_size("H", f, tt).height;
    text(img, entries[i].label,
         {p.x + sw + static_cast<int>(st.px(7)), swr.y + sh / 2 + th / 2}, f, kInk, tt);
  }
  return height;
}

// ------------------------------------------------------- scene drawing

std::vector<Vec2> obstacle_outline(const Obstacle& o) {
  std::vector<Vec2> pts;
  if (o.kind == Obstacle::Kind::Box) {
    const double a = o.angle_deg * M_PI / 180.0;
    const Vec2 ux(std::cos(a), std::sin(a)), uy(-std::sin(a), std::cos(a));
    const double hx = 0.5 * o.size.x(), hy = 0.5 * o.size.y();
    pts = {o.center - hx * ux - hy * uy, o.center + hx * ux - hy * uy,
           o.center + hx * ux + hy * uy, o.center - hx * ux + hy * uy};
  } else if (o.kind == Obstacle::Kind::Polygon) {
    pts = o.points;
  } else {
    for (int i = 0; i < 48; ++i) {
      const double a = 2 * M_PI * i / 48;
      pts.push_back(o.center + o.radius * Vec2(std::cos(a), std::sin(a)));
    }
  }
  return pts;
}

std::vector<cv::Point> to_fx(const Axes& ax, const std::vector<Vec2>& pts) {
  std::vector<cv::Point> out;
  out.reserve(pts.size());
  for (const auto& p : pts) out.push_back(fx(ax.local(p)));
  return out;
}

// The region a trajectory figure shows: the scene's bounds, widened to hold
// every path point.
std::pair<Range, Range> trajectory_ranges(const Scene& scene,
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
void draw_motion_path(cv::Mat& roi, const Axes& ax, const Obstacle& o, double duration,
                      const Theme& th, const Style& st) {
  std::vector<Vec2> path = motion_path(o);
  if (path.empty()) path = {obstacle_reference(o), obstacle_reference(o) + motion_offset(o, duration)};
  cv::polylines(roi, std::vector<std::vector<cv::Point>>{to_fx(ax, path)}, false,
                th.motion_path.bgr(), lw(st.px(1.5)), cv::LINE_AA, kShift);
}

void draw_scene(cv::Mat& img, const Axes& ax, const Scene& scene, const Theme& th,
                const Style& st) {
  cv::Mat roi = img(ax.area());
  roi.setTo(th.background.bgr());
  if (scene.bounds) {
    const auto& b = *scene.bounds;
    const cv::Point2d p0 = ax.local(b.xmin, b.ymax), p1 = ax.local(b.xmax, b.ymin);
    cv::rectangle(roi, fx(p0), fx(p1), th.bounds.bgr(), lw(st.px(2.5)), cv::LINE_AA, kShift);
  }
  for (const auto& o : scene.obstacles) {
    if (o.motion) {
      // A moving obstacle: its path, and its start drawn faintly;
      // the snapshots show where it was.
      draw_motion_path(roi, ax, o, scene.time.duration, th, st);
      fill_blend(roi, to_fx(ax, obstacle_outline(o)), th.moving_obstacle.bgr(), 0.3);
      continue;
    }
    const auto pts = to_fx(ax, obstacle_outline(o));
    cv::fillPoly(roi, std::vector<std::vector<cv::Point>>{pts}, th.obstacle.bgr(), cv::LINE_AA,
                 kShift);
    cv::polylines(roi, std::vector<std::vector<cv::Point>>{pts}, true, th.obstacle_edge.bgr(),
                  lw(st.px(1)), cv::LINE_AA, kShift);
  }
  // The goals: a ring of the goal tolerance and a filled centre.
  for (std::size_t k = 0; k < formation_count(scene); ++k) {
    const LeaderSpec& L = leader_of(scene, k);
    const cv::Point2d g = ax.local(L.goal);
    const double gr = std::max(st.px(5), ax.scale_x() * L.goal_tolerance);
    cv::circle(roi, fx(g), static_cast<int>(std::lround(gr * kOne)), th.goal.bgr(),
               lw(st.px(2)), cv::LINE_AA, kShift);
    cv::drawMarker(roi, cv::Point(static_cast<int>(g.x), static_cast<int>(g.y)), th.goal.bgr(),
                   cv::MARKER_STAR, static_cast<int>(st.px(16)), lw(st.px(2)), cv::LINE_AA);
  }
}

std::vector<std::vector<int>> leader_indices(const Scene& scene) {
  std::map<std::string, int> index;
  for (std::size_t i = 0; i < scene.agents.size(); ++i)
    index[scene.agents[i].id] = static_cast<int>(i);
  std::vector<std::vector<int>> out(scene.agents.size());
  for (std::size_t i = 0; i < scene.agents.size(); ++i)
    for (const auto& id : scene.agents[i].leaders)
      if (auto it = index.find(id); it != index.end()) out[i].push_back(it->second);
  return out;
}

void draw_snapshot(cv::Mat& img, const Axes& ax, const Scene& scene, const PlotSnapshot& s,
                   const Theme& th, const Style& st, bool label) {
  cv::Mat roi = img(ax.area());
  if (s.free_region.size() >= 3) {
    const auto pts = to_fx(ax, s.free_region);
    fill_blend(roi, pts, th.free_region.bgr(), std::max(0.18, th.free_region.alpha()));
    cv::polylines(roi, std::vector<std::vector<cv::Point>>{pts}, true,
                  th.swept_region.bgr(), lw(st.px(1)), cv::LINE_AA, kShift);
  }
  // The other formations' free regions, in their leaders' colours.
  for (std::size_t k = 0; k < s.other_free_regions.size() && k + 1 < scene.formations.size(); ++k) {
    if (s.other_free_regions[k].size() < 3) continue;
    const auto pts = to_fx(ax, s.other_free_regions[k]);
    const cv::Scalar c = th.agent_color(scene, first_agent(scene, k + 1)).bgr();
    fill_blend(roi, pts, c, std::max(0.18, th.free_region.alpha()));
    cv::polylines(roi, std::vector<std::vector<cv::Point>>{pts}, true, c, lw(st.px(1)), cv::LINE_AA, kShift);
  }
  for (const ObstacleShift& m : s.obstacle_shifts) {
    if (m.obstacle < 0 || static_cast<std::size_t>(m.obstacle) >= scene.obstacles.size()) continue;
    const auto pts = to_fx(ax, obstacle_outline(translated(scene.obstacles[static_cast<std::size_t>(m.obstacle)], m.offset)));
    fill_blend(roi, pts, th.moving_obstacle.bgr(), 0.75);
    cv::polylines(roi, std::vector<std::vector<cv::Point>>{pts}, true, th.obstacle_edge.bgr(),
                  lw(st.px(1)), cv::LINE_AA, kShift);
  }
  const auto leaders = leader_indices(scene);
  for (std::size_t i = 0; i < s.agents.size() && i < leaders.size(); ++i)
    for (int j : leaders[i])
      if (j >= 0 && static_cast<std::size_t>(j) < s.agents.size())
        cv::line(roi, fx(ax.local(s.agents[i].p)), fx(ax.local(s.agents[j].p)),
                 th.formation_edge.bgr(), lw(st.px(1.2)), cv::LINE_AA, kShift);
  const double r = std::max(st.px(3), ax.scale_x() * scene.formation.agent_radius);
  // The commanded (reshaped) slots, as rings the agents are steered into.
  for (std::size_t i = 0; i < s.commanded_slots.size(); ++i)
    cv::circle(roi, fx(ax.local(s.commanded_slots[i])), static_cast<int>(std::lround(r * kOne)),
               th.agent_color(scene, i).bgr(), lw(st.px(1.2)), cv::LINE_AA, kShift);
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    const cv::Point2d c = ax.local(s.agents[i].p);
    cv::circle(roi, fx(c), static_cast<int>(std::lround(r * kOne)),
               th.agent_color(scene, i).bgr(), cv::FILLED, cv::LINE_AA, kShift);
    cv::circle(roi, fx(c), static_cast<int>(std::lround(r * kOne)), th.agent_outline.bgr(), 1,
               cv::LINE_AA, kShift);
    const cv::Point2d h = c + cv::Point2d(std::cos(s.agents[i].theta), -std::sin(s.agents[i].theta)) * r;
    cv::line(roi, fx(c), fx(h), th.heading.bgr(), lw(st.px(1.5)), cv::LINE_AA, kShift);
  }
  if (label && !s.agents.empty()) {
    const cv::Point2d c = ax.local(s.agents[0].p);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%gs", std::round(s.t * 10) / 10);
    const double f = st.tick_font() * 0.9;
    text(roi, buf, cv::Point(static_cast<int>(c.x + r + st.px(3)), static_cast<int>(c.y - r - st.px(3))),
         f, kWhite, st.text_thick() + lw(st.px(2.5)));
    text(roi, buf, cv::Point(static_cast<int>(c.x + r + st.px(3)), static_cast<int>(c.y - r - st.px(3))),
         f, kInk, st.text_thick());
  }
}

void draw_path(cv::Mat& img, const Axes& ax, const std::vector<Vec2>& path, const cv::Scalar& c,
               int thick, bool dashed = false) {
  std::vector<double> xs, ys;
  xs.reserve(path.size());
  ys.reserve(path.size());
  for (const auto& p : path) {
    xs.push_back(p.x());
    ys.push_back(p.y());
  }
  ax.line(img, xs, ys, c, thick, dashed);
}

void draw_contacts(cv::Mat& img, const Axes& ax, const std::vector<PlotContact>& contacts,
                   const Style& st) {
  cv::Mat roi = img(ax.area());
  for (const auto& c : contacts) {
    const cv::Point2d p = ax.local(c.point);
    cv::drawMarker(roi, cv::Point(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))),
                   kRed, cv::MARKER_TILTED_CROSS, static_cast<int>(st.px(14)), lw(st.px(2.4)),
                   cv::LINE_AA);
  }
}

// Snapshot times: a round interval that gives at most about ten of them.
std::vector<const PlotSnapshot*> pick_snapshots(const RunRecord& run) {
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
    if (last->t - out.back()->t < 0.4 * every) out.back() = last;
    else out.push_back(last);
  }
  return out;
}

std::string planner_title(const Scene& scene, const std::string& planner, const Metrics* m) {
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

}  // namespace

// ------------------------------------------------------------ run figure

cv::Mat plot_run(const Scene& scene, const RunRecord& run, const Metrics* metrics,
                 const Theme& theme, cv::Size size) {
  cv::Mat img(size, CV_8UC3, kWhite);
  Style st;
  st.u = size.width / 1400.0;
  const int W = size.width, H = size.height;
  auto P = [&](double v) { return static_cast<int>(std::lround(st.px(v))); };

  // Title.
  text(img, planner_title(scene, run.label, metrics), {P(90), P(40)}, st.title_font(), kInk,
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
    draw_path(img, ax, run.paths[i], theme.agent_color(scene, i).bgr(), lw(st.px(2)));
  for (const auto* s : snaps) draw_snapshot(img, ax, scene, *s, theme, st, true);
  draw_contacts(img, ax, run.contacts, st);
  ax.draw_frame(img, st, "x (scene units, 0.1 m)", "y (scene units)", "", {}, false);

  std::vector<LegendEntry> legend;
  for (std::size_t i = 0; i < scene.agents.size(); ++i) {
    const bool leader = scene.agents[i].role == Role::Leader;
    std::string l = scene.agents[i].id;
    l += leader ? " path (leader)" : " path";
    legend.push_back({l, theme.agent_color(scene, i).bgr(), LegendEntry::Kind::Line});
  }
  legend.push_back({"formation snapshot", theme.agent_color(0, true).bgr(), LegendEntry::Kind::Disk});
  legend.push_back({"free region at snapshot", theme.free_region.bgr(), LegendEntry::Kind::Fill,
                    std::max(0.18, theme.free_region.alpha())});
  legend.push_back({"obstacle", theme.obstacle.bgr(), LegendEntry::Kind::Fill, 1.0});
  if (std::any_of(run.snapshots.begin(), run.snapshots.end(),
                  [](const PlotSnapshot& s) { return !s.commanded_slots.empty(); }))
    legend.push_back({"reshaped slots (ring)", theme.agent_color(0, true).bgr(), LegendEntry::Kind::Line});
  if (max_obstacle_speed(scene) > 0)
    legend.push_back({"moving obstacle", theme.moving_obstacle.bgr(), LegendEntry::Kind::Fill, 0.75});
  legend.push_back({"goal", theme.goal.bgr(), LegendEntry::Kind::Line});
  {
    char buf[64];
    std::snprintf(buf, sizeof buf, "contact (%zu)", run.contacts.size());
    legend.push_back({buf, kRed, LegendEntry::Kind::Cross});
  }
  draw_legend(img, legend, {ax.area().x, ax.area().y + ax.area().height + P(72)},
              W - ax.area().x - P(30), st);

  // Time series, 2 x 2.
  std::vector<double> t, ferr, clr, v, w;
  for (const auto& s : run.samples) {
    t.push_back(s.t);
    ferr.push_back(s.formation_error);
    clr.push_back(std::isfinite(s.min_clearance) && s.min_clearance < 1e6 ? s.min_clearance
                                                                           : NAN);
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
  const double eps = scene.formation.epsilon;
  // Room above the data for the legend box.
  auto headroom = [](Range r) {
    r.hi += 0.3 * r.span();
    return r;
  };
  auto contact_ticks = [&](const Axes& a) {
    cv::Mat roi = img(a.area());
    for (const auto& c : run.contacts) {
      const cv::Point2d p = a.local(c.t, a.yr().lo);
      cv::drawMarker(roi, cv::Point(static_cast<int>(p.x), static_cast<int>(p.y - st.px(8))), kRed,
                     cv::MARKER_TILTED_CROSS, P(11), lw(st.px(2)), cv::LINE_AA);
    }
  };
  const cv::Scalar leader_c = theme.agent_color(0, true).bgr();
  const cv::Scalar blue = series_color(0);
  {
    const Axes a(cells[0], tr, headroom(data_range(ferr, true)));
    a.draw_frame(img, st, "time (s)", "error / d", "formation error (max over pairs)");
    a.vline(img, scene.formation.settle_time, kMuted, 1, true);
    a.line(img, t, ferr, blue, lw(st.px(2)));
    contact_ticks(a);
    draw_legend(img, {{"|l - l_d| / d", blue, LegendEntry::Kind::Line},
                      {"settle time", kMuted, LegendEntry::Kind::Dashed}},
                {a.area().x + a.area().width - P(300), a.area().y + P(8)}, P(292), st);
  }
  {
    std::vector<double> with_eps = clr;
    with_eps.push_back(eps);
    with_eps.push_back(0);
    const Axes a(cells[1], tr, headroom(data_range(with_eps, true)));
    a.draw_frame(img, st, "time (s)", "clearance (units)", "minimum clearance");
    a.hline(img, eps, kRed, lw(st.px(1.6)), true);
    a.hline(img, 0, kInk, 1, false);
    a.line(img, t, clr, blue, lw(st.px(2)));
    contact_ticks(a);
    char buf[64];
    std::snprintf(buf, sizeof buf, "epsilon = %g", eps);
    draw_legend(img, {{"min clearance", blue, LegendEntry::Kind::Line},
                      {buf, kRed, LegendEntry::Kind::Dashed}},
                {a.area().x + a.area().width - P(300), a.area().y + P(8)}, P(292), st);
  }
  {
    std::vector<double> vr = v;
    vr.push_back(scene.leader.speed);
    const Axes a(cells[2], tr, data_range(vr, true));
    a.draw_frame(img, st, "time (s)", "speed (units/s)", "leader speed v1 (commanded)");
    a.line(img, t, v, leader_c, lw(st.px(2)));
  }
  {
    const Axes a(cells[3], tr, data_range(w, false));
    a.draw_frame(img, st, "time (s)", "turn rate (deg/s)", "leader turn rate w1 (commanded)");
    a.hline(img, 0, kMuted, 1, false);
    a.line(img, t, w, leader_c, lw(st.px(2)));
  }
  return img;
}

// -------------------------------------------------------- compare figure

cv::Mat plot_compare(const Scene& scene, const std::vector<RunRecord>& runs,
                     const std::vector<Metrics>& metrics, const Theme& theme, cv::Size size) {
  cv::Mat img(size, CV_8UC3, kWhite);
  Style st;
  st.u = size.width / 1400.0;
  const int W = size.width, H = size.height;
  auto P = [&](double v) { return static_cast<int>(std::lround(st.px(v))); };

  std::string title = scene.name.empty() ? std::string("scene") : scene.name;
  title += "  |  leader paths by planner";
  text(img, title, {P(90), P(40)}, st.title_font(), kInk, st.title_thick());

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
    const cv::Scalar c = series_color(k);
    if (!r.paths.empty()) draw_path(img, ax, r.paths[0], c, lw(st.px(2.6)), k % 2 == 1);
    // The final formation, in the planner's colour.
    if (!r.snapshots.empty()) {
      cv::Mat roi = img(ax.area());
      const double rad = std::max(st.px(3), ax.scale_x() * scene.formation.agent_radius);
      for (const auto& a : r.snapshots.back().agents) {
        cv::circle(roi, fx(ax.local(a.p)), static_cast<int>(std::lround(rad * kOne)), c,
                   cv::FILLED, cv::LINE_AA, kShift);
        cv::circle(roi, fx(ax.local(a.p)), static_cast<int>(std::lround(rad * kOne)), kInk, 1,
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
  legend.push_back({"final formation", kMuted, LegendEntry::Kind::Disk});
  legend.push_back({"obstacle", theme.obstacle.bgr(), LegendEntry::Kind::Fill, 1.0});
  if (max_obstacle_speed(scene) > 0)
    legend.push_back({"moving obstacle", theme.moving_obstacle.bgr(), LegendEntry::Kind::Fill, 0.75});
  {
    char buf[64];
    std::snprintf(buf, sizeof buf, "contact (%zu, any planner)", total_contacts);
    legend.push_back({buf, kRed, LegendEntry::Kind::Cross});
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
        text(roi, "n/a", {static_cast<int>(p.x), static_cast<int>(p.y)}, st.tick_font(), kMuted,
             st.text_thick(), Align::Center);
        continue;
      }
      const cv::Point2d p0 = a.local(x - half, std::max(yr2.lo, 0.0));
      const cv::Point2d p1 = a.local(x + half, vals[k]);
      cv::rectangle(roi, fx(p0), fx(p1), series_color(k), cv::FILLED, cv::LINE_AA, kShift);
      const bool whole = std::abs(vals[k] - std::round(vals[k])) < 1e-9;
      const std::string s = (whole || std::abs(vals[k]) >= 100) ? fmt("%.0f", vals[k])
                            : std::abs(vals[k]) >= 10 ? fmt("%.1f", vals[k])
                                                      : fmt("%.3g", vals[k]);
      const double ytext = std::min(p0.y, p1.y) - st.px(6);
      text(roi, s, {static_cast<int>(p1.x - (p1.x - p0.x) / 2), static_cast<int>(std::max(ytext, st.px(14)))},
           st.tick_font(), kInk, st.text_thick(), Align::Center);
    }
  }
  return img;
}

// ------------------------------------------------------------ line charts

cv::Scalar series_color(std::size_t i) {
  // Okabe-Ito, as BGR.
  static const cv::Scalar palette[] = {
      {178, 114, 0},   {0, 159, 230},  {115, 158, 0},  {167, 121, 204},
      {0, 94, 213},    {233, 180, 86}, {66, 228, 240}, {60, 60, 60}};
  return palette[i % (sizeof palette / sizeof palette[0])];
}

void draw_chart(cv::Mat& img, cv::Rect area, const Chart& chart) {
  Style st;
  st.u = img.cols / 1200.0;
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
    a.vline(img, x, kRed, lw(st.px(1.6)), true);
    const cv::Point2d p = a.px(x, yr.hi);
    text(img, note, {static_cast<int>(p.x + st.px(6)), static_cast<int>(p.y + st.px(20))},
         st.tick_font(), kRed, st.text_thick());
  }
  std::vector<LegendEntry> legend;
  for (const auto& s : chart.series) {
    a.line(img, s.x, s.y, s.color, lw(st.px(2.2)), s.dashed);
    if (s.markers) {
      cv::Mat roi = img(a.area());
      for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
        if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]))
          cv::circle(roi, fx(a.local(s.x[i], s.y[i])), static_cast<int>(st.px(4) * kOne),
                     s.color, cv::FILLED, cv::LINE_AA, kShift);
    }
    if (!s.label.empty())
      legend.push_back({s.label, s.color,
                        s.dashed ? LegendEntry::Kind::Dashed : LegendEntry::Kind::Marker});
  }
  if (legend.size() > 12) legend.resize(12);
  draw_legend(img, legend, {plot.x + plot.width + P(12), plot.y}, legend_w - P(12), st, false);
}

cv::Mat plot_charts(const std::string& title, const std::vector<Chart>& charts, cv::Size size) {
  cv::Mat img(size, CV_8UC3, kWhite);
  Style st;
  st.u = size.width / 1200.0;
  text(img, title, {static_cast<int>(st.px(95)), static_cast<int>(st.px(38))}, st.title_font(),
       kInk, st.title_thick());
  if (charts.empty()) return img;
  const int top = static_cast<int>(st.px(55));
  const int h = (size.height - top) / static_cast<int>(charts.size());
  for (std::size_t i = 0; i < charts.size(); ++i)
    draw_chart(img, cv::Rect(0, top + static_cast<int>(i) * h, size.width, h), charts[i]);
  return img;
}

}  // namespace formsim::ui
