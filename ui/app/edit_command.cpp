#include "commands.hpp"

#include "formsim/ui/editor.hpp"

#include <memory>

namespace formsim::app {

Command add_edit_command(CLI::App& app) {
  auto scene = std::make_shared<std::string>();
  CLI::App* sub =
      app.add_subcommand("edit", "Open a scene in the interactive editor (needs a display)");
  sub->add_option("SCENE", *scene, "Scene file (YAML, version 1), or the name of a shipped scene")
      ->required();
  sub->footer("\n" + ui::editor_controls_text());
  return {sub, [scene]() {
            if (!ui::display_available()) {
              print_error("no display");
              return kExitFailure;
            }
            try {
              ui::EditorOptions options;
              options.scene_path = resolve_scene_path(*scene);
              return ui::run_editor(options);
            } catch (const ui::EditorUnavailable& e) {
              print_error(e.what());
              return kExitFailure;
            }
          }};
}

}  // namespace formsim::app
