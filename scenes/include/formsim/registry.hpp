// The one scene registry (after Box2D v3's shared scene builders): the CLI,
// the tests and the benchmarks all get their scenes here.
#pragma once

#include "formsim/scene/scene.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace formsim::registry {

// The folder of shipped scene files.
std::string scenes_dir();
// Paths of every shipped scene file (scenes/*.yaml), sorted.
std::vector<std::string> shipped_scene_files();
// Loads a shipped scene by its stem ("paper", "open-field"). Throws SceneError.
Scene shipped(const std::string& stem);
// A scene argument (the CLI's, the Python module's): an existing path, or the
// stem of a shipped scene ("paper" -> scenes/paper.yaml). Anything else is
// returned unchanged, for the loader to report.
std::string resolve_scene_path(const std::string& arg);

// The paper's triangle (docs/design.md §2) heading +x from (22.3, 110), no obstacles.
Scene paper_triangle_base();

}  // namespace formsim::registry
