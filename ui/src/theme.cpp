#include "formsim/ui/theme.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>

#ifndef FORMSIM_ASSETS_DIR
#define FORMSIM_ASSETS_DIR "assets"
#endif

namespace formsim::ui {

namespace {

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

Color parse_color(const std::string& text) {
  if ((text.size() != 7 && text.size() != 9) || text[0] != '#')
    throw ThemeError("expected a colour \"#RRGGBB\" or \"#RRGGBBAA\", got \"" + text + "\"");
  std::uint8_t v[4] = {0, 0, 0, 255};
  for (std::size_t i = 0; i + 1 < text.size(); i += 2) {
    const int hi = hex_digit(text[i + 1]);
    const int lo = hex_digit(text[i + 2]);
    if (hi < 0 || lo < 0)
      throw ThemeError("expected a colour \"#RRGGBB\" or \"#RRGGBBAA\", got \"" + text + "\"");
    v[i / 2] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  return Color{v[0], v[1], v[2], v[3]};
}

std::string to_string(const Color& c) {
  char buf[10];
  if (c.a == 255)
    std::snprintf(buf, sizeof buf, "#%02X%02X%02X", c.r, c.g, c.b);
  else
    std::snprintf(buf, sizeof buf, "#%02X%02X%02X%02X", c.r, c.g, c.b, c.a);
  return buf;
}

const Color& Theme::series_color(std::size_t i) const {
  static const Color black;
  return figure_series.empty() ? black : figure_series[i % figure_series.size()];
}

const Color& Theme::agent_color(std::size_t agent_index, bool is_leader) const {
  if (is_leader || followers.empty()) return leader;
  // Agent 0 is normally the leader; followers take the palette in order.
  const std::size_t k = agent_index == 0 ? 0 : agent_index - 1;
  return followers[k % followers.size()];
}

const Color& Theme::agent_color(const Scene& scene, std::size_t agent) const {
  // `agent` indexes every formation's agents in one list (formations.hpp).
  std::size_t k = 0, first = 0;
  for (; k + 1 < scene.formations.size() && agent >= first + scene.formations[k].agents.size(); ++k)
    first += scene.formations[k].agents.size();
  const bool is_leader = k < scene.formations.size() &&
                         agent - first < scene.formations[k].agents.size() &&
                         scene.formations[k].agents[agent - first].role == Role::Leader;
  if (k == 0 || other_formations.empty()) return agent_color(agent - first, is_leader);
  const std::vector<Color>& palette = other_formations[(k - 1) % other_formations.size()];
  if (is_leader || palette.size() < 2) return palette.front();
  return palette[1 + (agent - first - 1) % (palette.size() - 1)];
}

Theme builtin_theme() { return Theme{}; }

Theme load_theme_file(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ThemeError(path + ": cannot read the theme file");
  } catch (const YAML::Exception& e) {
    throw ThemeError(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  Theme t;
  if (root.IsNull()) return t;
  if (!root.IsMap()) throw ThemeError(path + ": the theme must be a mapping");

  using Setter = std::function<void(const YAML::Node&)>;
  std::map<std::string, Setter> colors;
  std::map<std::string, Setter> widths;
  auto color = [&](const char* key, Color& slot) {
    colors[key] = [&slot](const YAML::Node& n) { slot = parse_color(n.as<std::string>()); };
  };
  auto number = [&](const char* key, double& slot) {
    widths[key] = [&slot](const YAML::Node& n) {
      const double v = n.as<double>();
      if (!(v >= 0)) throw ThemeError("must be a number >= 0");
      slot = v;
    };
  };
  color("background", t.background);
  color("grid", t.grid);
  color("bounds", t.bounds);
  color("obstacle", t.obstacle);
  color("obstacle_edge", t.obstacle_edge);
  color("moving_obstacle", t.moving_obstacle);
  color("motion_path", t.motion_path);
  color("moving_sweep", t.moving_sweep);
  color("leader", t.leader);
  color("agent_outline", t.agent_outline);
  color("heading", t.heading);
  color("formation_edge", t.formation_edge);
  color("goal", t.goal);
  color("free_region", t.free_region);
  color("swept_region", t.swept_region);
  color("chosen_heading", t.chosen_heading);
  color("goal_heading", t.goal_heading);
  color("route", t.route);
  color("sensed_point", t.sensed_point);
  color("contact", t.contact);
  color("hud_text", t.hud_text);
  color("hud_background", t.hud_background);
  color("hud_flash_text", t.hud_flash_text);
  color("split_label_background", t.split_label_background);
  color("split_label_text", t.split_label_text);
  color("split_contacts", t.split_contacts);
  color("split_no_contacts", t.split_no_contacts);
  color("split_state", t.split_state);
  color("figure_background", t.figure_background);
  color("figure_ink", t.figure_ink);
  color("figure_grid", t.figure_grid);
  color("figure_muted", t.figure_muted);
  color("figure_marker", t.figure_marker);
  color("figure_legend_edge", t.figure_legend_edge);
  colors["other_formations"] = [&t](const YAML::Node& n) {
    if (!n.IsSequence() || n.size() == 0)
      throw ThemeError("expected a non-empty list of palettes [leader, follower, ...]");
    t.other_formations.clear();
    for (const auto& palette : n) {
      if (!palette.IsSequence() || palette.size() == 0)
        throw ThemeError("each palette is a non-empty list of colours [leader, follower, ...]");
      t.other_formations.emplace_back();
      for (const auto& c : palette)
        t.other_formations.back().push_back(parse_color(c.as<std::string>()));
    }
  };
  auto color_list = [&](const char* key, std::vector<Color>& slot) {
    colors[key] = [&slot](const YAML::Node& n) {
      if (!n.IsSequence() || n.size() == 0)
        throw ThemeError("expected a non-empty list of colours");
      slot.clear();
      for (const auto& c : n) slot.push_back(parse_color(c.as<std::string>()));
    };
  };
  color_list("followers", t.followers);
  color_list("figure_series", t.figure_series);
  number("trail_opacity", t.trail_opacity);
  number("split_label_opacity", t.split_label_opacity);
  number("bounds", t.bounds_width);
  number("obstacle_edge", t.obstacle_edge_width);
  number("trail", t.trail_width);
  number("formation_edge", t.formation_edge_width);
  number("agent_outline", t.agent_outline_width);
  number("heading", t.heading_width);
  number("overlay", t.overlay_width);
  number("arrow", t.arrow_width);
  number("contact", t.contact_width);
  number("contact_size", t.contact_size);
  number("sensed_point_radius", t.sensed_point_radius);
  number("grid_spacing", t.grid_spacing);
  number("font_scale", t.font_scale);
  double margin = t.margin_px;
  number("margin_px", margin);

  auto apply = [&](const YAML::Node& section, const std::string& name,
                   std::map<std::string, Setter>& setters) {
    if (!section.IsMap()) throw ThemeError(path + ": " + name + ": expected a mapping");
    for (const auto& kv : section) {
      const std::string key = kv.first.as<std::string>();
      const auto it = setters.find(key);
      const std::string where =
          path + ":" + std::to_string(kv.first.Mark().line + 1) + ": " + name + "." + key;
      if (it == setters.end()) throw ThemeError(where + ": unknown key");
      try {
        it->second(kv.second);
      } catch (const ThemeError& e) {
        throw ThemeError(where + ": " + e.what());
      } catch (const YAML::Exception&) {
        throw ThemeError(where + ": wrong type");
      }
    }
  };
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (key == "version") continue;
    if (key == "colors")
      apply(kv.second, key, colors);
    else if (key == "widths")
      apply(kv.second, key, widths);
    else
      throw ThemeError(path + ":" + std::to_string(kv.first.Mark().line + 1) + ": " + key +
                       ": unknown key (expected colors, widths)");
  }
  t.trail_opacity = std::min(1.0, t.trail_opacity);
  t.split_label_opacity = std::min(1.0, t.split_label_opacity);
  t.margin_px = static_cast<int>(margin);
  return t;
}

std::string assets_dir() {
  if (const char* env = std::getenv("FORMSIM_ASSETS"); env && *env) return env;
  return FORMSIM_ASSETS_DIR;
}

Theme load_default_theme() {
  const std::filesystem::path file = std::filesystem::path(assets_dir()) / "theme.yaml";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return builtin_theme();
  return load_theme_file(file.string());
}

}  // namespace formsim::ui
