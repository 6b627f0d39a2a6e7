// The palette and line widths of the renderer, the figures, the split screen
// and the editor, read from assets/theme.yaml.
#pragma once

#include "formsim/scene/scene.hpp"

#include <opencv2/core.hpp>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace formsim::ui {

// An sRGB colour with opacity; theme files write it as "#RRGGBB" or "#RRGGBBAA".
struct Color {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
  cv::Scalar bgr() const { return cv::Scalar(b, g, r); }
  double alpha() const { return a / 255.0; }
};

Color parse_color(const std::string& text);  // throws ThemeError
std::string to_string(const Color& c);       // "#RRGGBB" or "#RRGGBBAA"

struct Theme {
  // Scene
  Color background{247, 246, 242};
  Color grid{230, 228, 222};
  Color bounds{90, 94, 102};
  Color obstacle{62, 66, 76};
  Color obstacle_edge{38, 40, 46};
  Color moving_obstacle{74, 92, 130};     // obstacles with a motion
  Color motion_path{120, 124, 134, 200};  // their waypoint paths
  Color moving_sweep{232, 140, 30, 60};   // the leader's prediction of what moves
  // Agents
  Color leader{214, 96, 38};
  std::vector<Color> followers{{38, 110, 190}, {46, 150, 110}, {140, 90, 180}, {200, 150, 40}};
  // Formations after the first take these palettes in turn: a
  // leader's colour, then its followers'.
  std::vector<std::vector<Color>> other_formations{{{140, 40, 120}, {30, 140, 150}, {120, 140, 30}},
                                                   {{90, 60, 170}, {170, 60, 90}, {60, 160, 90}}};
  Color agent_outline{30, 30, 34};
  Color heading{255, 255, 255};
  Color formation_edge{120, 124, 134, 200};
  double trail_opacity = 0.55;  // trails use the agent colour at this opacity
  Color goal{200, 40, 90};
  // Planner overlays
  Color free_region{70, 170, 120, 70};
  Color swept_region{70, 150, 110, 255};
  Color chosen_heading{30, 140, 80};
  Color goal_heading{200, 40, 90};
  Color route{200, 40, 90, 150};  // the route layer's route to the goal
  Color sensed_point{232, 140, 30};
  Color contact{220, 30, 30};
  // HUD
  Color hud_text{35, 36, 40};
  Color hud_background{255, 255, 255, 200};
  Color hud_flash_text{255, 255, 255};  // on the flashing new-contact line
  // The split screen's panel labels (compare)
  Color split_label_background{35, 36, 40};  // at split_label_opacity
  Color split_label_text{255, 255, 255};     // the planner's name
  Color split_contacts{255, 80, 80};         // the contact count, once there are any
  Color split_no_contacts{150, 220, 150};
  Color split_state{220, 220, 220};  // "reached goal at ..."
  double split_label_opacity = 0.82;
  // Figures (run, compare and sweep plots)
  Color figure_background{255, 255, 255};
  Color figure_ink{35, 36, 40};  // text, frames, ticks, outlines
  Color figure_grid{222, 226, 228};
  Color figure_muted{100, 104, 110};  // reference lines, "n/a", the final formation
  Color figure_marker{220, 30, 30};   // contacts, the epsilon line, marked values
  Color figure_legend_edge{182, 186, 190};
  // Chart series and bars in turn: Okabe-Ito, told apart with colour blindness.
  std::vector<Color> figure_series{{0, 114, 178}, {230, 159, 0},  {0, 158, 115},  {204, 121, 167},
                                   {213, 94, 0},  {86, 180, 233}, {240, 228, 66}, {60, 60, 60}};

  // Line widths in pixels at a 720-pixel-high image; scaled with the height.
  double bounds_width = 2;
  double obstacle_edge_width = 1;
  double trail_width = 2;
  double formation_edge_width = 1.5;
  double agent_outline_width = 1;
  double heading_width = 2;
  double overlay_width = 1.5;
  double arrow_width = 2;
  double contact_width = 2;
  double contact_size = 10;  // marker size, px
  double sensed_point_radius = 1.5;
  double grid_spacing = 20;  // scene units; 0 turns the grid off
  double font_scale = 0.5;   // OpenCV Hershey scale at 720 px
  int margin_px = 16;        // camera margin around the scene

  const Color& series_color(std::size_t i) const;
  const Color& agent_color(std::size_t agent_index, bool is_leader) const;
  // Agent `agent` of the scene's combined agent list (formations.hpp), in
  // the colours of its formation.
  const Color& agent_color(const Scene& scene, std::size_t agent) const;
};

class ThemeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The built-in palette (what Theme{} holds).
Theme builtin_theme();
// Reads a theme file; keys not present keep their built-in value. Throws
// ThemeError ("FILE: key: what is wrong") on a malformed file or unknown key.
Theme load_theme_file(const std::string& path);
// The assets folder: $FORMSIM_ASSETS if set, else the build's FORMSIM_ASSETS_DIR.
std::string assets_dir();
// assets_dir()/theme.yaml if it exists, else the built-in theme. Throws
// ThemeError if the file exists but is malformed.
Theme load_default_theme();

}  // namespace formsim::ui
