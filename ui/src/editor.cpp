// The interactive sandbox window: HighGUI events -> EditorModel actions; the
// Simulation is rebuilt from the model on reset and after every accepted
// edit; the Renderer draws the frames, this file adds the HUD, the status
// line, the selection and the help overlay.
//
// Debian's OpenCV 4.6 HighGUI uses the Qt 5 backend. Its waitKeyEx returns
// ASCII for printable keys (and Esc = 27, Delete = 127) and the X keysym for
// the others (arrows 0xff51..0xff54, Delete 0xffff), the same codes as the
// GTK backend; the GTK backend may add modifier bits above bit 16, and the
// Win32 backend returns virtual-key codes << 16. All of these are accepted.
#include "formsim/ui/editor.hpp"

#include "formsim/planning/planner.hpp"
#include "formsim/scene/scene_io.hpp"
#include "formsim/sim/simulation.hpp"
#include "formsim/ui/editor_model.hpp"
#include "formsim/ui/exit_codes.hpp"
#include "formsim/ui/renderer.hpp"
#include "formsim/ui/theme.hpp"
#include "formsim/ui/video.hpp"

#include "editor_keys.hpp"
#include "editor_x11.hpp"
#include "render_primitives.hpp"

#include <opencv2/highgui.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <dlfcn.h>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

namespace formsim::ui {

using editor_detail::decode_key;
using editor_detail::Key;
using editor_detail::XLib;
using render_detail::text;

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0, Clock::time_point t1) {
  return std::chrono::duration<double>(t1 - t0).count();
}


struct MouseEvent {
  int event, x, y, flags;
};

void on_mouse(int event, int x, int y, int flags, void* user) {
  static_cast<std::vector<MouseEvent>*>(user)->push_back({event, x, y, flags});
}

void panel(cv::Mat& img, cv::Rect box, const Color& c) {
  render_detail::blend_rect(img, box, c.bgr(), c.alpha());
}

std::string video_path_for(const std::string& scene_path) {
  namespace fs = std::filesystem;
  const fs::path p(scene_path);
  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  ::localtime_r(&now, &tm);
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tm);
  std::string name = p.stem().string();
  name += '-';
  name += stamp;
  name += ".mp4";
  return (p.parent_path() / name).string();
}

class EditorWindow {
 public:
  EditorWindow(EditorModel& model, const EditorOptions& options, const Theme& theme)
      : model_(model),
        theme_(theme),
        renderer_(model.scene(), options.size, theme),
        running_(options.play) {
    RenderOptions ro = renderer_.options();
    ro.hud = false;  // this window draws its own HUD
    renderer_.set_options(ro);
    window_ = "formsim - ";
    window_ += model.scene().name.empty() ? model.path() : model.scene().name;
    rebuild();
  }

  int run() {
    open_window();
    cv::setMouseCallback(window_, on_mouse, &mouse_events_);
    cursor_ = cv::Point2d(0.5 * model_.image_size().width, 0.5 * model_.image_size().height);
    model_.set_status(running_ ? "running; h: help" : "paused; space: play, h: help");
    auto last = Clock::now();
    bool shown = false;
    while (!quit_) {
      const auto frame_start = Clock::now();
      const double wall_dt = since(last, frame_start);
      last = frame_start;
      fps_ = fps_ <= 0 ? 1.0 / std::max(wall_dt, 1e-3)
                       : 0.9 * fps_ + 0.1 / std::max(wall_dt, 1e-3);

      if (running_ && !sim_->finished()) {
        const int n = model_.steps_for(wall_dt);
        for (int i = 0; i < n && !sim_->finished(); ++i) step_once();
      } else {
        model_.reset_pacing();
      }

      draw();
      show();
      record();
      shown = true;

      const double spent = since(frame_start, Clock::now());
      const int delay = std::max(1, static_cast<int>(std::ceil((1.0 / 60.0 - spent) * 1000.0)));
      const int code = cv::waitKeyEx(delay);
      poll_pointer();
      handle_mouse();
      handle_key(decode_key(code));
      if (model_.revision() != built_revision_) rebuild();
      if (shown && !quit_ &&
          cv::getWindowProperty(window_, cv::WND_PROP_AUTOSIZE) < 0)  // closed by the user
        quit_ = true;
    }
    stop_recording();
    if (model_.dirty()) {
      try {
        const std::string where = model_.autosave();
        std::cerr << "formsim: unsaved edits saved to " << where << '\n';
      } catch (const std::exception& e) {
        std::cerr << "formsim: could not save unsaved edits: " << e.what() << '\n';
        model_.set_status(std::string("autosave failed: ") + e.what());
      }
      if (cv::getWindowProperty(window_, cv::WND_PROP_AUTOSIZE) >= 0) {
        draw();
        cv::imshow(window_, image_);
        cv::waitKey(400);
      }
    }
    cv::destroyAllWindows();
    cv::waitKey(1);
    return 0;
  }

