// The editor's controls, as the help overlay and `formsim edit --help` list
// them, and whether there is a display to open its window on.
#include "formsim/ui/editor.hpp"

#include "editor_x11.hpp"

#include "formsim/planning/planner_registry.hpp"

#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

namespace formsim::ui {

using editor_detail::XLib;

bool display_available() {
  const char* x = std::getenv("DISPLAY");
  if (x && *x) {
    // Ask the X server itself: Qt aborts the process when it cannot connect,
    // so a stale $DISPLAY must be caught here. The probe stays connected: an
    // X server with no other client (Xvfb, xvfb-run) resets when its last
    // client leaves and refuses the window's connection meanwhile.
    static const XLib probe;
    return !probe.loaded() || probe.connected();  // cannot probe: let the backend try
  }
  const char* w = std::getenv("WAYLAND_DISPLAY");
  return w && *w;
}

// ----------------------------------------------------------------- controls

const std::vector<ControlHelp>& editor_controls() {
  static const std::string cycle_planner = "cycle the planner (" + planner_list() + ") and restart";
  static const std::vector<ControlHelp> rows = {
      {"space", "play / pause"},
      {"n", "single step (pauses)"},
      {"r", "reset to the scene's initial state"},
      {"left-drag",
       "move an obstacle, a path's waypoint, an agent's start pose (a leader moves its "
       "formation) or a goal, of any formation"},
      {"right-click, Delete", "remove the obstacle under the cursor"},
      {"c / b", "add a circle / a box at the cursor"},
      {"+ / -", "enlarge / shrink the selected obstacle"},
      {"[ / ]", "rotate the selected box clockwise / counter-clockwise"},
      {"wheel, z / x", "zoom in / out"},
      {"middle-drag, arrows", "pan"},
      {"f", "fit the scene in the window"},
      {", / .", "simulation speed slower / faster (x0.25 .. x8)"},
      {"p", cycle_planner.c_str()},
      {"v", "start / stop recording a video next to the scene"},
      {"s", "save the scene"},
      {"h", "show / hide this help"},
      {"q, Esc", "quit (unsaved edits go to SCENE.autosave.yaml)"},
  };
  return rows;
}

std::string editor_controls_text() {
  std::string out = "Controls:\n";
  for (const auto& c : editor_controls()) {
    std::string keys = c.keys;
    keys.resize(std::max<std::size_t>(keys.size(), 22), ' ');
    out += "  ";
    out += keys;
    out += c.action;
    out += '\n';
  }
  return out;
}

}  // namespace formsim::ui
