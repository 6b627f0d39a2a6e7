// The interactive sandbox window's loop: HighGUI events -> EditorModel
// actions (editor_input.cpp); the Simulation is rebuilt from the model on
// reset and after every accepted edit; the Renderer draws the frames and
// editor_overlays.cpp the HUD, the status line, the selection and the help
// over them; the window as shown can be recorded to a video.
//
// Debian's OpenCV 4.6 HighGUI uses the Qt 5 backend. Its waitKeyEx returns
// ASCII for printable keys (and Esc = 27, Delete = 127) and the X keysym for
// the others (arrows 0xff51..0xff54, Delete 0xffff), the same codes as the
// GTK backend; the GTK backend may add modifier bits above bit 16, and the
// Win32 backend returns virtual-key codes << 16. All of these are accepted.
#include "formsim/ui/editor.hpp"

#include "editor_window.hpp"

#include "formsim/planning/planner_registry.hpp"
#include "formsim/scene/scene_io.hpp"
#include "formsim/sim/simulation.hpp"
#include "formsim/ui/exit_codes.hpp"

#include <opencv2/highgui.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>

namespace formsim::ui {

using editor_detail::EditorWindow;

namespace editor_detail {

namespace {

double since(Clock::time_point t0, Clock::time_point t1) {
  return std::chrono::duration<double>(t1 - t0).count();
}

void on_mouse(int event, int x, int y, int flags, void* user) {
  static_cast<std::vector<MouseEvent>*>(user)->push_back({event, x, y, flags});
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

}  // namespace

EditorWindow::EditorWindow(EditorModel& model, const EditorOptions& options, const Theme& theme)
    : model_(model),
      theme_(theme),
      renderer_(model.scene(), options.size, theme),
      running_(options.play) {
  RenderOptions ro = renderer_.options();
  ro.hud = false;  // this window draws its own HUD
  ro.agent_scale = options.agent_scale;
  renderer_.set_options(ro);
  window_ = "formsim - ";
  window_ += model.scene().name.empty() ? model.path() : model.scene().name;
  rebuild();
}

int EditorWindow::run() {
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
    fps_ = fps_ <= 0 ? 1.0 / std::max(wall_dt, 1e-3) : 0.9 * fps_ + 0.1 / std::max(wall_dt, 1e-3);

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

// Qt's plain image view zooms and pans the picture itself on the mouse
// wheel (and then left-drags pan it), which fights the editor's own camera.
// Its OpenGL view passes the wheel to the callback untouched, so that is
// preferred; without OpenGL (or with FORMSIM_EDITOR_GL=0) the plain view
// is used and z / x zoom instead.
void EditorWindow::open_window() {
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

void EditorWindow::show() {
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
void EditorWindow::poll_pointer() {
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

void EditorWindow::rebuild() {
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

void EditorWindow::step_once() {
  try {
    sim_->step();
  } catch (const NumericalError& e) {
    running_ = false;
    model_.set_status(std::string("numerical failure: ") + e.what());
    return;
  }
  const Frame& f = sim_->frame();
  renderer_.accumulate(f);
  if (f.contacts_total > last_contacts_)
    flash_until_ = Clock::now() + std::chrono::milliseconds(900);
  last_contacts_ = f.contacts_total;
  if (f.finished)
    model_.set_status(f.reached_goal                   ? "reached the goal"
                      : f.planners.front().unreachable ? "no route to the goal: unreachable"
                                                       : "time limit reached");
}

void EditorWindow::start_recording() {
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

void EditorWindow::record() {
  if (!video_) return;
  const long due = static_cast<long>(since(video_start_, Clock::now()) * 30.0) + 1;
  try {
    while (video_->frames_written() < due) video_->write(image_);
  } catch (const std::exception& e) {
    video_.reset();
    model_.set_status(std::string("recording failed: ") + e.what());
  }
}

void EditorWindow::stop_recording() {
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

}  // namespace editor_detail

int run_editor(const EditorOptions& options) {
  if (!display_available()) throw EditorUnavailable("no display");
  LoadedScene loaded;
  try {
    loaded = load_scene_file(options.scene_path, options.overrides);
    if (!options.planner.empty()) {
      if (!find_planner(options.planner)) {
        std::cerr << "formsim: --planner: " << unknown_planner_message(options.planner) << '\n';
        return kExitBadInput;
      }
      // Another planner runs with its own defaults, as SimOptions::planner does.
      for (FormationEntry& e : loaded.scene.formations)
        if (e.leader.planner != options.planner) {
          e.leader.planner = options.planner;
          e.leader.planner_options.clear();
        }
      validate_scene(loaded.scene, options.scene_path, loaded.lines);
    }
  } catch (const SceneError& e) {
    std::cerr << e.what() << '\n';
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
