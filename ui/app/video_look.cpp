#include "video_look.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace formsim::app {

void add_agent_scale_option(CLI::App& sub, double& agent_scale) {
  // Checked on the text, so 0, a negative number, "inf" or "nan" all get one line.
  const CLI::Validator above_zero(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        errno = 0;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || errno != 0 || !std::isfinite(v) || v <= 0)
          return "expected a number above 0 (1 draws agents at their true size), got '" + text +
                 "'";
        return "";
      },
      "");
  sub.add_option("--agent-scale", agent_scale,
                 "Draw agents X times their true size (drawing only: the physics, trace and "
                 "metrics are unchanged); default: at least 14 px across at 720 px high "
                 "(21 at 1080), never smaller than true size")
      ->type_name("X")
      ->check(above_zero);
}

void add_video_look_options(CLI::App& sub, VideoLook& look) {
  add_agent_scale_option(sub, look.agent_scale);
  sub.add_flag("--legend,!--no-legend", look.legend,
               "A legend naming the overlays the video shows, in their colours (on by default; "
               "--no-legend or --legend=false turns it off)");
  sub.add_option("--title", look.title, "A title across the top of every video frame")
      ->type_name("TEXT");
}

}  // namespace formsim::app
