// The editor's window (run_editor, editor.cpp): its loop, with the
// simulation and the video recording, in editor.cpp; mouse and keys in
// editor_input.cpp; what it draws over the renderer's frame in
// editor_overlays.cpp. Internal to formsim_ui.
#pragma once

#include "editor_keys.hpp"
#include "editor_x11.hpp"

#include "formsim/sim/simulation.hpp"
#include "formsim/ui/editor.hpp"
#include "formsim/ui/editor_model.hpp"
#include "formsim/ui/renderer.hpp"
#include "formsim/ui/theme.hpp"
#include "formsim/ui/video.hpp"

#include <opencv2/core.hpp>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace formsim::ui::editor_detail {

using Clock = std::chrono::steady_clock;

struct MouseEvent {
  int event, x, y, flags;
};

class EditorWindow {
 public:
  EditorWindow(EditorModel& model, const EditorOptions& options, const Theme& theme);
  int run();

 private:
  // ---- the window and the simulation
  void open_window();
  void show();
  void poll_pointer();
  void rebuild();
  void step_once();

  // ---- mouse and keys
  // Six pixels around what is drawn: agents drawn enlarged (--agent-scale)
  // are hit on their drawn disk.
  double tolerance() const {
    const double radius = model_.scene().formations.front().formation.agent_radius;
    const double grown = renderer_.agent_radius_px() - renderer_.camera().to_pixels(radius);
    return model_.pixels_to_world(6.0 + std::max(0.0, grown));
  }
  void handle_mouse();
  void handle_key(Key key);
  void speed_status();

  // ---- video: the window as shown, at 30 frames per wall second
  void start_recording();
  void record();
  void stop_recording();

  // ---- drawing
  double px(double v) const { return v * std::max(0.5, model_.image_size().height / 720.0); }
  void draw();
  void draw_selection();
  void draw_hud();
  void draw_status();
  void draw_help();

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

}  // namespace formsim::ui::editor_detail
