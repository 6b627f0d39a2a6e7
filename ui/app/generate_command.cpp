// formsim generate: random scenes a formation can solve (scenes/generator.cpp).
#include "commands.hpp"

#include "formsim/generator.hpp"
#include "formsim/scene/scene_io.hpp"

#include <filesystem>
#include <iostream>
#include <memory>

namespace formsim::app {

namespace {
struct GenerateOptions {
  std::uint64_t seed = 1;
  int count = 1;
  std::string out_dir;
};
}  // namespace

Command add_generate_command(CLI::App& app) {
  auto opt = std::make_shared<GenerateOptions>();
  CLI::App* sub = app.add_subcommand(
      "generate", "Write random scenes that a formation can solve (generated-SEED.yaml)");
  sub->add_option("--seed", opt->seed, "First seed; scene i uses seed + i")->capture_default_str();
  sub->add_option("--count", opt->count, "How many scenes")
      ->check(CLI::Range(1, 100000))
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
            for (int i = 0; i < opt->count; ++i) {
              const std::uint64_t seed = opt->seed + static_cast<std::uint64_t>(i);
              const Scene scene = registry::generated_scene(seed);
              validate_scene(scene, "generated-" + std::to_string(seed));
              std::string path = (fs::path(opt->out_dir) / "generated-").string();
              path.append(std::to_string(seed)).append(".yaml");
              save_scene_file(scene, path);
              std::cout << path << '\n';
            }
            return kExitOk;
          }};
}

}  // namespace formsim::app
