// What the editor window draws over the renderer's frame: the selection,
// the HUD, the status line and the controls.
#include "editor_window.hpp"

#include "render_primitives.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace formsim::ui::editor_detail {

using render_detail::text;

namespace {

void panel(cv::Mat& img, cv::Rect box, const Color& c) {
  render_detail::blend_rect(img, box, c.bgr(), c.alpha());
}

}  // namespace

void EditorWindow::draw() {
  renderer_.set_camera(model_.camera());
  renderer_.draw(sim_->frame(), image_);
  draw_selection();
  draw_hud();
  draw_status();
  if (help_) draw_help();
}

void EditorWindow::draw_selection() {
  const Selection& s = model_.selection();
  const Camera& cam = model_.camera();
  const cv::Scalar c = theme_.chosen_heading.bgr();
  const int th = std::max(2, static_cast<int>(std::lround(px(2))));
  const Scene& scene = model_.scene();
  switch (s.kind) {
    case Selection::Kind::None:
      return;
    case Selection::Kind::Goal: {
      if (s.formation < 0 || static_cast<std::size_t>(s.formation) >= scene.formations.size())
        return;
      const FormationEntry& e = scene.formations[static_cast<std::size_t>(s.formation)];
      const double r =
          cam.to_pixels(std::max(e.leader.goal_tolerance, e.formation.agent_radius)) + px(5);
      cv::circle(image_, cam.to_pixel(e.leader.goal), static_cast<int>(r), c, th, cv::LINE_AA);
      return;
    }
    case Selection::Kind::Agent: {
      const AgentSpec* a = selected_agent(scene, s);
      if (!a) return;
      const double r = renderer_.agent_radius_px() + px(4);  // around the disk as drawn
      cv::circle(image_, cam.to_pixel(Vec2(a->x, a->y)), static_cast<int>(r), c, th, cv::LINE_AA);
      return;
    }
    case Selection::Kind::Waypoint: {
      if (static_cast<std::size_t>(s.index) >= scene.obstacles.size()) return;
      const auto& m = scene.obstacles[static_cast<std::size_t>(s.index)].motion;
      if (!m || static_cast<std::size_t>(s.waypoint) >= m->waypoints.size()) return;
      cv::circle(image_, cam.to_pixel(m->waypoints[static_cast<std::size_t>(s.waypoint)]),
                 static_cast<int>(std::lround(px(7))), c, th, cv::LINE_AA);
      return;
    }
    case Selection::Kind::Obstacle: {
      if (static_cast<std::size_t>(s.index) >= scene.obstacles.size()) return;
      const Obstacle& o = scene.obstacles[static_cast<std::size_t>(s.index)];
      if (o.kind == Obstacle::Kind::Circle) {
        cv::circle(image_, cam.to_pixel(o.center),
                   static_cast<int>(std::lround(cam.to_pixels(o.radius) + px(3))), c, th,
                   cv::LINE_AA);
        return;
      }
      std::vector<cv::Point> pts;
      for (const auto& q : render_detail::obstacle_corners(o)) pts.push_back(cam.to_pixel(q));
      cv::polylines(image_, std::vector<std::vector<cv::Point>>{pts}, true, c, th, cv::LINE_AA);
      return;
    }
  }
}

