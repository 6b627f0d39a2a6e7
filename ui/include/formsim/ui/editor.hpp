// The interactive sandbox window (`formsim edit`, `formsim run --window`):
// an OpenCV HighGUI window that maps mouse and keys to EditorModel actions,
// rebuilds the Simulation from the model after each edit and draws with the
// Renderer. It works the way the Box2D testbed does.
#pragma once

#include <opencv2/core.hpp>

#include <stdexcept>
#include <string>
#include <vector>

namespace formsim::ui {

struct EditorOptions {
  std::string scene_path;
  cv::Size size{1280, 720};
  bool play = false;                   // start running (run --window) instead of paused
  std::string planner;                 // non-empty: overrides leader.planner at start
  std::vector<std::string> overrides;  // --set key=value, applied when loading
  double agent_scale = 0;              // RenderOptions::agent_scale
};

class EditorUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// True when an X display can be opened ($DISPLAY is set and the server
// answers), or $WAYLAND_DISPLAY is set.
bool display_available();

// One row of the controls table: keys, what they do.
struct ControlHelp {
  const char* keys;
  const char* action;
};
const std::vector<ControlHelp>& editor_controls();
// The controls as plain text (for `formsim edit --help`).
std::string editor_controls_text();

// Opens the window on the scene and runs until q/Esc or the window closes.
// Returns the process exit code: 0, 2 for a bad scene (message on stderr),
// 1 for other failures. Throws EditorUnavailable without a display.
int run_editor(const EditorOptions& options);

}  // namespace formsim::ui
