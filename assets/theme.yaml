# formsim theme: the renderer, the figures, the split screen and the editor.
# Colours are sRGB "#RRGGBB" or "#RRGGBBAA" (alpha: 00 transparent .. FF
# opaque). Widths are pixels at a 720-pixel-high image
# and scale with the image height. Keys left out keep their built-in value.
version: 1
colors:
  background:     "#F7F6F2"   # warm paper white
  grid:           "#E6E4DE"
  bounds:         "#5A5E66"   # the walls
  obstacle:       "#3E424C"   # dark slate
  obstacle_edge:  "#26282E"
  moving_obstacle: "#4A5C82"  # slate blue: obstacles that move
  motion_path:    "#787C86C8"  # their waypoint paths
  moving_sweep:   "#E88C1E3C"  # the leader's prediction of what moves
  leader:         "#D66026"   # orange
  followers:      ["#266EBE", "#2E966E", "#8C5AB4", "#C89628"]  # blue, green, purple, ochre
  other_formations:           # several formations: one palette each after the first
    - ["#8C2878", "#1E8C96", "#788C1E"]   # magenta leader; teal, olive followers
    - ["#5A3CAA", "#AA3C5A", "#3CA05A"]   # indigo leader; rose, green followers
  agent_outline:  "#1E1E22"
  heading:        "#FFFFFF"
  formation_edge: "#787C86C8"
  goal:           "#C8285A"
  free_region:    "#46AA7846"  # translucent green
  swept_region:   "#46966E"
  chosen_heading: "#1E8C50"
  goal_heading:   "#C8285A"
  sensed_point:   "#E88C1E"
  contact:        "#DC1E1E"
  hud_text:       "#232428"
  hud_background: "#FFFFFFC8"
  hud_flash_text: "#FFFFFF"   # on the flashing new-contact line
  # compare's split screen: the label bar under each panel
  split_label_background: "#232428"   # at widths.split_label_opacity
  split_label_text:   "#FFFFFF"
  split_contacts:     "#FF5050"       # the contact count, once there are any
  split_no_contacts:  "#96DC96"
  split_state:        "#DCDCDC"
  # the figures (--plot, sweep summaries)
  figure_background:  "#FFFFFF"
  figure_ink:         "#232428"   # text, frames, ticks, outlines
  figure_grid:        "#DEE2E4"
  figure_muted:       "#64686E"   # reference lines, the final formation
  figure_marker:      "#DC1E1E"   # contacts, the epsilon line, marked values
  figure_legend_edge: "#B6BABE"
  figure_series:      ["#0072B2", "#E69F00", "#009E73", "#CC79A7", "#D55E00", "#56B4E9", "#F0E442", "#3C3C3C"]  # Okabe-Ito
widths:
  bounds: 2
  obstacle_edge: 1
  trail: 2
  trail_opacity: 0.55
  split_label_opacity: 0.82
  formation_edge: 1.5
  agent_outline: 1
  heading: 2
  overlay: 1.5
  arrow: 2
  contact: 2
  contact_size: 10
  sensed_point_radius: 1.5
  grid_spacing: 20        # scene units; 0 turns the grid off
  font_scale: 0.5
  margin_px: 16