 private:
  // Qt's plain image view zooms and pans the picture itself on the mouse
  // wheel (and then left-drags pan it), which fights the editor's own camera.
  // Its OpenGL view passes the wheel to the callback untouched, so that is
  // preferred; without OpenGL (or with FORMSIM_EDITOR_GL=0) the plain view
  // is used and z / x zoom instead.
  void open_window() {
    const char* gl = std::getenv("FORMSIM_EDITOR_GL");
    if (!(gl && std::string(gl) == "0") && xlib_.has_extension("GLX")) {
      try {
        cv::namedWindow(window_, cv::WINDOW_AUTOSIZE | cv::WINDOW_GUI_NORMAL | cv::WINDOW_OPENGL);
        if (cv::getWindowProperty(window_, cv::WND_PROP_OPENGL) > 0) {
          gl_ = true;
          return;
        }
        cv::destroyWindow(window_);
      } catch (const cv::Exception&) {
        // no OpenGL in this OpenCV build or on this display
      }
    }
    cv::namedWindow(window_, cv::WINDOW_AUTOSIZE | cv::WINDOW_GUI_NORMAL);
  }

  void show() {
    if (!gl_) {
      cv::imshow(window_, image_);
      return;
    }
    try {
      cv::imshow(window_, image_);
    } catch (const cv::Exception&) {
      // The OpenGL view cannot draw here: fall back to the plain one.
      cv::destroyWindow(window_);
      cv::waitKey(1);
      gl_ = false;
      cv::namedWindow(window_, cv::WINDOW_AUTOSIZE | cv::WINDOW_GUI_NORMAL);
      cv::setMouseCallback(window_, on_mouse, &mouse_events_);
      cv::imshow(window_, image_);
    }
  }

  // The OpenGL view reports mouse moves only while a button is down; read
  // the hover position from the X server instead.
  void poll_pointer() {
    if (!gl_ || !xlib_.connected()) return;
    if (!x_window_ && ++find_tries_ < 200) x_window_ = xlib_.find_window(window_);
    int x = 0, y = 0;
    if (!x_window_ || !xlib_.pointer(x_window_, x, y)) return;
    const cv::Point polled(x, y);
    if (polled == last_polled_) return;
    last_polled_ = polled;
    if (x >= 0 && y >= 0 && x < model_.image_size().width && y < model_.image_size().height)
      cursor_ = cv::Point2d(x, y);
  }

  void rebuild() {
    try {
      sim_ = std::make_unique<Simulation>(model_.scene());
    } catch (const std::exception& e) {
      // The model was validated; this is a planner or engine failure.
      model_.set_status(std::string("cannot build the simulation: ") + e.what());
      throw;
    }
    built_revision_ = model_.revision();
    renderer_.set_scene(model_.scene());
    renderer_.reset();
    renderer_.set_camera(model_.camera());
    renderer_.set_planner_name(sim_->planner_name());
    model_.reset_pacing();
    last_contacts_ = 0;
  }

  void step_once() {
    try {
      sim_->step();
    } catch (const NumericalError& e) {
      running_ = false;
      model_.set_status(std::string("numerical failure: ") + e.what());
      return;
    }
    const Frame& f = sim_->frame();
    renderer_.accumulate(f);
    if (f.contacts_total > last_contacts_) flash_until_ = Clock::now() + std::chrono::milliseconds(900);
    last_contacts_ = f.contacts_total;
    if (f.finished)
      model_.set_status(f.reached_goal         ? "reached the goal"
                        : f.planner.unreachable ? "no route to the goal: unreachable"
                                                : "time limit reached");
  }

  double tolerance() const { return model_.pixels_to_world(6.0); }

