// The options that change how run's and compare's videos look, not what
// they show happening: --agent-scale, --legend, --title.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

namespace formsim::app {

struct VideoLook {
  double agent_scale = 0;  // 0: ui::default_agent_scale
  bool legend = true;
  std::string title;
};

// --agent-scale X alone (the editor's window draws agents too).
void add_agent_scale_option(CLI::App& sub, double& agent_scale);
// --agent-scale, --legend/--no-legend and --title.
void add_video_look_options(CLI::App& sub, VideoLook& look);

}  // namespace formsim::app
