#include "formsim/ui/compare.hpp"

#include "formsim/ui/captions.hpp"
#include "formsim/ui/panel_layout.hpp"

#include "render_primitives.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace formsim::ui {

using render_detail::text;

SplitScreen::SplitScreen(const Scene& scene, const std::vector<std::string>& labels, cv::Size size,
                         const Theme& theme, const SplitScreenOptions& options)
    : labels_(labels), theme_(theme), options_(options) {
  unit_ = std::max(0.5, size.height / 720.0);
  const int n = std::max<int>(1, static_cast<int>(labels.size()));
  const int band = title_band_height(options.title, theme.font_scale, unit_);
  const cv::Size area(size.width, size.height - band);
  const WorldRect view = scene_view_rect(scene);
  const PanelGrid grid = choose_panel_grid(area, n, view.width() / std::max(view.height(), 1e-9),
                                           label_height(), theme.margin_px);
  rects_ = panel_rects(area, grid, static_cast<int>(labels.size()), {0, band});
  image_ = cv::Mat(size, CV_8UC3, theme.background.bgr());
  draw_title(image_, options.title, theme, unit_);
  RenderOptions ro;
  ro.agent_scale = options.agent_scale;
  ro.unit_height = size.height;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const cv::Size panel(rects_[i].width, std::max(1, rects_[i].height - label_height()));
    auto r = std::make_unique<Renderer>(scene, panel, theme);
    r->set_options(ro);
    r->set_planner_name(labels[i]);
    renderers_.push_back(std::move(r));
  }
}

int SplitScreen::label_height() const {
  const double fs = std::max(0.4, 0.7 * unit_);
  const int th = std::max(1, static_cast<int>(std::lround(1.6 * unit_)));
  int base = 0;
  const cv::Size s = cv::getTextSize("Hg", cv::FONT_HERSHEY_SIMPLEX, fs, th + 1, &base);
  const int pad = std::max(4, static_cast<int>(std::lround(8 * unit_)));
  return s.height + 2 * pad + base;
}

void SplitScreen::draw(std::size_t i, const Frame& frame) {
  renderers_[i]->draw(frame, panel_);
  const cv::Rect& r = rects_[i];
  panel_.copyTo(image_(cv::Rect(r.tl(), panel_.size())));
  draw_label(i, frame);
  // Separators between panels.
  const cv::Scalar sep = theme_.bounds.bgr();
  const int w = std::max(1, static_cast<int>(std::lround(2 * unit_)));
  if (r.x > 0) cv::line(image_, {r.x, r.y}, {r.x, r.y + r.height - 1}, sep, w);
  if (r.y > rects_.front().y) cv::line(image_, {r.x, r.y}, {r.x + r.width - 1, r.y}, sep, w);
  composed_.release();
}

const cv::Mat& SplitScreen::image() {
  if (!options_.legend) return image_;
  if (composed_.empty()) {
    image_.copyTo(composed_);
    LegendItems items;
    for (const auto& r : renderers_) items |= r->legend_items();
    const cv::Size box = legend_size(items, theme_.font_scale, unit_);
    const int pad = static_cast<int>(std::lround(8 * unit_));
    draw_legend(composed_, {composed_.cols - pad - box.width, rects_.front().y + pad}, items,
                theme_, unit_);
  }
  return composed_;
}

void SplitScreen::draw_label(std::size_t i, const Frame& frame) {
  const cv::Rect& r = rects_[i];
  const double u = unit_;
  const double fs = std::max(0.4, 0.7 * u);
  const int th = std::max(1, static_cast<int>(std::lround(1.6 * u)));
  char buf[160];
  std::snprintf(buf, sizeof buf, "contacts %d", frame.contacts_total);
  const std::string contacts = buf;
  std::string state;
  if (frame.finished) {
    if (frame.reached_goal)
      std::snprintf(buf, sizeof buf, "  reached goal at %.1f s", frame.time);
    else
      std::snprintf(buf, sizeof buf, "  stopped at %.1f s", frame.time);
    state = buf;
  }
  int base = 0;
  const cv::Size s1 = cv::getTextSize(labels_[i], cv::FONT_HERSHEY_SIMPLEX, fs, th, &base);
  const cv::Size s2 = cv::getTextSize(contacts, cv::FONT_HERSHEY_SIMPLEX, fs, th, &base);
  const cv::Size s3 = cv::getTextSize(state, cv::FONT_HERSHEY_SIMPLEX, fs * 0.85, th, &base);
  const int pad = std::max(4, static_cast<int>(std::lround(8 * u)));
  const int gap = 3 * pad;
  const int h = label_height();
  const cv::Rect bar(r.x, r.y + r.height - h, r.width, h);
  // Under the panel's scene, not over it: redrawn whole every time.
  image_(bar).setTo(theme_.background.bgr());
  render_detail::blend_rect(image_, bar, theme_.split_label_background.bgr(),
                            theme_.split_label_opacity);
  const int y = bar.y + (h + s1.height) / 2 - base / 2;
  int x = bar.x + pad;
  text(image_, labels_[i], {x, y}, fs, theme_.split_label_text.bgr(), th + 1);
  x += s1.width + gap;
  const cv::Scalar cc =
      (frame.contacts_total > 0 ? theme_.split_contacts : theme_.split_no_contacts).bgr();
  text(image_, contacts, {x, y}, fs, cc, th);
  x += s2.width;
  if (!state.empty() && x + s3.width < bar.x + bar.width)
    text(image_, state, {x, y}, fs * 0.85, theme_.split_state.bgr(), th);
}

}  // namespace formsim::ui
