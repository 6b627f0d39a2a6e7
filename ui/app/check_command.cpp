#include "commands.hpp"

#include "formsim/scene/scene_io.hpp"

#include <iostream>
#include <memory>
#include <vector>

namespace formsim::app {

Command add_check_command(CLI::App& app) {
  auto files = std::make_shared<std::vector<std::string>>();
  CLI::App* sub =
      app.add_subcommand("check", "Validate scene files (prints 'ok FILE' per valid file)");
  sub->add_option("SCENE", *files, "Scene files (YAML, version 1)")->required();
  return {sub, [files]() {
            bool all_ok = true;
            for (const auto& arg : *files) {
              try {
                const LoadedScene loaded = load_scene_file(resolve_scene_path(arg));
                std::cout << "ok " << arg << '\n' << std::flush;
                for (const std::string& w : scene_warnings(loaded.scene))
                  std::cerr << arg << ": warning: " << w << '\n';
              } catch (const SceneError& e) {
                std::cerr << e.what() << '\n';
                all_ok = false;
              } catch (const std::exception& e) {
                print_error(arg + ": " + e.what());
                all_ok = false;
              }
            }
            return all_ok ? kExitOk : kExitBadInput;
          }};
}

}  // namespace formsim::app
