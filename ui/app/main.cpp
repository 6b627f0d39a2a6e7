// formsim: run, check and edit formation scenes.
#include "commands.hpp"

#include "formsim/io/suggest.hpp"
#include "formsim/registry.hpp"

#include <filesystem>
#include <iostream>
#include <vector>

#ifndef FORMSIM_VERSION
#define FORMSIM_VERSION "unknown"
#endif

namespace formsim::app {

std::string resolve_scene_path(const std::string& arg) { return registry::resolve_scene_path(arg); }

std::string no_such_scene(const std::string& arg) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path p(arg);
  if (fs::exists(resolve_scene_path(arg), ec) || p.has_parent_path() || p.has_extension())
    return "";
  std::vector<std::string> names;
  for (const std::string& f : registry::shipped_scene_files())
    names.push_back(fs::path(f).stem().string());
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  return "no such scene file, nor a shipped scene of that name" + did_you_mean(arg, names) +
         "; the shipped scenes are " + list;
}

std::optional<LoadedScene> load_scene_arg(const std::string& arg,
                                          const std::vector<std::string>& overrides) {
  if (const std::string why = no_such_scene(arg); !why.empty()) {
    std::cerr << arg << ":0: " << why << '\n';
    return std::nullopt;
  }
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
    if (e.get_exit_code() == 0) return app.exit(e) == 0 ? kExitOk : kExitBadInput;  // --help
    // One line in formsim's style, naming the subcommand's help.
    std::string sub;
    for (const auto& command : commands)
      if (command.app->parsed()) sub = command.app->get_name();
    std::string message = e.what();
    if (sub.empty() && argc > 1 && argv[1][0] != '-') {
      std::vector<std::string> names;
      for (const auto& command : commands) names.push_back(command.app->get_name());
      std::string list;
      for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
      message = std::string("unknown subcommand '") + argv[1] + "'" +
                formsim::did_you_mean(argv[1], names) + "; the subcommands are " + list;
    }
    print_error(message + " (see formsim" + (sub.empty() ? "" : " " + sub) + " --help)");
    return kExitBadInput;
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
