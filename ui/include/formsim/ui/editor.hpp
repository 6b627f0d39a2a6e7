// The interactive scene editor (a later issue builds it; see ui/src/editor.cpp).
#pragma once

#include <opencv2/core.hpp>

#include <stdexcept>
#include <string>

namespace formsim::ui {

struct EditorOptions {
  std::string scene_path;
  cv::Size size{1280, 720};
};

class EditorUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// True when $DISPLAY or $WAYLAND_DISPLAY is set and non-empty.
bool display_available();

// Opens the editor window on the scene; returns the process exit code.
// Throws EditorUnavailable while the editor is not built.
int run_editor(const EditorOptions& options);

}  // namespace formsim::ui
