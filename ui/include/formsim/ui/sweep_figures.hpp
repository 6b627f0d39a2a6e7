// A sweep's figures: the summary of its results table and the choice of
// epsilon. The sweep itself is formsim_sweep's (formsim/sweep.hpp).
#pragma once

#include "formsim/sweep.hpp"
#include "formsim/ui/theme.hpp"

#include <string>

namespace formsim::ui {

// The summary figure: metrics against the first swept parameter, one curve
// per value of the other parameters, mean over seeds. Written atomically.
void write_summary_png(const std::string& path, const sweep::CsvTable& table, const Theme& theme);

void write_epsilon_png(const std::string& path, const sweep::EpsilonChoice& choice,
                       const std::string& scene_name, const Theme& theme);

}  // namespace formsim::ui
