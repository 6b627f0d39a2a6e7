// What the two halves of validation share: the single-formation checks
// (scene_validate.cpp) and the line of a key path, which the several-formation
// checks (scene_validate_formations.cpp) build on.
#pragma once

#include "formsim/scene/scene_io.hpp"

#include <string>

namespace formsim::detail {

// Formation `e` with the shared parts of `s` (name, time, bounds, obstacles,
// expect), under the key paths of the single spelling.
void validate_one_formation(const Scene& s, const FormationEntry& e, const std::string& file,
                            const SourceLines& lines);
// The line of `path`, or of its nearest recorded parent; 0 when none is.
int line_for(const SourceLines& lines, std::string path);

}  // namespace formsim::detail
