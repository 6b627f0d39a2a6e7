// Numbers in the text the engine writes: scene files and error messages.
#pragma once

#include <string>

namespace formsim {

// The shortest text that parses back to exactly `v` (std::to_chars).
std::string number_text(double v);

}  // namespace formsim
