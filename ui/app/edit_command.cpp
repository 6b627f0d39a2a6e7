#include "commands.hpp"
#include "video_look.hpp"

#include "formsim/ui/editor.hpp"

#include <memory>

namespace formsim::app {

Command add_edit_command(CLI::App& app) {
  auto scene = std::make_shared<std::string>();
  auto agent_scale = std::make_shared<double>(0);
  CLI::App* sub =
      app.add_subcommand("edit", "Open a scene in the interactive editor (needs a display)");
  sub->add_option("SCENE", *scene, "Scene file (YAML, version 1), or the name of a shipped scene")
      ->required();
  add_agent_scale_option(*sub, *agent_scale);
  sub->footer("\n" + ui::editor_controls_text());
  return {sub, [scene, agent_scale]() {
            if (!ui::display_available()) {
              print_error("no display");
              return kExitFailure;
            }
            try {
              ui::EditorOptions options;
              options.scene_path = resolve_scene_path(*scene);
              options.agent_scale = *agent_scale;
              return ui::run_editor(options);
            } catch (const ui::EditorUnavailable& e) {
              print_error(e.what());
              return kExitFailure;
            }
          }};
}

}  // namespace formsim::app
