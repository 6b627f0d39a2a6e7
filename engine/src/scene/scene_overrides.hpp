// The scene loader's overrides (scene_overrides.cpp), for scene_load.cpp.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

namespace formsim::detail {

// Applies one "a.b[2].c=value" to the tree; returns the normalised key path
// it set. Throws SceneError ("--set", line 0) when it cannot.
std::string apply_scene_override(YAML::Node root, const std::string& text);

}  // namespace formsim::detail