  void handle_mouse() {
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

  void handle_key(Key key) {
    const cv::Point2d centre(0.5 * model_.image_size().width, 0.5 * model_.image_size().height);
    const Vec2 at = model_.to_world(cursor_);
    switch (key) {
      case Key::None: case Key::Other: break;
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
      case Key::Circle: model_.add_circle(at); break;
      case Key::Box: model_.add_box(at); break;
      case Key::Bigger: model_.resize_selected(1.1); break;
      case Key::Smaller: model_.resize_selected(1.0 / 1.1); break;
      case Key::RotCw: model_.rotate_selected(-5); break;
      case Key::RotCcw: model_.rotate_selected(5); break;
      case Key::ZoomIn: model_.zoom_at(centre, 1.2); break;
      case Key::ZoomOut: model_.zoom_at(centre, 1.0 / 1.2); break;
      case Key::Left: model_.pan_pixels(40, 0); break;
      case Key::Right: model_.pan_pixels(-40, 0); break;
      case Key::Up: model_.pan_pixels(0, 40); break;
      case Key::Down: model_.pan_pixels(0, -40); break;
      case Key::Fit: model_.fit_view(); break;
      case Key::Planner: model_.cycle_planner(); break;
      case Key::Video:
        if (video_) stop_recording(); else start_recording();
        break;
      case Key::Save:
        try {
          model_.save();
        } catch (const std::exception&) {
          // status() says why
        }
        break;
      case Key::Help: help_ = !help_; break;
      case Key::Quit: quit_ = true; break;
      case Key::Slower: model_.slower(); speed_status(); break;
      case Key::Faster: model_.faster(); speed_status(); break;
    }
  }

  void speed_status() {
    char buf[48];
    std::snprintf(buf, sizeof buf, "speed x%g", model_.speed());
    model_.set_status(buf);
  }

  // ---- video: the window as shown, at 30 frames per wall second
  void start_recording() {
    const std::string target = video_path_for(model_.path());
    try {
      video_ = std::make_unique<VideoSink>(target, model_.image_size(), 30);
      video_start_ = Clock::now();
      model_.set_status("recording " + target);
    } catch (const std::exception& e) {
      video_.reset();
      model_.set_status(std::string("cannot record: ") + e.what());
    }
  }

  void record() {
    if (!video_) return;
    const long due = static_cast<long>(since(video_start_, Clock::now()) * 30.0) + 1;
    try {
      while (video_->frames_written() < due) video_->write(image_);
    } catch (const std::exception& e) {
      video_.reset();
      model_.set_status(std::string("recording failed: ") + e.what());
    }
  }

  void stop_recording() {
    if (!video_) return;
    try {
      video_->finish();
      model_.set_status("video saved to " + video_->target());
      std::cerr << "formsim: video saved to " << video_->target() << '\n';
    } catch (const std::exception& e) {
      model_.set_status(std::string("video failed: ") + e.what());
    }
    video_.reset();
  }

  // ---- drawing
  double px(double v) const { return v * std::max(0.5, model_.image_size().height / 720.0); }

  void draw() {
    renderer_.set_camera(model_.camera());
    renderer_.draw(sim_->frame(), image_);
    draw_selection();
    draw_hud();
    draw_status();
    if (help_) draw_help();
  }

  void draw_selection() {
    const Selection& s = model_.selection();
    const Camera& cam = model_.camera();
    const cv::Scalar c = theme_.chosen_heading.bgr();
    const int th = std::max(2, static_cast<int>(std::lround(px(2))));
    const Scene& scene = model_.scene();
    switch (s.kind) {
      case Selection::Kind::None: return;
      case Selection::Kind::Goal: {
        const double r = cam.to_pixels(std::max(scene.leader.goal_tolerance,
                                                scene.formation.agent_radius)) + px(5);
        cv::circle(image_, cam.to_pixel(scene.leader.goal), static_cast<int>(r), c, th, cv::LINE_AA);
        return;
      }
      case Selection::Kind::Agent: {
        if (static_cast<std::size_t>(s.index) >= scene.agents.size()) return;
        const auto& a = scene.agents[static_cast<std::size_t>(s.index)];
        const double r = std::max(3.0, cam.to_pixels(scene.formation.agent_radius)) + px(4);
        cv::circle(image_, cam.to_pixel(Vec2(a.x, a.y)), static_cast<int>(r), c, th, cv::LINE_AA);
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

  void draw_hud() {
    const Frame& f = sim_->frame();
    const double fs = theme_.font_scale * px(1.0);
    const int th = std::max(1, static_cast<int>(std::lround(px(1))));
    const bool flash = Clock::now() < flash_until_;
    char buf[160];
    std::vector<std::pair<std::string, bool>> lines;  // text, highlighted
    std::snprintf(buf, sizeof buf, "t = %.2f s", f.time);
    lines.emplace_back(buf, false);
    const char* step = (f.finished && f.reached_goal) ? to_string(TableStep::Arrived)
                                                      : to_string(f.planner.step);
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
      width = std::max(width, cv::getTextSize(l.first, cv::FONT_HERSHEY_SIMPLEX, fs, th, &base).width);
    const int pad = static_cast<int>(px(8));
    const int lh = one.height + static_cast<int>(px(7));
    panel(image_, cv::Rect(pad, pad, width + 2 * pad, static_cast<int>(lines.size()) * lh + pad),
          theme_.hud_background);
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const cv::Point org(2 * pad, pad + static_cast<int>(i + 1) * lh);
      if (lines[i].second) {
        // New contact: the line flashes red.
        const bool on = (std::chrono::duration_cast<std::chrono::milliseconds>(
                             Clock::now().time_since_epoch()).count() / 150) % 2 == 0;
        const cv::Size ts = cv::getTextSize(lines[i].first, cv::FONT_HERSHEY_SIMPLEX, fs, th, &base);
        if (on)
          cv::rectangle(image_, cv::Rect(org.x - 3, org.y - ts.height - 3, ts.width + 6, ts.height + 7),
                        theme_.contact.bgr(), cv::FILLED);
        text(image_, lines[i].first, org, fs, (on ? theme_.hud_flash_text : theme_.contact).bgr(), th);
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

  void draw_status() {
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
    text(image_, right, {image_.cols - rw - static_cast<int>(px(10)), y}, fs, theme_.hud_text.bgr(), th);
  }

  void draw_help() {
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

  EditorModel& model_;
  XLib xlib_;
  bool gl_ = false;
  unsigned long x_window_ = 0;
  int find_tries_ = 0;
  cv::Point last_polled_{-1, -1};
  Theme theme_;
  Renderer renderer_;
  std::unique_ptr<Simulation> sim_;
  std::uint64_t built_revision_ = 0;
  std::string window_;
  cv::Mat image_;
  std::vector<MouseEvent> mouse_events_;
  cv::Point2d cursor_{0, 0};
  bool panning_ = false;
  cv::Point2d pan_last_{0, 0};
  bool running_ = false;
  bool help_ = false;
  bool quit_ = false;
  double fps_ = 0;
  int last_contacts_ = 0;
  Clock::time_point flash_until_{};
  std::unique_ptr<VideoSink> video_;
  Clock::time_point video_start_{};
};

}  // namespace

int run_editor(const EditorOptions& options) {
  if (!display_available()) throw EditorUnavailable("no display");
  LoadedScene loaded;
  try {
    loaded = load_scene_file(options.scene_path, options.overrides);
    if (!options.planner.empty()) {
      const std::vector<std::string>& names = planner_names();
      if (std::find(names.begin(), names.end(), options.planner) == names.end()) {
        std::string known;
        for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
        std::cerr << "formsim: --planner: unknown planner '" << options.planner << "' (expected one of "
                  << known << ")\n";
        return kExitBadInput;
      }
      loaded.scene.leader.planner = options.planner;
      validate_scene(loaded.scene, options.scene_path, loaded.lines);
    }
  } catch (const SceneError& e) {
    std::cerr << e.what() << '\n';
    return kExitBadInput;
  }
  // The editor's model holds one formation.
  if (!loaded.scene.formations.empty()) {
    std::cerr << options.scene_path << ": formations: the editor edits single-formation scenes; "
                 "edit a scene with several formations in its file\n";
    return kExitBadInput;
  }
  cv::Size size = options.size;
  size.width += size.width % 2;  // the video sink needs even sizes
  size.height += size.height % 2;
  EditorModel model(loaded.scene, options.scene_path, size);
  Theme theme;
  try {
    theme = load_default_theme();
  } catch (const std::exception& e) {
    std::cerr << "formsim: " << e.what() << " (using the built-in theme)\n";
    theme = builtin_theme();
  }
  EditorWindow window(model, options, theme);
  return window.run();
}

}  // namespace formsim::ui
