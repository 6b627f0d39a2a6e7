#include "formsim/ui/compare.hpp"

#include "render_primitives.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace formsim::ui {

using render_detail::text;

SplitScreen::SplitScreen(const Scene& scene, const std::vector<std::string>& labels, cv::Size size,
                         const Theme& theme)
    : labels_(labels), theme_(theme) {
  const int n = std::max<int>(1, static_cast<int>(labels.size()));
  const int cols = n <= 3 ? n : static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  const int rows = (n + cols - 1) / cols;
  const int pw = size.width / cols, ph = size.height / rows;
  image_ = cv::Mat(size, CV_8UC3, theme.background.bgr());
  for (int i = 0; i < static_cast<int>(labels.size()); ++i) {
    rects_.emplace_back((i % cols) * pw, (i / cols) * ph, pw, ph);
    auto r = std::make_unique<Renderer>(scene, cv::Size(pw, ph), theme);
    r->set_planner_name(labels[i]);
    renderers_.push_back(std::move(r));
  }
}

void SplitScreen::draw(std::size_t i, const Frame& frame) {
  renderers_[i]->draw(frame, panel_);
  panel_.copyTo(image_(rects_[i]));
  draw_label(i, frame);
  // Separators between panels.
  const cv::Rect& r = rects_[i];
  const cv::Scalar sep = theme_.bounds.bgr();
  if (r.x > 0) cv::line(image_, {r.x, r.y}, {r.x, r.y + r.height - 1}, sep, 2);
  if (r.y > 0) cv::line(image_, {r.x, r.y}, {r.x + r.width - 1, r.y}, sep, 2);
}

void SplitScreen::draw_label(std::size_t i, const Frame& frame) {
  const cv::Rect& r = rects_[i];
  const double u = r.height / 720.0;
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
  const int h = s1.height + 2 * pad + base;
  const cv::Rect bar(r.x, r.y + r.height - h, r.width, h);
  render_detail::blend_rect(image_, bar, theme_.split_label_background.bgr(),
                            theme_.split_label_opacity);
  const int y = bar.y + pad + s1.height;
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
