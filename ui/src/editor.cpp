// Seam for the interactive editor (HighGUI window, mouse editing, live
// simulation). Until it lands, run_editor reports that it is not built.
#include "formsim/ui/editor.hpp"

#include <cstdlib>

namespace formsim::ui {

bool display_available() {
  for (const char* name : {"DISPLAY", "WAYLAND_DISPLAY"})
    if (const char* v = std::getenv(name); v && *v) return true;
  return false;
}

int run_editor(const EditorOptions&) { throw EditorUnavailable("edit is not built yet"); }

}  // namespace formsim::ui
