// formsim: run, check and edit formation scenes.
#include "commands.hpp"

#include "formsim/registry.hpp"

#include <filesystem>
#include <iostream>
#include <vector>

#ifndef FORMSIM_VERSION
#define FORMSIM_VERSION "unknown"
#endif

namespace formsim::app {

std::string resolve_scene_path(const std::string& arg) { return registry::resolve_scene_path(arg); }

std::optional<LoadedScene> load_scene_arg(const std::string& arg,
                                          const std::vector<std::string>& overrides) {
  try {
    return load_scene_file(resolve_scene_path(arg), overrides);
  } catch (const SceneError& e) {
    std::cerr << e.what() << '\n';
    return std::nullopt;
  }
}

void print_error(const std::string& message) { std::cerr << "formsim: " << message << '\n'; }

}  // namespace formsim::app

int main(int argc, char** argv) {
  using namespace formsim::app;
  CLI::App app{"formsim: a 2D physics sandbox for multi-robot formations", "formsim"};
  app.set_version_flag("--version", std::string("formsim ") + FORMSIM_VERSION);
  app.require_subcommand(1);

  const std::vector<Command> commands = {add_run_command(app),     add_check_command(app),
                                         add_edit_command(app),    add_generate_command(app),
                                         add_compare_command(app), add_sweep_command(app),
                                         add_test_command(app)};

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitBadInput;
  }
  try {
    for (const auto& command : commands)
      if (command.app->parsed()) return command.run();
  } catch (const std::exception& e) {
    print_error(e.what());
    return kExitFailure;
  }
  return kExitFailure;
}