void EditorWindow::draw_hud() {
  const Frame& f = sim_->frame();
  const double fs = theme_.font_scale * px(1.0);
  const int th = std::max(1, static_cast<int>(std::lround(px(1))));
  const bool flash = Clock::now() < flash_until_;
  char buf[160];
  std::vector<std::pair<std::string, bool>> lines;  // text, highlighted
  std::snprintf(buf, sizeof buf, "t = %.2f s", f.time);
  lines.emplace_back(buf, false);
  const char* step = (f.finished && f.reached_goal) ? to_string(TableStep::Arrived)
                                                    : to_string(f.planners.front().step);
  lines.emplace_back(step, false);
  std::snprintf(buf, sizeof buf, "contacts %d", f.contacts_total);
  lines.emplace_back(buf, flash);
  std::snprintf(buf, sizeof buf, "formation error %.3f", f.formation_error);
  lines.emplace_back(buf, false);
  lines.emplace_back("planner " + sim_->planner_name(), false);
  std::snprintf(buf, sizeof buf, "%s  x%g  %.0f fps",
                f.finished ? "finished" : (running_ ? "running" : "paused"), model_.speed(), fps_);
  lines.emplace_back(buf, false);

  int base = 0;
  const cv::Size one = cv::getTextSize("Hg", cv::FONT_HERSHEY_SIMPLEX, fs, th, &base);
  int width = 0;
  for (const auto& l : lines)
    width =
        std::max(width, cv::getTextSize(l.first, cv::FONT_HERSHEY_SIMPLEX, fs, th, &base).width);
  const int pad = static_cast<int>(px(8));
  const int lh = one.height + static_cast<int>(px(7));
  panel(image_, cv::Rect(pad, pad, width + 2 * pad, static_cast<int>(lines.size()) * lh + pad),
        theme_.hud_background);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const cv::Point org(2 * pad, pad + static_cast<int>(i + 1) * lh);
    if (lines[i].second) {
      // New contact: the line flashes red.
      const bool on =
          (std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now().time_since_epoch())
               .count() /
           150) %
              2 ==
          0;
      const cv::Size ts = cv::getTextSize(lines[i].first, cv::FONT_HERSHEY_SIMPLEX, fs, th, &base);
      if (on)
        cv::rectangle(image_,
                      cv::Rect(org.x - 3, org.y - ts.height - 3, ts.width + 6, ts.height + 7),
                      theme_.contact.bgr(), cv::FILLED);
      text(image_, lines[i].first, org, fs, (on ? theme_.hud_flash_text : theme_.contact).bgr(),
           th);
    } else {
      text(image_, lines[i].first, org, fs, theme_.hud_text.bgr(), th);
    }
  }
  if (video_) {  // a red dot while recording
    const cv::Point c(image_.cols - static_cast<int>(px(22)), static_cast<int>(px(22)));
    cv::circle(image_, c, static_cast<int>(px(8)), theme_.contact.bgr(), cv::FILLED, cv::LINE_AA);
    text(image_, "REC", c + cv::Point(-static_cast<int>(px(52)), static_cast<int>(px(6))), fs,
         theme_.contact.bgr(), th);
  }
}

void EditorWindow::draw_status() {
  const double fs = theme_.font_scale * px(1.0);
  const int th = std::max(1, static_cast<int>(std::lround(px(1))));
  int base = 0;
  const cv::Size one = cv::getTextSize("Hg", cv::FONT_HERSHEY_SIMPLEX, fs, th, &base);
  const int h = one.height + base + static_cast<int>(px(10));
  const cv::Rect bar(0, image_.rows - h, image_.cols, h);
  panel(image_, bar, theme_.hud_background);
  cv::line(image_, {0, bar.y}, {image_.cols, bar.y}, theme_.grid.bgr(), 1);
  std::string left = std::filesystem::path(model_.path()).filename().string();
  if (model_.dirty()) left += " *";
  left += "  |  ";
  left += model_.status();
  const Vec2 w = model_.to_world(cursor_);
  char right[64];
  std::snprintf(right, sizeof right, "(%.1f, %.1f)   h: help", w.x(), w.y());
  const int y = image_.rows - base - static_cast<int>(px(5));
  text(image_, left, {static_cast<int>(px(10)), y}, fs, theme_.hud_text.bgr(), th);
  const int rw = cv::getTextSize(right, cv::FONT_HERSHEY_SIMPLEX, fs, th, &base).width;
  text(image_, right, {image_.cols - rw - static_cast<int>(px(10)), y}, fs, theme_.hud_text.bgr(),
       th);
}

void EditorWindow::draw_help() {
  const auto& rows = editor_controls();
  const double fs = theme_.font_scale * px(1.0);
  const int th = std::max(1, static_cast<int>(std::lround(px(1))));
  int base = 0;
  const int lh = cv::getTextSize("Hg", cv::FONT_HERSHEY_SIMPLEX, fs, th, &base).height +
                 static_cast<int>(px(8));
  int kw = 0, aw = 0;
  for (const auto& r : rows) {
    kw = std::max(kw, cv::getTextSize(r.keys, cv::FONT_HERSHEY_SIMPLEX, fs, th, &base).width);
    aw = std::max(aw, cv::getTextSize(r.action, cv::FONT_HERSHEY_SIMPLEX, fs, th, &base).width);
  }
  const int pad = static_cast<int>(px(14));
  const int w = kw + aw + 3 * pad;
  const int h = static_cast<int>(rows.size() + 1) * lh + 2 * pad;
  const cv::Rect box((image_.cols - w) / 2, (image_.rows - h) / 2, w, h);
  Color bg = theme_.hud_background;
  bg.a = 235;
  panel(image_, box, bg);
  cv::rectangle(image_, box, theme_.bounds.bgr(), 1, cv::LINE_AA);
  int y = box.y + pad + lh - static_cast<int>(px(6));
  text(image_, "formsim editor controls", {box.x + pad, y}, fs, theme_.leader.bgr(), th + 1);
  for (const auto& r : rows) {
    y += lh;
    text(image_, r.keys, {box.x + pad, y}, fs, theme_.hud_text.bgr(), th + 1);
    text(image_, r.action, {box.x + 2 * pad + kw, y}, fs, theme_.hud_text.bgr(), th);
  }
}

}  // namespace formsim::ui::editor_detail
