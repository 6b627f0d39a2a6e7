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
  sub->add_option("--family", opt->family,
                  "open: posts scattered wider apart than the formation (generated-SEED.yaml); "
                  "traps: gates, pockets and walls with doors across the way that the leader "
                  "fits and the formation does not (traps-SEED.yaml)")
      ->check(CLI::IsMember({"open", "traps"}))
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
              const bool traps = opt->family == "traps";
              const Scene scene = traps ? registry::traps_scene(seed) : registry::generated_scene(seed);
              validate_scene(scene, scene.name);
              std::string path = (fs::path(opt->out_dir) / (traps ? "traps-" : "generated-")).string();
              path.append(std::to_string(seed)).append(".yaml");
              save_scene_file(scene, path);
              std::cout << path << '\n';
            }
            return kExitOk;
          }};
}

}  // namespace formsim::app
