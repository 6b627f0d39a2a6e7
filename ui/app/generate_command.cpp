// formsim generate: random scenes a formation can solve (scenes/generator.cpp).
#include "commands.hpp"

#include "formsim/generator.hpp"
#include "formsim/scene/scene_io.hpp"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace formsim::app {

namespace {
struct GenerateOptions {
  std::uint64_t seed = 1;
  int count = 1;
  std::string family = "open";
  std::string out_dir;
};
}  // namespace

Command add_generate_command(CLI::App& app) {
  auto opt = std::make_shared<GenerateOptions>();
  CLI::App* sub = app.add_subcommand(
      "generate", "Write random scenes that a formation can solve (FAMILY-SEED.yaml)");
  sub->add_option("--seed", opt->seed, "First seed; scene i uses seed + i")->capture_default_str();
  sub->add_option("--count", opt->count, "How many scenes")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  std::string help = "Which kind of scenes:";
  std::vector<std::string> names;
  for (const registry::Family& f : registry::families()) {
    help.append(" ").append(f.name).append(": ").append(f.help).append(";");
    names.emplace_back(f.name);
  }
  help.back() = '.';
  sub->add_option("--family", opt->family, help)
      ->check(CLI::IsMember(names))
      ->capture_default_str();
  sub->add_option("OUTDIR", opt->out_dir, "Folder to write into (created if missing)")->required();
  return {sub, [opt]() {
            namespace fs = std::filesystem;
            std::error_code ec;
            fs::create_directories(opt->out_dir, ec);
            if (!fs::is_directory(opt->out_dir)) {
              print_error("cannot create " + opt->out_dir + ": " + ec.message());
              return kExitFailure;
            }
            const auto& all = registry::families();
            const auto family =
                std::find_if(all.begin(), all.end(),
                             [&](const registry::Family& f) { return f.name == opt->family; });
            for (int i = 0; i < opt->count; ++i) {
              const std::uint64_t seed = opt->seed + static_cast<std::uint64_t>(i);
              const Scene scene = family->make(seed);
              validate_scene(scene, scene.name);
              const std::string path = (fs::path(opt->out_dir) / (scene.name + ".yaml")).string();
              save_scene_file(scene, path);
              std::cout << path << '\n';
            }
            return kExitOk;
          }};
}

}  // namespace formsim::app
