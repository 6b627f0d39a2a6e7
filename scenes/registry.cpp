#include "formsim/registry.hpp"

#include "formsim/scene/scene_io.hpp"

#include <algorithm>
#include <filesystem>

namespace formsim::registry {

namespace fs = std::filesystem;

std::string scenes_dir() {
  if (const char* env = std::getenv("FORMSIM_SCENES")) return env;
  return FORMSIM_SCENES_DIR;
}

std::vector<std::string> shipped_scene_files() {
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(scenes_dir()))
    if (entry.is_regular_file() && entry.path().extension() == ".yaml")
      files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

Scene shipped(const std::string& stem) {
  return load_scene_file((fs::path(scenes_dir()) / (stem + ".yaml")).string()).scene;
}

std::string resolve_scene_path(const std::string& arg) {
  std::error_code ec;
  if (fs::exists(arg, ec)) return arg;
  const fs::path p(arg);
  if (!p.has_parent_path() && !p.has_extension()) {
    const fs::path stem = fs::path(scenes_dir()) / (arg + ".yaml");
    if (fs::exists(stem, ec)) return stem.string();
  }
  return arg;
}

Scene paper_triangle_base() {
  Scene s;
  s.name = "paper-triangle";
  s.time = {0.01, 120, 1};
  AgentSpec a1{"A1", Role::Leader, {}, 22.3, 110, 0, std::nullopt};
  AgentSpec a2{"A2", Role::Sbc, {"A1"}, 5, 120, 0, std::nullopt};
  AgentSpec a3{"A3", Role::Ssc, {"A1", "A2"}, 5, 100, 0, std::nullopt};
  s.formations[0].agents = {a1, a2, a3};
  s.formations[0].leader.goal = Vec2(280, 110);
  return s;
}

}  // namespace formsim::registry
