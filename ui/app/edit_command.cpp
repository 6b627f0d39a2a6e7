#include "commands.hpp"

#include "formsim/ui/editor.hpp"

#include <memory>

namespace formsim::app {

Command add_edit_command(CLI::App& app) {
  auto scene = std::make_shared<std::string>();
  CLI::App* sub = app.add_subcommand("edit", "Open a scene in the interactive editor (needs a display)");
  sub->add_option("SCENE", *scene, "Scene file (YAML, version 1)")->required();
  return {sub, [scene]() {
    if (!ui::display_available()) {
      print_error("no display");
      return kExitFailure;
    }
    try {
      return ui::run_editor({resolve_scene_path(*scene), {1280, 720}});
    } catch (const ui::EditorUnavailable& e) {
      print_error(e.what());
      return kExitFailure;
    }
  }};
}

}  // namespace formsim::app
