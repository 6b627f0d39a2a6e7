#include "formsim/ui/captions.hpp"

#include "render_primitives.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace formsim::ui {

using namespace render_detail;

namespace {

constexpr double kLegendText = 0.9;  // of the HUD's font scale
constexpr double kTitleText = 1.7;

struct LegendMetrics {
  double fs;
  int th, pad, swatch_w, swatch_h, gap, line_h, text_h;
};

LegendMetrics legend_metrics(double font_scale, double unit) {
  LegendMetrics m{};
  m.fs = font_scale * kLegendText * unit;
  m.th = thick(unit);
  m.text_h = text_size("Hg", m.fs, m.th).height;
  m.pad = static_cast<int>(std::lround(8 * unit));
  m.swatch_w = static_cast<int>(std::lround(24 * unit));
  m.swatch_h = std::max(m.text_h, static_cast<int>(std::lround(11 * unit)));
  m.gap = static_cast<int>(std::lround(7 * unit));
  m.line_h = m.swatch_h + static_cast<int>(std::lround(7 * unit));
  return m;
}

void draw_swatch(cv::Mat& img, LegendItem item, cv::Rect r, const Theme& theme, double unit) {
  cv::Mat mask;
  const cv::Point2d l(r.x, r.y + 0.5 * r.height), rt(r.x + r.width, r.y + 0.5 * r.height);
  auto box_pts = [&] {
    return std::vector<cv::Point>{fx({double(r.x), double(r.y)}),
                                  fx({double(r.x + r.width), double(r.y)}),
                                  fx({double(r.x + r.width), double(r.y + r.height)}),
                                  fx({double(r.x), double(r.y + r.height)})};
  };
  switch (item) {
    case LegendItem::FreeRegion:
      blend_fill(img, mask, box_pts(), theme.free_region);
      break;
    case LegendItem::PredictedMotion:
      blend_fill(img, mask, box_pts(), theme.moving_sweep);
      break;
    case LegendItem::SweptRegion: {
      const std::vector<cv::Point> pts = box_pts();
      const int w = thick(theme.overlay_width * unit);
      blend_draw(img, mask, pixel_box(pts, w + 2), theme.swept_region.bgr(),
                 theme.swept_region.alpha(),
                 [&](cv::Mat& m, const cv::Scalar& c) { poly_line(m, pts, true, c, w); });
      break;
    }
    case LegendItem::ChosenHeading:
    case LegendItem::GoalHeading: {
      const Color& c =
          item == LegendItem::ChosenHeading ? theme.chosen_heading : theme.goal_heading;
      arrow(img, l, rt, c.bgr(), thick(theme.arrow_width * unit), 10 * unit);
      break;
    }
    case LegendItem::SensedPoints: {
      const int rad =
          std::max(1, static_cast<int>(std::lround(theme.sensed_point_radius * unit * kOne)));
      // A short run of returns, as they line an obstacle's edge in the scene.
      for (int k = 0; k < 7; ++k)
        cv::circle(img,
                   fx({r.x + r.width * (0.08 + 0.14 * k), r.y + r.height * (k % 2 ? 0.4 : 0.6)}),
                   rad, theme.sensed_point.bgr(), cv::FILLED, cv::LINE_AA, kShift);
      break;
    }
    case LegendItem::Route: {
      const std::vector<cv::Point> pts{fx(l), fx(rt)};
      const int w = thick(theme.overlay_width * unit);
      blend_draw(img, mask, pixel_box(pts, w + 2), theme.route.bgr(), theme.route.alpha(),
                 [&](cv::Mat& m, const cv::Scalar& c) { poly_line(m, pts, false, c, w); });
      break;
    }
    case LegendItem::Contact:
      cv::drawMarker(img, cv::Point(r.x + r.width / 2, r.y + r.height / 2), theme.contact.bgr(),
                     cv::MARKER_TILTED_CROSS,
                     static_cast<int>(std::lround(theme.contact_size * unit)),
                     thick(theme.contact_width * unit), cv::LINE_AA);
      break;
  }
}

}  // namespace

const char* legend_label(LegendItem item) {
  switch (item) {
    case LegendItem::FreeRegion:
      return "free region";
    case LegendItem::SweptRegion:
      return "swept region";
    case LegendItem::ChosenHeading:
      return "chosen heading";
    case LegendItem::GoalHeading:
      return "goal heading";
    case LegendItem::SensedPoints:
      return "sensed points";
    case LegendItem::PredictedMotion:
      return "predicted motion";
    case LegendItem::Route:
      return "route";
    case LegendItem::Contact:
      return "contact";
  }
  return "";
}

cv::Size legend_size(const LegendItems& items, double font_scale, double unit) {
  if (items.none()) return {0, 0};
  const LegendMetrics m = legend_metrics(font_scale, unit);
  int text_w = 0;
  for (std::size_t i = 0; i < kLegendItems; ++i)
    if (items.test(i))
      text_w = std::max(text_w, text_size(legend_label(LegendItem(i)), m.fs, m.th).width);
  const int rows = static_cast<int>(items.count());
  return {2 * m.pad + m.swatch_w + m.gap + text_w,
          2 * m.pad + rows * m.line_h - (m.line_h - m.swatch_h)};
}

void draw_legend(cv::Mat& img, cv::Point at, const LegendItems& items, const Theme& theme,
                 double unit) {
  if (items.none()) return;
  const LegendMetrics m = legend_metrics(theme.font_scale, unit);
  const cv::Size size = legend_size(items, theme.font_scale, unit);
  blend_solid(img, cv::Rect(at, size), theme.hud_background.bgr(), theme.hud_background.alpha());
  int y = at.y + m.pad;
  for (std::size_t i = 0; i < kLegendItems; ++i) {
    if (!items.test(i)) continue;
    const cv::Rect swatch(at.x + m.pad, y, m.swatch_w, m.swatch_h);
    // Drawn in a small view of the image, so translucent swatches blend
    // through masks of their own size, not the frame's.
    const cv::Rect cell = cv::Rect(swatch.tl() - cv::Point(m.pad, m.pad / 2),
                                   swatch.size() + cv::Size(2 * m.pad, m.pad)) &
                          cv::Rect(0, 0, img.cols, img.rows);
    if (!cell.empty()) {
      cv::Mat view = img(cell);
      draw_swatch(view, LegendItem(i), swatch - cell.tl(), theme, unit);
    }
    const int baseline = y + (m.swatch_h + m.text_h) / 2;
    text(img, legend_label(LegendItem(i)), {swatch.x + m.swatch_w + m.gap, baseline}, m.fs,
         theme.hud_text.bgr(), m.th);
    y += m.line_h;
  }
}

int title_band_height(const std::string& title, double font_scale, double unit) {
  if (title.empty()) return 0;
  const double fs = font_scale * kTitleText * unit;
  const int h = text_size("Hg", fs, thick(2 * unit)).height;
  return h + 2 * static_cast<int>(std::lround(10 * unit));
}

void draw_title(cv::Mat& img, const std::string& title, const Theme& theme, double unit) {
  const int band = title_band_height(title, theme.font_scale, unit);
  if (band == 0) return;
  const double fs = theme.font_scale * kTitleText * unit;
  const int th = thick(2 * unit);
  const int h = text_size("Hg", fs, th).height;
  img(cv::Rect(0, 0, img.cols, std::min(band, img.rows))).setTo(theme.background.bgr());
  text(img, title, {img.cols / 2, (band + h) / 2}, fs, theme.hud_text.bgr(), th, Align::Center);
}

}  // namespace formsim::ui
