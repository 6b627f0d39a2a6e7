// The editor window's mouse and keys: each event becomes an EditorModel
// action, or a change of the window's own state (running, help, video).
#include "editor_window.hpp"

#include <opencv2/highgui.hpp>

#include <cstdio>
#include <exception>
#include <vector>

namespace formsim::ui::editor_detail {

void EditorWindow::handle_mouse() {
  std::vector<MouseEvent> events;
  events.swap(mouse_events_);
  for (const auto& e : events) {
    const cv::Point2d p(e.x, e.y);
    const Vec2 w = model_.to_world(p);
    switch (e.event) {
      case cv::EVENT_MOUSEMOVE:
        cursor_ = p;
        if (model_.dragging()) model_.drag_to(w);
        if (panning_) {
          model_.pan_pixels(p.x - pan_last_.x, p.y - pan_last_.y);
          pan_last_ = p;
        }
        break;
      case cv::EVENT_LBUTTONDOWN:
        cursor_ = p;
        if (!model_.begin_drag(w, tolerance())) model_.select({});
        break;
      case cv::EVENT_LBUTTONUP:
        cursor_ = p;
        if (model_.dragging()) model_.drag_to(w);
        model_.end_drag();
        break;
      case cv::EVENT_RBUTTONDOWN:
        cursor_ = p;
        model_.delete_at(w, tolerance());
        break;
      case cv::EVENT_MBUTTONDOWN:
        panning_ = true;
        pan_last_ = p;
        break;
      case cv::EVENT_MBUTTONUP:
        panning_ = false;
        break;
      case cv::EVENT_MOUSEWHEEL: {
        const int delta = cv::getMouseWheelDelta(e.flags);
        if (delta != 0) model_.zoom_at(p, delta > 0 ? 1.2 : 1.0 / 1.2);
        break;
      }
      default:
        break;
    }
  }
}

void EditorWindow::handle_key(Key key) {
  const cv::Point2d centre(0.5 * model_.image_size().width, 0.5 * model_.image_size().height);
  const Vec2 at = model_.to_world(cursor_);
  switch (key) {
    case Key::None:
    case Key::Other:
      break;
    case Key::Space:
      running_ = !running_;
      model_.set_status(running_ ? "running" : "paused");
      break;
    case Key::Step:
      running_ = false;
      if (!sim_->finished()) step_once();
      model_.set_status("single step");
      break;
    case Key::Reset:
      rebuild();
      model_.set_status("reset");
      break;
    case Key::Delete:
      model_.delete_at(at, tolerance());
      break;
    case Key::Circle:
      model_.add_circle(at);
      break;
    case Key::Box:
      model_.add_box(at);
      break;
    case Key::Bigger:
      model_.resize_selected(1.1);
      break;
    case Key::Smaller:
      model_.resize_selected(1.0 / 1.1);
      break;
    case Key::RotCw:
      model_.rotate_selected(-5);
      break;
    case Key::RotCcw:
      model_.rotate_selected(5);
      break;
    case Key::ZoomIn:
      model_.zoom_at(centre, 1.2);
      break;
    case Key::ZoomOut:
      model_.zoom_at(centre, 1.0 / 1.2);
      break;
    case Key::Left:
      model_.pan_pixels(40, 0);
      break;
    case Key::Right:
      model_.pan_pixels(-40, 0);
      break;
    case Key::Up:
      model_.pan_pixels(0, 40);
      break;
    case Key::Down:
      model_.pan_pixels(0, -40);
      break;
    case Key::Fit:
      model_.fit_view();
      break;
    case Key::Planner:
      model_.cycle_planner();
      break;
    case Key::Video:
      if (video_)
        stop_recording();
      else
        start_recording();
      break;
    case Key::Save:
      try {
        model_.save();
      } catch (const std::exception&) {
        // status() says why
      }
      break;
    case Key::Help:
      help_ = !help_;
      break;
    case Key::Quit:
      quit_ = true;
      break;
    case Key::Slower:
      model_.slower();
      speed_status();
      break;
    case Key::Faster:
      model_.faster();
      speed_status();
      break;
  }
}

void EditorWindow::speed_status() {
  char buf[48];
  std::snprintf(buf, sizeof buf, "speed x%g", model_.speed());
  model_.set_status(buf);
}

}  // namespace formsim::ui::editor_detail
